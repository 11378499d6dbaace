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
