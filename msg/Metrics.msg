# Evaluation metrics against ground truth at one step.
std_msgs/Header header
uint64 step
float64 localization_error_m
float64 odometry_error_m
float64 beacon_mse_m2
uint32 beacons_true
uint32 beacons_mapped
uint32 beacons_missed
uint32 beacons_spurious
float64 normalized_entropy
float64 coverage
float64 path_length_m
float64 cross_track_error_m
uint32 collisions
float64 planning_time_ms
