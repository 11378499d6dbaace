# Per-step report of the planner nodelet, stamped t_k like `plan` (topic planner/status).
Header header
bool has_map
bool has_goal
# Why the planner planned at this step: "none" (kept the last plan), "new goal",
# "path blocked", "periodic".
string replan_reason
# Status of the last planning query, ToString(PlanStatus): "ok", "start blocked",
# "goal blocked", "start outside the grid", "goal outside the grid", "no path",
# "iteration limit"; "" before the first query.
string last_status
uint32 plans                   # planning queries so far
uint32 failures                # of which failed (any status but "ok")
uint32 path_poses              # poses in the current plan; 0 = the robot is told to stop
float64 path_length_m
float64 last_planning_time_ms  # wall clock of the last query: reporting only, never decisions
uint32 rejected_messages       # map / pose / goal messages refused (NaN, wrong frame, bad grid)
# The current plan squeezes through a narrow passage: it was planned on the narrow-passage grid
# (~inflation/narrow_margin_m) because the usual inflation left no path; narrow_plans counts such
# plans.
bool path_narrow
uint32 narrow_plans
# planner rrt: plans A* made because RRT ended at its iteration limit (~rrt/astar_fallback).
uint32 astar_fallbacks
