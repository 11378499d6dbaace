<!-- The exploration nodelet (goal selection) in manager $(arg manager). -->
<launch>
  <arg name="manager"/>
  <arg name="goal_selector" default="entropy" doc="entropy | frontier | entropy_gain"/>
  <arg name="exploration_params" default="" doc="YAML loaded over config/exploration.yaml (same keys); empty = none"/>
  <arg name="inflation_params" default="" doc="YAML loaded over config/inflation.yaml (inflation: {margin_m: ...}); empty = none"/>
  <node pkg="nodelet" type="nodelet" name="exploration" args="load entropy_explorer/Exploration $(arg manager) --no-bond"
        required="true" output="screen">
    <rosparam file="$(find entropy_explorer)/config/exploration.yaml" command="load"/>
    <rosparam file="$(find entropy_explorer)/config/inflation.yaml" command="load"/>
    <rosparam if="$(eval arg('inflation_params') != '')" file="$(arg inflation_params)" command="load"/>
    <rosparam if="$(eval arg('exploration_params') != '')" file="$(arg exploration_params)" command="load"/>
    <param name="goal_selector" value="$(arg goal_selector)"/>
  </node>
</launch>
