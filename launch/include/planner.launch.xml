<!-- The planner nodelet in manager $(arg manager): pose + exploration/goal -> plan. -->
<launch>
  <arg name="manager"/>
  <arg name="planner" default="astar" doc="astar | rrt"/>
  <arg name="seed" default="0" doc="master seed (the RRT stream derives from it)"/>
  <arg name="inflation_params" default="" doc="YAML loaded over config/inflation.yaml (inflation: {margin_m: ...}); empty = none"/>
  <node pkg="nodelet" type="nodelet" name="planner" args="load entropy_explorer/Planner $(arg manager) --no-bond"
        required="true" output="screen">
    <rosparam file="$(find entropy_explorer)/config/planner.yaml" command="load"/>
    <rosparam file="$(find entropy_explorer)/config/inflation.yaml" command="load"/>
    <rosparam if="$(eval arg('inflation_params') != '')" file="$(arg inflation_params)" command="load"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
</launch>
