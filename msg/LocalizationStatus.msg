# Localization bookkeeping, one message per step (stamped with the step's time), published
# after the step's pose, tf, beacons/map, particles and markers.
std_msgs/Header header
# pf | odometry | ground_truth, and the beacon mapper (kalman | particle | hybrid | fastslam).
string mode
string beacon_mapper
# Distinct step stamps handled (accepted + rejected).
uint32 steps
# Steps whose observation list was empty (nothing in view: predict only).
uint32 empty_observation_steps
# Steps refused without any state change (the last estimate is re-published), by reason:
# observation message with a NaN/Inf position, with a covariance that is not finite, symmetric
# and positive definite, or not in the base frame; odometry that is non-finite or not in the
# odom frame.
uint32 rejected_nonfinite_observations
uint32 rejected_bad_covariance
uint32 rejected_wrong_frame
uint32 rejected_odometry
# Re-sent stamps answered with the stored outputs, and stamps older than the last one dropped.
uint32 resent_steps
uint32 old_stamps_dropped
# The filter (pf mode): resamplings, corrections skipped because every weight was -inf, and
# the effective sample size after the last correction.
uint32 resamples
uint32 degenerate_corrections
float64 n_eff
# Confirmed beacons in beacons/map (tentative ones are not counted).
uint32 beacons_mapped
