# State of the exploration goal selector, one message per step.
std_msgs/Header header
# state: "exploring", "paused", "stopped"
string state
# stop_reason: "" while running; "no_candidates", "coverage_reached", "time_limit", "stopped_by_user"
string stop_reason
float64 coverage
float64 normalized_entropy
# The current goal (map frame) and the score terms it was chosen with.
bool has_goal
geometry_msgs/Point goal
float64 goal_score
float64 goal_gradient
float64 goal_distance_m
float64 goal_visit
float64 goal_beacon_term
uint32 goals_selected
uint32 goals_blacklisted
# Where the current goal came from: "selector" (the selector's own window), "wider_window" (its
# wider distance window, when the own one was empty), "nearest_frontier" (the nearest reachable
# frontier cluster, when the selector found nothing while reachable frontier was left),
# "narrow_passage" (the nearest frontier reachable only through a passage the usual inflation
# closes, on the narrow-passage grid of ~inflation/narrow_margin_m).
string selection_source
uint32 wider_window_selections
uint32 nearest_frontier_selections
# goals through a passage only the narrow-passage grid opens (selection_source "narrow_passage")
uint32 narrow_passage_selections
# Goals moved out of the inflation band to the nearest reachable free cell.
uint32 goals_moved
# Frontier cells reachable from the robot (whole map) at the last selection cycle or at the stop;
# -1 = not counted yet. no_candidates means this fell below min_reachable_frontier_cells.
int32 reachable_frontier_cells
# At that count the robot's own cell was in the inflation band (plans start from the nearest free
# cell): reachable_frontier_cells = 0 then means boxed in by the inflation, not a complete map.
bool robot_in_inflation
