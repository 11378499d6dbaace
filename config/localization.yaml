# Localization defaults (SPEC section 6). Units are in the names. Loaded into the localization
# nodelet's private namespace; launch arguments override mode, beacon_mapper, seed and
# world_file.
mode: pf                      # pf | odometry (naive odometry baseline) | ground_truth (oracle)
beacon_mapper: kalman         # kalman | particle | hybrid | fastslam
num_particles: 1000           # N
init_std_m: 0.05              # particles ~ N(start, 0.05^2 I)
process_noise_std_m: 0.01     # sigma_p = sigma_u * dt = 0.1 m/s * 0.1 s
# Beacon association, for the filter and the mapper alike (config/association_report.yaml
# restores the report's). Gates are squared Mahalanobis distances d^T S^-1 d, chi-square 2 dof.
association: mahalanobis      # mahalanobis (gate, one-to-one per step) | radius (report)
association_gate_chi2: 9.21   # mapper: an observation may take a beacon within this (99 %)
filter_association_gate_chi2: 40.0  # filter: looks within this weigh (= mapper/new_beacon_chi2)
association_radius_m: 1.0     # radius: r_b, metres
resample: adaptive            # adaptive (when N_eff < resample_threshold * N) | always (report)
resample_threshold: 0.5
kld:                          # KLD-sampling (Fox 2003): the count adapts at each resampling
  enabled: true               # (FastSLAM keeps num_particles: a landmark map per particle)
  epsilon: 0.01               # amcl kld_err
  z: 2.33                     # upper normal quantile of 0.99 (amcl kld_z = 0.99 means this)
  min_particles: 100
  max_particles: 5000
  bin_size_m: 0.1             # support bins, x and y
mapper:
  new_beacon_chi2: 40.0       # mahalanobis: a new beacon only beyond this from every free one
  confirm_observations: 3     # a new beacon is tentative until this many looks (1 = report)
  tentative_timeout_steps: 20 # drop a tentative beacon unseen this many steps (0 = never)
  merge_chi2: 4.0             # merge confirmed duplicates within this (0 = never, report)
  reservoir_size: 4096        # particle / hybrid: points kept per beacon
  vote_fraction: 0.5          # particle / hybrid: share of the cluster a beacon needs to win it
  hybrid_switch_count: 20     # hybrid: observations before a beacon switches to Kalman fusion
  fastslam_gate_chi2: 9.21    # fastslam: association gate (chi-square 2 dof, 99 %)
  fastslam_new_landmark_chi2: 40.0  # fastslam: a new landmark only beyond this (about 6.3 sigma)
ground_truth_std_m: 0.001     # ground_truth mode: sigma of the published (true) position
map_frame: map
odom_frame: odom
base_frame: base_link
particles_every_n_steps: 5    # the PoseArray of N poses is large: publish every 5th step
markers_every_n_steps: 10     # beacons/markers every 10th step
markers_sigma_scale: 2.0      # ellipse half-axes = 2 sigma (86.5 % of a 2D Gaussian)
sync_queue_size: 50           # ExactTime odom + beacons/observed (+ ground_truth) queue
# The LiDAR in the filter (SPEC section 9): likelihood field against the filter's own log-odds
# map, built from the scans at the estimate while tracking. beacons reproduces the report.
sensors: both                 # beacons | lidar | both
lidar:
  beams: 60                   # beams scored per scan (evenly spaced over the 120)
  beam_weight: 0.3            # per-beam exponent (< 1: neighbouring beams are correlated)
  sigma_hit_m: 0.09           # endpoint spread around the nearest obstacle
  z_hit: 0.9                  # mixture: hit Gaussian
  z_rand: 0.1                 # mixture: uniform random returns over [0, z_max_m]
  z_max_m: 5.0                # the LiDAR's range
  max_distance_m: 0.5         # distance transform clamp
  obstacle_hits: 2            # obstacle cells: at least 2 scan endpoints fell in them and
                              # L > -known_log_odds (0 = by log-odds, L >= occupied_log_odds;
                              # grazing rays wear a log-odds wall's face away)
  occupied_log_odds: 2.0      # with obstacle_hits 0: obstacles are L >= 2 (P >= 0.88)
  known_log_odds: 1.0         # endpoints on cells neither obstacles nor free with L <= -1 ...
  unknown_distance_m: 0.09    # ... as if this far from an obstacle (a free cell by a wall)
  frontier_radius_m: 0.15     # beams ending this near the map's frontier (untouched cells next
                              # to known free ones) or off the known cells are not scored: at
                              # the map's edge a lagging particle fits better (0 = score all)
  fill_ray_gaps: true         # an untouched cell between known free ones is known free (at
                              # 0.05 m cells the rays leave gaps from 1 m out)
  min_obstacle_cells: 100     # the LiDAR weighs only once the map has this many obstacle cells
  map_resolution_m: 0.05      # cell size of the filter's own map
recovery:                     # augmented MCL (Probabilistic Robotics 8.3.5), with the LiDAR only
  enabled: true
  alpha_slow: 0.001           # amcl recovery_alpha_slow
  alpha_fast: 0.1             # amcl recovery_alpha_fast
  uncertain_p: 0.3            # p = 1 - w_fast / w_slow above this: uncertain (maps not extended)
  recover_p: 0.5              # above this: recovering, p * N particles injected per step
  warmup_steps: 50            # steps before the averages may raise an alarm
  scan_candidates: 2000       # random known-free cells scored per recovering step ...
  keep_candidates: 20         # ... with every (beacon - observation) pair; the best 20 seed ...
  keep_within: 3.0            # ... (those within this log-likelihood of the best) ...
  injection_std_m: 0.1        # ... the injected particles with this spread
  min_gain: 5.0               # inject only at poses fitting this much better than the estimate
  cooldown_steps: 10          # steps between injections
  candidate_clearance_m: 0.1  # candidate cells at least this far from mapped obstacles
  near_radius_m: 2.0          # near before far: this many more candidates within this radius of
  near_candidates: 200        # the estimate; a farther one must fit better than the estimate and
  far_gain: 5.0               # every near one by this (log-likelihood) to be kept
  far_confirm_steps: 20       # ... and keep doing so for this many steps before particles go
                              # there (near ones only meanwhile; 0 = at once)
  max_unjudged_steps: 10      # back to tracking after this many steps in a row with too few
                              # beams on known cells to judge the fit (new ground, where the
                              # maps would otherwise stay frozen; 0 = wait for a judged step)
  see_through_margin_m: 0.3   # the alarm counts a beam ending on unknown ground as a miss when
                              # its ray crossed a mapped obstacle more than this before its end
                              # (seen through a wall; 0 = off)
  expected_beacon_range_m: 9.5   # a confirmed beacon this near the estimate, in clear view on the
  expected_beacon_radius_m: 1.0  # filter's map (known free cells all the way), and no
  expected_beacon_misses: 5      # observation this near it: counts as this many misses in the
                              # alarm and as one capped beacon miss in a recovery candidate's
                              # score; keep the range under the camera's (10 m). Steps with no
                              # observation at all are not judged so. 0 = off
  gate_chi2: 9.21             # beacon term of a candidate capped at -0.5 * this
