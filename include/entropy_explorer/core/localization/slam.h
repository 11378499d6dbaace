#pragma once

#include <memory>
#include <vector>

#include "entropy_explorer/core/localization/beacon_mapper.h"
#include "entropy_explorer/core/localization/fast_slam.h"
#include "entropy_explorer/core/localization/particle_filter.h"

namespace entropy_explorer::localization {

struct SlamConfig {
  ParticleFilterConfig pf;
  /// mapper.type == "fastslam" runs FastSlam as the whole filter (with pf's particle settings).
  BeaconMapperConfig mapper;

  /// Every problem of both parts.
  ValidationErrors Validate() const;
};

/// Outcome of one Slam::Step. Anything but kOk left the state untouched.
enum class StepStatus {
  kOk,
  kNonFiniteOdometry,
  kNonFiniteObservation,
  kInvalidCameraCovariance,  ///< not finite, not symmetric or not positive definite
};
const char* ToString(StepStatus status);

/// Totals since construction.
struct SlamStats {
  int steps = 0;
  int rejected_steps = 0;
  int associated_observations = 0;
  int new_beacon_observations = 0;
  int degenerate_corrections = 0;
  int resamples = 0;
  /// The correction of the last accepted step.
  CorrectionStats last;
};

/// The localization pipeline of one step (SPEC section 6): particle filter predict, correction
/// against the mapper's current beacons, mapper update; or the FastSLAM filter when
/// config.mapper.type == "fastslam". Map frame, metres. Not thread-safe.
class Slam {
 public:
  /// The start position is known (SPEC section 5). Throws std::invalid_argument listing every
  /// problem when `config` does not validate.
  Slam(const SlamConfig& config, const Vec2& start);

  /// One step: `odom_displacement_m` is the odometry increment u*dt since the last step;
  /// `relative_observations` the beacons seen now relative to the robot (may be empty: nothing
  /// in view); `camera_cov` their noise covariance R_cam, m^2. Non-finite input or an invalid
  /// covariance is refused with a status and changes nothing.
  StepStatus Step(const Vec2& odom_displacement_m, const std::vector<Vec2>& relative_observations,
                  const Mat2& camera_cov);

  Vec2 Mean() const;
  Mat2 Covariance() const;
  std::vector<Vec2> Particles() const;
  /// The particle filter holding the particles and weights (FastSLAM's own in FastSLAM mode).
  const ParticleFilter& filter() const;
  BeaconSet Beacons() const;
  const SlamStats& stats() const { return stats_; }
  const SlamConfig& config() const { return config_; }
  bool fastslam_mode() const { return fastslam_ != nullptr; }

 private:
  SlamConfig config_;
  std::unique_ptr<ParticleFilter> pf_;
  std::unique_ptr<BeaconMapper> mapper_;
  std::unique_ptr<FastSlam> fastslam_;
  SlamStats stats_;
};

}  // namespace entropy_explorer::localization
