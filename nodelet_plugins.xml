<library path="lib/libentropy_explorer_nodelets">
  <class name="entropy_explorer/Simulator" type="entropy_explorer::SimulatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Lockstep simulator: plant, collisions, LiDAR, camera, odometry, ground truth, /clock.</description>
  </class>
  <class name="entropy_explorer/Localization" type="entropy_explorer::LocalizationNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Particle-filter localization against self-mapped beacons (plus odometry / ground-truth baselines).</description>
  </class>
  <class name="entropy_explorer/Mapping" type="entropy_explorer::MappingNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Log-odds occupancy grid from LaserScan + tf, mirrored into OctoMap; entropy layer; map saving.</description>
  </class>
  <class name="entropy_explorer/RouteFollower" type="entropy_explorer::RouteFollowerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Drives a fixed waypoint route in the lockstep ring (demo and experiments).</description>
  </class>
  <class name="entropy_explorer/Planner" type="entropy_explorer::PlannerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>A* / RRT planning on the inflated map, replanned on new goals, blocked paths or every N steps; publishes plan every step.</description>
  </class>
  <class name="entropy_explorer/Controller" type="entropy_explorer::ControllerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>PD or open-loop path following of plan; answers each step with cmd_vel_stamped + cmd_vel.</description>
  </class>
  <class name="entropy_explorer/Exploration" type="entropy_explorer::ExplorationNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Entropy-gradient (or nearest-frontier) goal selection with visit memory, blacklist and stop reasons.</description>
  </class>
  <class name="entropy_explorer/Metrics" type="entropy_explorer::MetricsNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Off-ring evaluation against ground truth: per-step metrics and the results JSON.</description>
  </class>
  <class name="entropy_explorer/Recorder" type="entropy_explorer::RecorderNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Records the run's topics into an lz4 bag from inside the manager: nothing lost in lockstep, each message at its own stamp.</description>
  </class>
</library>
