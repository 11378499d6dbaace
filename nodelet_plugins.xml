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
</library>
