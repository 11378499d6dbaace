<!-- RViz with rviz/explore.rviz and its helper: viz_trails.py (trails of the true, estimated and
     odometry robots, and the odometry in the map frame). Needs a display. -->
<launch>
  <arg name="config" default="$(find entropy_explorer)/rviz/explore.rviz"/>
  <node pkg="entropy_explorer" type="viz_trails.py" name="viz_trails"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)"/>
</launch>
