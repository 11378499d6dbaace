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
