<!-- The exploration nodelet (goal selection) in manager $(arg manager). -->
<launch>
  <arg name="manager"/>
  <arg name="goal_selector" default="entropy" doc="entropy | frontier | entropy_gain"/>
  <node pkg="nodelet" type="nodelet" name="exploration" args="load entropy_explorer/Exploration $(arg manager) --no-bond"
        required="true" output="screen">
    <rosparam file="$(find entropy_explorer)/config/exploration.yaml" command="load"/>
    <param name="goal_selector" value="$(arg goal_selector)"/>
  </node>
</launch>
