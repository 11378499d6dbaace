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
