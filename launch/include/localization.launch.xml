<!-- The localization nodelet in manager $(arg manager). Included by the top-level launch files.
     mode: pf (particle filter SLAM) | odometry (naive odometry baseline) | ground_truth (oracle);
     beacon_mapper: kalman | particle | hybrid | fastslam (pf mode; the baselines map with kalman). -->
<launch>
  <arg name="manager"/>
  <arg name="world_file" doc="world YAML; its start is the known start pose"/>
  <arg name="seed" default="0" doc="master seed (the filter derives its own stream)"/>
  <arg name="mode" default="pf"/>
  <arg name="beacon_mapper" default="kalman"/>
  <arg name="localization_params" default="" doc="YAML loaded over config/localization.yaml (same keys); empty = none"/>
  <node pkg="nodelet" type="nodelet" name="localization" args="load entropy_explorer/Localization $(arg manager) --no-bond"
        required="true" output="screen">
    <rosparam file="$(find entropy_explorer)/config/localization.yaml" command="load"/>
    <rosparam if="$(eval arg('localization_params') != '')" file="$(arg localization_params)" command="load"/>
    <param name="world_file" value="$(arg world_file)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="beacon_mapper" value="$(arg beacon_mapper)"/>
  </node>
</launch>
