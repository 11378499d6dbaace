<!-- Drive the robot yourself through the whole stack: the simulator, particle-filter SLAM,
     mapping and metrics as in explore.launch, with the keyboard in place of exploration, planner
     and controller. Free-running (no lockstep: the stages take each step as it comes) at
     wall-clock pace, so RViz shows the map and the estimate while you drive.
     roslaunch entropy_explorer teleop.launch world:=default record:=/tmp/teleop.bag
     The teleop reads this terminal; set teleop:=false and run
     `rosrun entropy_explorer teleop_keyboard` in another terminal if your launch has no tty.
     With max_sim_time the launch ends there; results:= then (or on Ctrl-C) gets the results JSON. -->
<launch>
  <arg name="world" default="default" doc="world name in config/worlds/ or a path to a world YAML"/>
  <arg name="seed" default="0"/>
  <arg name="rviz" default="true"/>
  <arg name="teleop" default="true" doc="start teleop_keyboard on this terminal"/>
  <arg name="record" default="" doc="bag path to record to; empty = no recording"/>
  <arg name="results" default="" doc="path of the results JSON; empty = none"/>
  <arg name="max_sim_time" default="0" doc="end the launch after this much sim time (s); 0 = drive until Ctrl-C"/>
  <arg name="beacon_mapper" default="kalman" doc="kalman | particle | hybrid | fastslam"/>
  <arg name="localization" default="pf" doc="pf | odometry | ground_truth"/>
  <arg name="localization_sensors" default="both" doc="beacons | lidar | both: what weighs the particles"/>
  <arg name="localization_params" default="" doc="YAML loaded over config/localization.yaml; empty = none"/>
  <arg name="save_map" default="" doc="prefix to save the map to at the end (PREFIX.pgm/.yaml/.bt); empty = no save"/>
  <arg name="world_file" value="$(eval arg('world') if '/' in arg('world') else find('entropy_explorer') + '/config/worlds/' + arg('world') + '.yaml')"/>
  <arg name="faults" default="" doc="faults to inject: a name in config/faults/ or a path to a fault YAML; empty = none"/>
  <arg name="faults_file" value="$(eval '' if arg('faults') == '' else arg('faults') if '/' in arg('faults') else find('entropy_explorer') + '/config/faults/' + arg('faults') + '.yaml')"/>
  <!-- Key holds and the teleop's key timeout are wall time: one sim second per wall second. -->
  <arg name="real_time_factor" value="1.0"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="nodelet" type="nodelet" name="manager" args="manager" required="true" output="screen">
    <param name="num_worker_threads" value="4"/>
  </node>
  <include file="$(find entropy_explorer)/launch/include/simulator.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="faults_file" value="$(arg faults_file)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="lockstep" value="false"/>
    <arg name="max_sim_time" value="$(arg max_sim_time)"/>
    <arg name="shutdown_at_end" value="$(eval float(arg('max_sim_time')) > 0)"/>
    <!-- Step 0 waits for the metrics nodelet's subscription, as in explore.launch. -->
    <arg name="min_status_subscribers" value="1"/>
  </include>
  <include file="$(find entropy_explorer)/launch/include/localization.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="mode" value="$(arg localization)"/>
    <arg name="beacon_mapper" value="$(arg beacon_mapper)"/>
    <arg name="sensors" value="$(arg localization_sensors)"/>
    <arg name="localization_params" value="$(arg localization_params)"/>
  </include>
  <include file="$(find entropy_explorer)/launch/include/mapping.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="save_prefix" value="$(arg save_map)"/>
    <arg name="save_on_shutdown" value="$(eval arg('save_map') != '')"/>
  </include>
  <include file="$(find entropy_explorer)/launch/include/metrics.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="faults_file" value="$(arg faults_file)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="results" value="$(arg results)"/>
    <arg name="max_sim_time" value="$(arg max_sim_time)"/>
    <arg name="beacon_mapper" value="$(arg beacon_mapper)"/>
    <arg name="controller" value="teleop_keyboard"/>
    <arg name="localization" value="$(arg localization)"/>
    <arg name="localization_sensors" value="$(arg localization_sensors)"/>
  </include>
  <node if="$(arg teleop)" pkg="entropy_explorer" type="teleop_keyboard" name="teleop" output="screen"/>
  <include if="$(arg rviz)" file="$(find entropy_explorer)/launch/include/rviz.launch.xml"/>
  <include if="$(eval arg('record') != '')" file="$(find entropy_explorer)/launch/include/recorder.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="bag" value="$(arg record)"/>
  </include>
</launch>
