#pragma once

#include <ros/node_handle.h>

#include <string>

#include "entropy_explorer/core/localization/localizer.h"

namespace entropy_explorer::ros_params {

/// Everything the localization nodelet is configured with (private parameters, SI units;
/// defaults in config/localization.yaml, SPEC section 6).
struct LocalizationNodeConfig {
  /// ~mode (pf | odometry | ground_truth), ~beacon_mapper (kalman | particle | hybrid |
  /// fastslam), ~num_particles, ~init_std_m, ~process_noise_std_m, ~association_radius_m
  /// (filter and mapper), ~resample (adaptive | always), ~resample_threshold,
  /// ~mapper/{reservoir_size, vote_fraction, hybrid_switch_count, fastslam_gate_chi2,
  /// fastslam_new_landmark_chi2, new_beacon_chi2, confirm_observations, tentative_timeout_steps,
  /// merge_chi2}, ~association (mahalanobis | radius; filter and mapper),
  /// ~association_gate_chi2 (mapper), ~filter_association_gate_chi2, ~ground_truth_std_m, and ~seed: the run's master seed, given
  /// to the filter and mapper unchanged; they draw from DeriveSeed(seed, "particle_filter") and
  /// DeriveSeed(seed, "beacon_reservoir"), independent of the simulator's streams.
  localization::LocalizerConfig localizer;
  std::string mode_name = "pf";
  /// ~beacon_mapper as given; localizer.slam.mapper.type is parsed from it.
  std::string beacon_mapper_name = "kalman";
  /// ~sensors (beacons | lidar | both), ~lidar/* (the likelihood field, ~lidar/map_resolution_m)
  /// and ~recovery/* (augmented MCL): see config/localization.yaml.
  std::string sensors_name = "both";
  std::string resample_name = "adaptive";
  /// "mahalanobis" | "radius" (the report), for the filter and the mapper alike.
  std::string association_name = "mahalanobis";
  /// The known start (map frame): ~start [x, y] when set, else the start of ~world_file.
  std::string world_file;
  Vec2 start = Vec2::Zero();
  bool has_start = false;
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  /// `particles` (PoseArray of N poses) every this many steps; `beacons/markers` likewise.
  int particles_every_n_steps = 5;
  int markers_every_n_steps = 10;
  /// Covariance ellipses of beacons/markers span this many standard deviations along each
  /// principal axis (2 = the 86.5 % region of a 2D Gaussian).
  double markers_sigma_scale = 2.0;
  /// ExactTime synchronizer queue (steps kept while waiting for the matching message).
  int sync_queue_size = 50;

  ValidationErrors Validate() const;
  /// Whether the particle filter (or FastSLAM's) weighs with the LiDAR (not with beacons only).
  bool UsesScan() const;
  /// The beacon mapper's name, or "kalman" when no particle filter runs (odometry, truth).
  std::string MapperName() const;
};

/// Reads the localization's private parameters and resolves the start (loading ~world_file when
/// ~start is not given); throws ConfigError listing every problem, e.g. an unknown mode
/// ("parameter 'mode' must be one of pf, odometry, ground_truth; got 'x'"), N = 0, negative
/// noise or r_b <= 0.
LocalizationNodeConfig LoadLocalizationNodeConfig(const ros::NodeHandle& pnh);

}  // namespace entropy_explorer::ros_params
