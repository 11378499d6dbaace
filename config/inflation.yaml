# The planning grid's inflation (SPEC section 6 "A*"), loaded into both the planner's and the
# exploration nodelet's private namespaces: the exploration's reachability (truthful stop, goal
# moves) must be the planner's. Units in the names. Override both with inflation_params:=FILE.
inflation:
  robot_radius_m: 0.1         # the simulator's robot_radius_m
  margin_m: 0.2               # blocked: within robot_radius_m + margin_m of an obstacle cell
  occupied_threshold: 0.5     # a cell is an obstacle when P(occupied) > this
  unknown_penalty: 0.0        # extra cost (m) per unknown cell entered; 0 = unknown is free (report)
  soft_margin_m: 0.0          # soft band beyond the blocked disc, m; 0 = none
  soft_cost_m: 0.0            # extra cost (m) per soft-band cell entered
  narrow_margin_m: 0.15       # narrow passages: margin of the fallback grid, m (< margin_m); -1 = off
  narrow_soft_cost_m: 0.5     # its soft band (out to the usual disc) costs this per cell entered
