<!-- The full system in one nodelet manager: simulator, localization, mapping, exploration,
     planner, controller and metrics, in lockstep. The robot explores the world by itself,
     stops with a stated reason, writes the results JSON and the launch ends.
     roslaunch entropy_explorer explore.launch world:=default seed:=7 results:=/tmp/run.json -->
<launch>
  <arg name="world" default="default" doc="world name in config/worlds/ or a path to a world YAML"/>
  <arg name="seed" default="0" doc="master seed of every random stream"/>
  <arg name="rviz" default="false" doc="start RViz (needs a display)"/>
  <arg name="record" default="" doc="bag path to record to; empty = no recording"/>
  <arg name="record_topics" default="" doc="YAML list of the topics to record, e.g. &quot;[odom, controller/status]&quot;; empty = the default set (README, Recording)"/>
  <arg name="wait_for_subscribers" default="0" doc="nodes outside the manager (rosbag record -a, rostopic echo) to wait for before step 0, so they get every step"/>
  <arg name="pace_subscribers" default="true" doc="stay at most remote_subscribers/max_lag_messages (config/simulator.yaml) ahead of what each subscriber outside the manager has read; false = the old unpaced ring, which loses their messages under load"/>
  <arg name="results" default="" doc="path of the results JSON; empty = none"/>
  <arg name="real_time_factor" default="0" doc="sim s per wall s; 0 = as fast as possible"/>
  <arg name="max_sim_time" default="900" doc="time limit of the run, sim seconds"/>
  <arg name="beacon_mapper" default="kalman" doc="kalman | particle | hybrid | fastslam"/>
  <arg name="localization_sensors" default="both" doc="beacons (the report) | lidar | both: what weighs the particles"/>
  <arg name="localization_params" default="" doc="YAML of localization parameters loaded over config/localization.yaml (e.g. lidar: {beams: 60}, or config/association_report.yaml: the report's beacon association); empty = none"/>
  <arg name="goal_selector" default="entropy" doc="entropy | frontier | entropy_gain"/>
  <arg name="exploration_params" default="" doc="YAML of exploration parameters loaded over config/exploration.yaml (e.g. entropy_gain: {path_cost_per_m: 0.25}); empty = none"/>
  <arg name="hold_while_recovering" default="" doc="true | false: the controller commands zero while localization/status says recovering (at most recovery_hold/max_hold_s, 15 s, per loss of track); empty = config/controller.yaml (false)"/>
  <arg name="controller_params" default="" doc="YAML of controller parameters loaded over config/controller.yaml (e.g. safety: {enabled: false}); empty = none"/>
  <arg name="inflation_params" default="" doc="YAML of inflation parameters loaded over config/inflation.yaml for both the planner and the exploration (e.g. inflation: {soft_margin_m: 0.0}); empty = none"/>
  <arg name="planner" default="astar" doc="astar | rrt"/>
  <arg name="controller" default="pd" doc="pd | open_loop | waypoints (a fixed route, no exploration)"/>
  <arg name="localization" default="pf" doc="pf | odometry | ground_truth"/>
  <arg name="route" default="$(arg world)" doc="route for controller:=waypoints (config/routes/NAME.yaml or a path)"/>
  <arg name="route_controller" default="pd" doc="how controller:=waypoints drives the route: pd (steers by the pose) | open_loop (segment directions by timing alone)"/>
  <arg name="world_file" value="$(eval arg('world') if '/' in arg('world') else find('entropy_explorer') + '/config/worlds/' + arg('world') + '.yaml')"/>
  <arg name="faults" default="" doc="faults to inject: a name in config/faults/ or a path to a fault YAML; empty = none"/>
  <arg name="faults_file" value="$(eval '' if arg('faults') == '' else arg('faults') if '/' in arg('faults') else find('entropy_explorer') + '/config/faults/' + arg('faults') + '.yaml')"/>
  <arg name="save_map" default="" doc="prefix to save the map to at the end (PREFIX.pgm/.yaml/.bt); empty = no save"/>
  <arg name="route_file" value="$(eval arg('route') if '/' in arg('route') else find('entropy_explorer') + '/config/routes/' + arg('route') + '.yaml')"/>
  <arg name="explore" value="$(eval arg('controller') != 'waypoints')"/>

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
    <arg name="max_sim_time" value="$(arg max_sim_time)"/>
    <!-- Step 0 waits until the metrics nodelet (always loaded below, and last) subscribes to
         simulator/status: loaded after the first steps (seen under load), it missed them and the
         results differed (normalized_entropy.start, cross-track samples). The nodelets of one
         manager share one subscriber link per topic, so a recorder beside it adds no count; the
         simulator's startup_settle_s covers the later of the two. -->
    <arg name="min_status_subscribers" value="1"/>
    <arg name="min_remote_subscribers" value="$(arg wait_for_subscribers)"/>
    <arg name="pace_remote_subscribers" value="$(arg pace_subscribers)"/>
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
  <group if="$(arg explore)">
    <include file="$(find entropy_explorer)/launch/include/exploration.launch.xml">
      <arg name="manager" value="manager"/>
      <arg name="goal_selector" value="$(arg goal_selector)"/>
      <arg name="exploration_params" value="$(arg exploration_params)"/>
      <arg name="inflation_params" value="$(arg inflation_params)"/>
    </include>
    <include file="$(find entropy_explorer)/launch/include/planner.launch.xml">
      <arg name="manager" value="manager"/>
      <arg name="planner" value="$(arg planner)"/>
      <arg name="seed" value="$(arg seed)"/>
      <arg name="inflation_params" value="$(arg inflation_params)"/>
    </include>
    <include file="$(find entropy_explorer)/launch/include/controller.launch.xml">
      <arg name="manager" value="manager"/>
      <arg name="controller" value="$(arg controller)"/>
      <arg name="controller_params" value="$(arg controller_params)"/>
      <arg name="hold_while_recovering" value="$(arg hold_while_recovering)"/>
    </include>
  </group>
  <node unless="$(arg explore)" pkg="nodelet" type="nodelet" name="route_follower"
        args="load entropy_explorer/RouteFollower manager --no-bond" required="true" output="screen">
    <rosparam file="$(arg route_file)" command="load"/>
    <param name="pose_source" value="pose"/>
    <param name="controller" value="$(arg route_controller)"/>
    <param name="shutdown_when_done" value="true"/>
  </node>
  <include file="$(find entropy_explorer)/launch/include/metrics.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="faults_file" value="$(arg faults_file)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="results" value="$(arg results)"/>
    <arg name="max_sim_time" value="$(arg max_sim_time)"/>
    <arg name="shutdown_on_stop" value="true"/>
    <arg name="beacon_mapper" value="$(arg beacon_mapper)"/>
    <arg name="goal_selector" value="$(arg goal_selector)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="route_controller" value="$(eval arg('route_controller') if arg('controller') == 'waypoints' else '')"/>
    <arg name="localization" value="$(arg localization)"/>
    <arg name="localization_sensors" value="$(arg localization_sensors)"/>
  </include>
  <include if="$(arg rviz)" file="$(find entropy_explorer)/launch/include/rviz.launch.xml"/>
  <include if="$(eval arg('record') != '')" file="$(find entropy_explorer)/launch/include/recorder.launch.xml">
    <arg name="manager" value="manager"/>
    <arg name="bag" value="$(arg record)"/>
    <arg name="topics" value="$(arg record_topics)"/>
  </include>
</launch>
