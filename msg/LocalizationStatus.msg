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
# beacons | lidar | both: what weighs the particles (~sensors).
string sensors
# tracking | uncertain | recovering (augmented MCL, SPEC section 9), the injection probability
# p = max(0, 1 - w_fast / w_slow) and the short/long averages of the per-term likelihood.
string tracking_state
float64 injection_probability
float64 w_fast
float64 w_slow
# Steps weighed with the LiDAR, steps spent uncertain / recovering, particles injected.
uint32 lidar_steps
uint32 uncertain_steps
uint32 recovering_steps
uint64 injected_particles
# Beams the alarm counted as misses because, from the estimate, they would have seen through a
# mapped wall to end where they did (~recovery/see_through_margin_m), since the start.
uint64 see_through_beams
# Beacon sightings the alarm counted as missing since the start: per step, the confirmed beacons
# within ~recovery/expected_beacon_range_m of the estimate, in clear view on the filter's map,
# that no observation matched.
uint64 unseen_beacons
# Particles in the filter after this step.
uint32 particles
# Scans refused (wrong frame, bad geometry); such a step runs without the LiDAR.
uint32 rejected_scans
