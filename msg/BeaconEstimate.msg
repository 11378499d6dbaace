# One mapped beacon, in the map frame.
uint32 id
geometry_msgs/Point position
# 2x2 row-major position covariance, m^2.
float64[4] covariance
uint32 observation_count
# False while the beacon is tentative (fewer than confirm_observations observations): the
# particle filter, the metrics and the goal selector ignore it.
bool confirmed
