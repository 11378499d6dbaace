#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/localization/kalman_beacon_mapper.h"
#include "entropy_explorer/core/localization/slam.h"

namespace entropy_explorer::localization {

/// What produces the position estimate (the launch argument `localization:=`).
enum class LocalizationMode {
  kParticleFilter,  ///< "pf": Slam (particle filter + the configured beacon mapper)
  kOdometry,        ///< "odometry": naive odometry (baseline)
  kGroundTruth,     ///< "ground_truth": the true position (oracle)
};
const char* ToString(LocalizationMode mode);
/// "pf", "odometry" or "ground_truth"; nullopt for anything else.
std::optional<LocalizationMode> ParseLocalizationMode(const std::string& name);

struct LocalizerConfig {
  LocalizationMode mode = LocalizationMode::kParticleFilter;
  /// The filter (kParticleFilter); in the oracle modes only slam.pf.init_std_m,
  /// slam.pf.process_noise_std_m and slam.mapper (the Kalman mapper's radius) are used.
  SlamConfig slam;
  /// kGroundTruth: standard deviation of the published position, metres (a tiny, positive
  /// value so the covariance stays positive definite for the mapper and for RViz).
  double ground_truth_std_m = 1e-3;

  ValidationErrors Validate() const;
};

/// The estimator behind the three modes, fed with absolute positions once per step.
///
/// - kParticleFilter: Slam::Step with the odometry increment odom_k - odom_{k-1} (zero on the
///   first step); the map is the configured mapper's.
/// - kOdometry: the estimate is the odometry position, its covariance the naive-odometry random
///   walk (init_std_m^2 + k sigma_p^2) I after k accepted steps; the map comes from a Kalman
///   mapper (SPEC section 6) fed with that pose and covariance.
/// - kGroundTruth: the estimate is the true position with covariance ground_truth_std_m^2 I; the
///   map again comes from a Kalman mapper fed with it (the best map Kalman fusion can make).
///
/// The odometry frame is assumed to start at the known start (as the simulator's does), so in
/// kOdometry the estimate is the odometry position itself. A refused step (non-finite input,
/// invalid camera covariance) changes nothing, not even the odometry reference: the next
/// accepted step predicts with the whole displacement since the last accepted one.
/// Not thread-safe.
class Localizer {
 public:
  /// Throws std::invalid_argument listing every problem when `config` does not validate.
  Localizer(const LocalizerConfig& config, const Vec2& start);

  /// One step. `odom_position_m`: the odometry position (odom frame); `relative_observations`:
  /// beacons relative to the robot (may be empty); `camera_cov`: R_cam, m^2; `true_position_m`:
  /// used only in kGroundTruth; `scan`: this step's LiDAR scan (kParticleFilter, optional).
  StepStatus Step(const Vec2& odom_position_m, const std::vector<Vec2>& relative_observations,
                  const Mat2& camera_cov, const Vec2& true_position_m = Vec2::Zero(),
                  const mapping::ScanView* scan = nullptr);
  /// The filter's tracking state (always kTracking in the oracle modes).
  TrackingState tracking_state() const {
    return slam_ ? slam_->tracking_state() : TrackingState::kTracking;
  }
  double injection_probability() const { return slam_ ? slam_->injection_probability() : 0.0; }
  /// The recovery's averages (kParticleFilter), nullptr in the oracle modes.
  const AugmentedMcl* recovery() const { return slam_ ? &slam_->recovery() : nullptr; }
  /// Particles in the filter (1 in the oracle modes).
  int NumParticles() const { return slam_ ? slam_->filter().NumParticles() : 1; }

  /// Map frame estimate, metres, and its covariance, m^2.
  Vec2 Mean() const;
  Mat2 Covariance() const;
  /// The particles (kParticleFilter), or the estimate alone in the oracle modes.
  std::vector<Vec2> Particles() const;
  BeaconSet Beacons() const;
  /// Slam's totals (kParticleFilter); in the oracle modes only steps and rejected_steps count.
  const SlamStats& stats() const;
  /// Effective sample size after the last correction (0 in the oracle modes).
  double NEff() const;
  LocalizationMode mode() const { return config_.mode; }
  const LocalizerConfig& config() const { return config_; }

 private:
  LocalizerConfig config_;
  std::unique_ptr<Slam> slam_;
  std::unique_ptr<KalmanBeaconMapper> oracle_mapper_;
  SlamStats oracle_stats_;
  std::optional<Vec2> last_odom_;
  Vec2 mean_ = Vec2::Zero();
  Mat2 cov_ = Mat2::Zero();
  int accepted_steps_ = 0;
};

}  // namespace entropy_explorer::localization
