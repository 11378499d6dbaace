# slam_from_bag's parameters (core/slam2d/slam_2d.h, Slam2dConfig), with their defaults: pass a
# copy with --params FILE and change what your robot needs; keys left out keep the default.
# --resolution and --max-range on the command line win over this file. Chosen on the Intel
# Research Lab log (README, "LiDAR SLAM of real logs"). Units in the names.
slam2d:
  resolution_m: 0.05          # submap and map cell size
  max_range_m: 20             # returns at or beyond this count as no return
  no_return_clears: false     # rays without a return clear the cells they cross
  # Motion filter: a scan becomes a node (inserted into the submaps, a pose in the graph).
  node_distance_m: 0.2
  node_angle_rad: 0.1
  node_interval_s: 10
  nodes_per_submap: 35        # a submap holds twice this many (two are active)
  match_every_scan: true      # match the scans between nodes too (else they follow odometry)
  # Scoring scans against a submap: the localization's likelihood field.
  field:
    sigma_hit_m: 0.05         # spread of a return around the nearest obstacle
    z_hit: 0.9                # mixture weights of the hit Gaussian and random returns
    z_rand: 0.1
    max_distance_m: 0.3       # distances clamped here
    occupied_log_odds: 0.5    # a cell is an obstacle from this log-odds
    known_log_odds: 0.3       # free and known from -this
    unknown_distance_m: 0.3   # a point on an unknown cell scores as at this distance
    min_obstacle_cells: 100   # a submap is matched against once it has this many obstacles
  grid:                       # the submaps' log-odds increments and clamps
    l_free: -0.4
    l_occ: 0.85
    l_min: -10
    l_max: 10
  # Local matching of every scan: exhaustive correlative search around the prediction ...
  local_window:
    linear_m: 0.15            # +- in x and y
    angular_rad: 0.1745       # +- in heading
    angular_step_rad: 0.0087  # 0 = from the farthest point and the cell size
    translation_penalty: 5    # score x exp(-(this |dt|^2 + rotation_penalty dyaw^2)), per m^2
    rotation_penalty: 2       # per rad^2
  # ... then least squares on the smooth score, pulled towards the prediction.
  refine:
    translation_weight: 1
    rotation_weight: 8
    max_iterations: 20
  local_min_score: 0.3        # a match scoring less (mean in [0, 1]) keeps the prediction
  # Loop closure: branch and bound against finished submaps near a node.
  loop_every_nodes: 3         # 0 = none
  loop_search_distance_m: 8   # submap centre to node
  loop_window:
    linear_m: 2
    angular_rad: 0.35
    angular_step_rad: 0
    translation_penalty: 0
    rotation_penalty: 0
  loop_min_score: 0.6         # accepted from this refined mean score
  loop_skip_nodes: 10         # a submap that closed a loop rests this many nodes
  branch_and_bound_depth: 6
  # Pose graph: constraint sigmas, loss, optimisation schedule.
  local_sigma_m: 0.02
  local_sigma_rad: 0.005
  loop_sigma_m: 0.02
  loop_sigma_rad: 0.005
  odometry_sigma_m: 0.1
  odometry_sigma_rad: 0.05
  huber_scale: 2              # of the loop closures, in sigmas
  optimize_every_nodes: 60    # when loop closures were added since the last time
  optimize_iterations: 10
  final_iterations: 50
