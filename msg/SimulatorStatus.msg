# Simulator bookkeeping, one message per step (stamped with the step's time).
std_msgs/Header header
uint64 step
uint32 collisions
# cmd_vel messages rejected (NaN, Inf, faster than max_command_speed_mps).
uint32 rejected_commands
# Lockstep watchdog: steps re-sent because no command came, and steps advanced without one.
uint32 watchdog_resends
uint32 watchdog_advances
float64 path_length_m
# Injected faults (~faults_file) acting at this step: their kinds ("kidnap", "beacon_blackout",
# "lidar_dropout", "odometry_bias", "beam_noise") and their indices in the file's list. A kidnap
# is listed at the one step it is applied.
string[] active_faults
uint32[] active_fault_indices
# Kidnaps applied so far.
uint32 kidnaps
# Step listeners acking on simulator/step_ack (the simulator stays at most
# ~step_listeners/max_lag_steps ahead of each), and those dropped for not acking in time.
uint32 step_listeners
uint32 step_listeners_dropped
# Subscribers outside the nodelet manager (rosbag record, rostopic, RViz) on topics only the
# manager publishes: the simulator stays at most ~remote_subscribers/max_lag_messages ahead of
# what each has read. Those ignored for holding it too long, and the messages they report having
# dropped (their subscription queue was full; 0 when paced).
uint32 remote_subscribers
uint32 remote_subscribers_ignored
uint64 remote_messages_dropped
