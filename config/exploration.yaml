# Exploration defaults (SPEC section 6, "Entropy goal selection"); units in the names.
goal_selector: entropy        # entropy | frontier | entropy_gain (the launch argument goal_selector)
publish_layers: true          # exploration/{entropy,gradient,visit,score} grids, when subscribed
entropy:
  visit_decay: 0.995          # V *= this per selection cycle
  visit_radius_m: 1.0         # cells this close to the robot get V = 1
  top_k: 500                  # candidates: the top K cells by gradient G
  g_min: 0.0
  max_occupancy: 0.7          # skip candidates with P > this
  min_distance_m: 0.5
  max_distance_m: 12.0
  wider_max_distance_m: 36.0  # window empty within max_distance_m: rank again within this (0 = off)
  w_info: 1.0                 # s = w_info (G/d)(1 - w_visit V) + w_beacon Omega
  w_visit: 0.8
  w_beacon: 0.05
frontier:
  min_cluster_size: 5         # cells (explore_lite's min_frontier_size)
  min_distance_m: 0.5
entropy_gain:                 # U = gain exp(-path_cost_per_m * A* path length), frontier cells only
  footprint_radius_m: 2.0     # gain = sum of H over the square of this half side around a candidate
  path_cost_per_m: 0.05       # 1/m (chosen on seeds 1-3 of make compare's worlds)
  min_distance_m: 0.5
  min_cluster_size: 5         # frontier cells
  commit_radius_m: 1.5        # goals this close to the previous goal get their utility ...
  commit_bonus: 1.5           # ... times this (1 = no commitment)
search:
  max_plans_per_cycle: 8      # A* reachability checks per selection cycle
  reachability_prefilter: true
  blacklist_duration_cycles: 20
  blacklist_radius_m: 0.5
  start_search_radius_m: 0.5
  blacklist_changed_cells: 20     # an entry expires once this many cells (0 = off) ...
  blacklist_change_radius_m: 1.0  # ... within this radius of it changed state
fallback:                     # nearest reachable frontier cluster when a selector's window is empty
  min_cluster_size: 1         # cells (1: every reachable frontier cell, as the stop rule counts)
  min_distance_m: 0.5
reached_tolerance_m: 0.3      # goal reached when this close
goal_timeout_s: 30.0          # sim seconds before an unreached goal is blacklisted ...
goal_timeout_speed_mps: 0.3   # ... or A* path length at selection / this, if longer (m/s; .inf = off)
goal_known_radius_m: 0.2
time_limit_s: 0.0             # 0 = none (the simulator's max_sim_time still ends the run)
empty_cycles_to_stop: 3       # selection cycles without candidates before stopping
retry_period_s: 1.0
# no_candidates only when fewer frontier cells than this are reachable in the whole map (0 = off:
# the selector alone decides, no fallback)
min_reachable_frontier_cells: 1
# a goal the map puts in the inflation band moves to the nearest reachable free cell within this
# radius, m (0 = off: it fails and is blacklisted)
goal_move_radius_m: 1.0
# with inflation/narrow_margin_m (config/inflation.yaml): when no frontier is reachable with the
# usual inflation, the nearest frontier cluster of at least this many cells reachable through a
# passage only the narrow grid opens (a door, not a pocket by a wall)
narrow_fallback:
  min_cluster_size: 10        # cells
  min_distance_m: 0.5
