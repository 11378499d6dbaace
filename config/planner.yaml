# Planner nodelet defaults (SPEC section 6 "A*", "RRT"). Units are in the names. Loaded into the
# planner's private namespace; launch arguments override planner and seed.
planner: astar                # astar | rrt
replan_every_n_steps: 20      # replan this often even without an event (and retry a failed goal); 0 = events only
goal_tolerance_m: 0.01        # a goal that moved less than this is the same goal
start_escape_radius_m: 0.5    # robot inside the inflation margin: plan from the nearest free cell within this
sync_queue_size: 10           # ExactTime queue of pose + exploration/goal
map_frame: map
inflation:
  robot_radius_m: 0.1         # the simulator's robot_radius_m
  margin_m: 0.2               # clearance kept beyond the robot radius
  occupied_threshold: 0.5     # a cell is an obstacle when P(occupied) > this
  unknown_penalty: 0.0        # extra cost (m) per unknown cell entered; 0 = unknown is free (report)
astar:
  max_expansions: 5000000     # then "iteration limit"
  smooth: true                # greedy line-of-sight shortcutting on the inflated grid
rrt:
  goal_bias: 0.1
  step_m: 0.5
  max_iterations: 5000
  smooth: true
