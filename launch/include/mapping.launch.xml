<!-- The mapping nodelet in manager $(arg manager): LaserScan `scan` + the pose from tf ->
     occupancy grid `map`, `map_entropy`, `octomap/occupied_cells`, `mapping/step`, ~save_map. -->
<launch>
  <arg name="manager"/>
  <arg name="world_file" default="" doc="bounds the grid; empty = grow to fit the data"/>
  <arg name="fixed_frame" default="map"/>
  <arg name="base_frame" default="base_link" doc="base_link_truth maps with ground truth (with laser_mount_frame base_link)"/>
  <arg name="laser_mount_frame" default="" doc="frame the laser is mounted on; empty = base_frame"/>
  <arg name="save_prefix" default="" doc="default prefix of ~save_map and of the shutdown save"/>
  <arg name="save_on_shutdown" default="false"/>
  <node pkg="nodelet" type="nodelet" name="mapping" args="load entropy_explorer/Mapping $(arg manager) --no-bond"
        required="true" output="screen">
    <rosparam file="$(find entropy_explorer)/config/mapping.yaml" command="load"/>
    <param name="world_file" value="$(arg world_file)"/>
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="laser_mount_frame" value="$(arg laser_mount_frame)"/>
    <param name="save_prefix" value="$(arg save_prefix)"/>
    <param name="save_on_shutdown" value="$(arg save_on_shutdown)"/>
  </node>
</launch>
