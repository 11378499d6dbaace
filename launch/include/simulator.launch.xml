<!-- The simulator nodelet in manager $(arg manager). Included by the top-level launch files. -->
<launch>
  <arg name="manager"/>
  <arg name="world_file"/>
  <arg name="faults_file" default="" doc="fault schedule YAML (kidnap, beacon_blackout, ...); empty = no faults"/>
  <arg name="seed" default="0"/>
  <arg name="real_time_factor" default="0"/>
  <arg name="lockstep" default="true"/>
  <arg name="max_sim_time" default="0"/>
  <arg name="shutdown_at_end" default="true"/>
  <arg name="publish_map_to_odom" default="false"/>
  <arg name="min_status_subscribers" default="0" doc="listeners on simulator/status to wait for before step 0 (1 per recorder)"/>
  <arg name="min_step_listeners" default="0" doc="listeners acking on simulator/step_ack to wait for before step 0 (off-ring checkers)"/>
  <arg name="min_remote_subscribers" default="0" doc="nodes outside the manager (rosbag record -a, rostopic echo) to wait for before step 0"/>
  <arg name="pace_remote_subscribers" default="true" doc="stay at most remote_subscribers/max_lag_messages ahead of what each remote subscriber has read"/>
  <node pkg="nodelet" type="nodelet" name="simulator" args="load entropy_explorer/Simulator $(arg manager) --no-bond"
        required="true" output="screen">
    <rosparam file="$(find entropy_explorer)/config/simulator.yaml" command="load"/>
    <param name="world_file" value="$(arg world_file)"/>
    <param name="faults_file" value="$(arg faults_file)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="max_sim_time_s" value="$(arg max_sim_time)"/>
    <param name="shutdown_at_end" value="$(arg shutdown_at_end)"/>
    <param name="publish_map_to_odom" value="$(arg publish_map_to_odom)"/>
    <param name="min_status_subscribers" value="$(arg min_status_subscribers)"/>
    <param name="min_step_listeners" value="$(arg min_step_listeners)"/>
    <param name="min_remote_subscribers" value="$(arg min_remote_subscribers)"/>
    <param name="remote_subscribers/pace" value="$(arg pace_remote_subscribers)"/>
  </node>
</launch>
