<!-- Drive the robot yourself: simulator (free-running at wall-clock pace) + RViz + keyboard teleop.
     roslaunch entropy_explorer teleop.launch world:=default
     The teleop reads this terminal; set teleop:=false and run
     `rosrun entropy_explorer teleop_keyboard` in another terminal if your launch has no tty. -->
<launch>
  <arg name="world" default="default" doc="world name in config/worlds/ or a path to a world YAML"/>
  <arg name="seed" default="0"/>
  <arg name="rviz" default="true"/>
  <arg name="teleop" default="true"/>
  <arg name="record" default="" doc="bag path to record to; empty = no recording"/>
  <arg name="world_file" value="$(eval arg('world') if '/' in arg('world') else find('entropy_explorer') + '/config/worlds/' + arg('world') + '.yaml')"/>
  <arg name="faults" default="" doc="faults to inject: a name in config/faults/ or a path to a fault YAML; empty = none"/>
  <arg name="faults_file" value="$(eval '' if arg('faults') == '' else arg('faults') if '/' in arg('faults') else find('entropy_explorer') + '/config/faults/' + arg('faults') + '.yaml')"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="nodelet" type="nodelet" name="manager" args="manager" required="true" output="screen"/>
  <include file="$(find entropy_explorer)/launch/include/simulator.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="faults_file" value="$(arg faults_file)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="1.0"/>
    <arg name="lockstep" value="false"/>
    <arg name="shutdown_at_end" value="false"/>
    <arg name="publish_map_to_odom" value="true"/>
    <arg name="min_status_subscribers" value="$(eval 1 if arg('record') != '' else 0)"/>
  </include>
  <node if="$(arg teleop)" pkg="entropy_explorer" type="teleop_keyboard" name="teleop" output="screen"/>
  <include if="$(arg rviz)" file="$(find entropy_explorer)/launch/include/rviz.launch.xml"/>
  <include if="$(eval arg('record') != '')" file="$(find entropy_explorer)/launch/include/recorder.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="bag" value="$(arg record)"/>
  </include>
</launch>
