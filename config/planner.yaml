# Planner nodelet defaults (SPEC section 6 "A*", "RRT"). Units are in the names. Loaded into the
# planner's private namespace; launch arguments override planner and seed. The inflation
# (the planning grid's blocked disc and soft band) is config/inflation.yaml, shared with the
# exploration nodelet.
planner: astar                # astar | rrt
replan_every_n_steps: 20      # replan this often even without an event (and retry a failed goal); 0 = events only
goal_tolerance_m: 0.01        # a goal that moved less than this is the same goal
start_escape_radius_m: 0.5    # robot inside the inflation margin: plan from the nearest free cell within this
sync_queue_size: 10           # ExactTime queue of pose + exploration/goal
map_frame: map
astar:
  max_expansions: 5000000     # then "iteration limit"
  smooth: true                # greedy line-of-sight shortcutting on the inflated grid
rrt:
  goal_bias: 0.1
  step_m: 0.5
  max_iterations: 5000
  smooth: true
  astar_fallback: true        # RRT ends at max_iterations without a path: plan with A* instead (false: fail)
