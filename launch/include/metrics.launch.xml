<!-- The metrics nodelet in manager $(arg manager): off the ring, evaluates the run against
     ground truth (metrics topic) and writes the results JSON at the end (results:=path). -->
<launch>
  <arg name="manager"/>
  <arg name="world_file"/>
  <arg name="faults_file" default="" doc="the simulator's fault schedule: each fault's recovery goes into the results"/>
  <arg name="seed" default="0"/>
  <arg name="results" default="" doc="results JSON path; empty = none"/>
  <arg name="max_sim_time" default="0" doc="the simulator's limit, s: names the stop reason 'max_sim_time'"/>
  <arg name="shutdown_on_stop" default="false" doc="write the results and end the launch when exploration stops"/>
  <arg name="publish_every_n_steps" default="1"/>
  <arg name="robot_radius" default="0.1" doc="m, clearance of the reachable free cells (coverage)"/>
  <arg name="beacon_association_radius" default="1.0" doc="m, mapped/true beacon match radius"/>
  <!-- Variant names, echoed into the results' "config". -->
  <arg name="beacon_mapper" default=""/>
  <arg name="goal_selector" default=""/>
  <arg name="planner" default=""/>
  <arg name="controller" default=""/>
  <arg name="route_controller" default="" doc="controller:=waypoints runs: the route follower's law"/>
  <arg name="localization" default=""/>
  <arg name="localization_sensors" default=""/>
  <node pkg="nodelet" type="nodelet" name="metrics" args="load entropy_explorer/Metrics $(arg manager) --no-bond"
        required="true" output="screen">
    <param name="world_file" value="$(arg world_file)"/>
    <param name="faults_file" value="$(arg faults_file)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="results" value="$(arg results)"/>
    <param name="max_sim_time_s" value="$(arg max_sim_time)"/>
    <param name="shutdown_on_stop" value="$(arg shutdown_on_stop)"/>
    <param name="publish_every_n_steps" value="$(arg publish_every_n_steps)"/>
    <param name="robot_radius_m" value="$(arg robot_radius)"/>
    <param name="beacon_association_radius_m" value="$(arg beacon_association_radius)"/>
    <!-- The simulator's clock (config/simulator.yaml), to turn stamps into steps. -->
    <rosparam>
      dt_s: 0.1
      start_time_s: 1.0
    </rosparam>
    <param name="config/beacon_mapper" type="str" value="$(arg beacon_mapper)"/>
    <param name="config/goal_selector" type="str" value="$(arg goal_selector)"/>
    <param name="config/planner" type="str" value="$(arg planner)"/>
    <param name="config/controller" type="str" value="$(arg controller)"/>
    <param if="$(eval arg('route_controller') != '')" name="config/route_controller" type="str" value="$(arg route_controller)"/>
    <param name="config/localization" type="str" value="$(arg localization)"/>
    <param name="config/localization_sensors" type="str" value="$(arg localization_sensors)"/>
  </node>
</launch>
