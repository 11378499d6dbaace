<!-- explore.launch with `rosbag record -a` beside it, a process of its own outside the manager,
     as a user would record a run (recording_test.py). Step 0 waits for the recorder's links to
     settle; the simulator then stays within remote_subscribers/max_lag_messages of what it has
     read. When the run ends the manager exits, and roslaunch stops the recorder with SIGINT,
     which closes the bag. -->
<launch>
  <arg name="bag"/>
  <arg name="results"/>
  <arg name="max_sim_time" default="20"/>
  <arg name="seed" default="1"/>
  <arg name="pace_subscribers" default="true"/>
  <include file="$(find entropy_explorer)/launch/explore.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="results" value="$(arg results)"/>
    <arg name="max_sim_time" value="$(arg max_sim_time)"/>
    <arg name="wait_for_subscribers" value="1"/>
    <arg name="pace_subscribers" value="$(arg pace_subscribers)"/>
  </include>
  <node pkg="rosbag" type="record" name="rosbag_record" args="-a -O $(arg bag)" output="screen"/>
</launch>
