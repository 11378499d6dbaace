<!-- The lockstep ring of the SLAM round-trip rostests (included by slam_round_trip*.test):
     simulator (round_trip, real_time_factor 0) -> localization (pf) -> route follower steering
     by the SLAM estimate (pose_source: pose) -> simulator, and the checker recording it (off
     the ring, it acks each step on simulator/step_ack so the simulator cannot outrun it). -->
<launch>
  <arg name="seed"/>
  <arg name="beacon_mapper" default="kalman"/>
  <arg name="mode" default="pf" doc="pf | odometry | ground_truth (the baselines fail the SLAM bounds by design)"/>
  <arg name="world_file" value="$(find entropy_explorer)/config/worlds/round_trip.yaml"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="nodelet" type="nodelet" name="manager" args="manager" required="true" output="screen">
    <param name="num_worker_threads" value="2"/>
  </node>
  <include file="$(find entropy_explorer)/launch/include/simulator.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="0"/>
    <arg name="lockstep" value="true"/>
    <arg name="max_sim_time" value="0"/>
    <arg name="shutdown_at_end" value="false"/>
    <arg name="min_status_subscribers" value="1"/>
    <arg name="min_step_listeners" value="1"/>
  </include>
  <include file="$(find entropy_explorer)/launch/include/localization.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="beacon_mapper" value="$(arg beacon_mapper)"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="route_follower" args="load entropy_explorer/RouteFollower manager --no-bond"
        required="true" output="screen">
    <rosparam file="$(find entropy_explorer)/config/routes/round_trip.yaml" command="load"/>
    <param name="pose_source" value="pose"/>
    <param name="shutdown_when_done" value="false"/>
  </node>
  <test test-name="slam_round_trip_seed$(arg seed)" pkg="entropy_explorer" type="slam_round_trip_checker"
        time-limit="180">
    <param name="world_file" value="$(arg world_file)"/>
    <param name="max_steps" value="1500"/>
  </test>
</launch>
