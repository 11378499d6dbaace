<!-- The foundation demo: the simulator drives a built-in route on a world (no SLAM yet:
     map -> odom is the identity, so odom is naive odometry in the map frame).
     roslaunch entropy_explorer demo.launch world:=default rviz:=true -->
<launch>
  <arg name="world" default="default" doc="world name in config/worlds/ or a path to a world YAML"/>
  <arg name="route" default="$(arg world)" doc="route name in config/routes/ or a path to a route YAML"/>
  <arg name="seed" default="0" doc="master seed of every random stream"/>
  <arg name="rviz" default="false" doc="start RViz (needs a display)"/>
  <arg name="record" default="" doc="bag path to record to; empty = no recording"/>
  <arg name="real_time_factor" default="1.0" doc="sim s per wall s; 0 = as fast as possible"/>
  <arg name="max_sim_time" default="0" doc="stop after this much sim time (s); 0 = when the route ends"/>
  <arg name="pose_source" default="odom" doc="what the route follower steers by: odom | ground_truth"/>
  <arg name="world_file" value="$(eval arg('world') if '/' in arg('world') else find('entropy_explorer') + '/config/worlds/' + arg('world') + '.yaml')"/>
  <arg name="faults" default="" doc="faults to inject: a name in config/faults/ or a path to a fault YAML; empty = none"/>
  <arg name="faults_file" value="$(eval '' if arg('faults') == '' else arg('faults') if '/' in arg('faults') else find('entropy_explorer') + '/config/faults/' + arg('faults') + '.yaml')"/>
  <arg name="route_file" value="$(eval arg('route') if '/' in arg('route') else find('entropy_explorer') + '/config/routes/' + arg('route') + '.yaml')"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="nodelet" type="nodelet" name="manager" args="manager" required="true" output="screen">
    <param name="num_worker_threads" value="2"/>
  </node>
  <include file="$(find entropy_explorer)/launch/include/simulator.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="faults_file" value="$(arg faults_file)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="max_sim_time" value="$(arg max_sim_time)"/>
    <arg name="publish_map_to_odom" value="true"/>
    <arg name="min_status_subscribers" value="$(eval 1 if arg('record') != '' else 0)"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="route_follower" args="load entropy_explorer/RouteFollower manager --no-bond"
        required="true" output="screen">
    <rosparam file="$(arg route_file)" command="load"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <param name="shutdown_when_done" value="true"/>
  </node>
  <include if="$(arg rviz)" file="$(find entropy_explorer)/launch/include/rviz.launch.xml"/>
  <include if="$(eval arg('record') != '')" file="$(find entropy_explorer)/launch/include/recorder.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="bag" value="$(arg record)"/>
  </include>
</launch>
