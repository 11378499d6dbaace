#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "entropy_explorer/core/localization/beacon_mapper.h"
#include "entropy_explorer/core/localization/fast_slam.h"
#include "entropy_explorer/core/localization/likelihood_field.h"
#include "entropy_explorer/core/localization/particle_filter.h"
#include "entropy_explorer/core/localization/recovery.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::localization {

/// Which measurements weigh the particles (`localization_sensors:=`).
enum class Sensors {
  kBeacons,  ///< the report: beacon observations only, no recovery
  kLidar,    ///< the LiDAR against the robot's own map (beacons are still mapped)
  kBoth,
};
const char* ToString(Sensors sensors);
/// "beacons", "lidar" or "both"; nullopt for anything else.
std::optional<Sensors> ParseSensors(const std::string& name);

/// The LiDAR model on the filter's own map (config/localization.yaml's lidar block; the map's
/// cells are SlamConfig::lidar_map_resolution_m = 0.05 m): 60 beams with sigma_hit_m 0.09,
/// obstacles are cells with obstacle_hits = 2 endpoints (and not known free), an endpoint off
/// the known cells scores as if unknown_distance_m = 0.09 m from an obstacle (about what a known
/// free cell by a wall scores), and beams ending within frontier_radius_m = 0.15 m of the map's
/// frontier are not scored (README, "Localization that holds").
LikelihoodFieldConfig OwnMapLikelihoodField();

struct SlamConfig {
  ParticleFilterConfig pf;
  /// mapper.type == kFastSlam runs FastSlam as the whole filter (with pf's particle settings);
  /// FastSLAM weighs with its beacons and the LiDAR as `sensors` says, with the same recovery.
  BeaconMapperConfig mapper;
  Sensors sensors = Sensors::kBoth;
  /// The LiDAR model and the filter's own log-odds map it is weighed against (built from the
  /// scans at the estimate, only while tracking), cell size in metres.
  LikelihoodFieldConfig lidar = OwnMapLikelihoodField();
  mapping::OccupancyGridConfig lidar_map;
  double lidar_map_resolution_m = 0.05;
  /// Divergence detection and particle injection (with the LiDAR only).
  RecoveryConfig recovery;
  /// Gate of the candidate scoring during recovery (chi-square, 2 dof).
  double recovery_gate_chi2 = 9.21;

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
  /// Steps weighed with the LiDAR, steps in each non-tracking state, particles injected.
  int lidar_steps = 0;
  int uncertain_steps = 0;
  int recovering_steps = 0;
  int64_t injected_particles = 0;
  /// Beams the alarm counted as seen through a mapped wall (RecoveryConfig::see_through_margin_m).
  int64_t see_through_beams = 0;
  /// Beacon sightings the alarm counted as missing (RecoveryConfig::expected_beacon_range_m):
  /// per step, the confirmed beacons in view of the mean that no observation matched.
  int64_t unseen_beacons = 0;
  /// The correction of the last accepted step.
  CorrectionStats last;
};

/// The localization pipeline of one step (SPEC section 6): particle filter predict, correction
/// against the mapper's current beacons, mapper update; or the FastSLAM filter when
/// config.mapper.type == kFastSlam. Map frame, metres. Not thread-safe.
class Slam {
 public:
  /// The start position is known (SPEC section 5). Throws std::invalid_argument listing every
  /// problem when `config` does not validate.
  Slam(const SlamConfig& config, const Vec2& start);

  /// One step: `odom_displacement_m` is the odometry increment u*dt since the last step;
  /// `relative_observations` the beacons seen now relative to the robot (may be empty: nothing
  /// in view); `camera_cov` their noise covariance R_cam, m^2. Non-finite input or an invalid
  /// covariance is refused with a status and changes nothing.
  /// `scan` (optional; its origin is ignored, the estimate is used) is the LiDAR scan of this
  /// step in the sensor frame, which is map-aligned here (yaw 0); used unless sensors is
  /// kBeacons.
  StepStatus Step(const Vec2& odom_displacement_m, const std::vector<Vec2>& relative_observations,
                  const Mat2& camera_cov, const mapping::ScanView* scan = nullptr);

  Vec2 Mean() const;
  Mat2 Covariance() const;
  std::vector<Vec2> Particles() const;
  /// The particle filter holding the particles and weights (FastSLAM's own in FastSLAM mode).
  const ParticleFilter& filter() const;
  BeaconSet Beacons() const;
  const SlamStats& stats() const { return stats_; }
  const SlamConfig& config() const { return config_; }
  bool fastslam_mode() const { return fastslam_ != nullptr; }
  TrackingState tracking_state() const { return mcl_.state(); }
  const AugmentedMcl& recovery() const { return mcl_; }
  /// The recovery's injection probability max(0, 1 - w_fast / w_slow) after the last step.
  double injection_probability() const { return mcl_.InjectionProbability(); }
  /// The filter's own LiDAR map (null until the first scan) and its likelihood field.
  const mapping::OccupancyGrid* lidar_map() const { return lidar_map_.get(); }
  const LikelihoodField& likelihood_field() const { return field_; }

 private:
  /// With lidar.frontier_radius_m > 0, the beams whose endpoint at `mean` lies on a known cell
  /// and not near the map's frontier (LikelihoodField::NearFrontier): an endpoint off the
  /// known cells at the estimate adds (nearly) the same constant to every particle, and one at
  /// the frontier favours lag. With 0, every beam.
  BeamEndpoints ScoredBeams(const BeamEndpoints& beams, const Vec2& mean) const;
  /// The LiDAR log-likelihood of every particle of `particles` into lidar_ll_.
  void LidarWeights(const ParticleFilter& particles, const BeamEndpoints& beams);
  /// Injects particles into `pf` (the particle filter's or FastSLAM's; FastSLAM's keep their
  /// landmark maps: the particle count does not change there).
  void Recover(ParticleFilter* pf, const BeamEndpoints& beams,
               const std::vector<Vec2>& relative_observations, const BeaconSet& beacons,
               const Mat2& camera_cov);
  /// Drops the far candidates (farther than near_radius_m from `mean`) until a far place has
  /// kept beating the near ones for far_confirm_steps.
  void ConfirmFar(const Vec2& mean, std::vector<Candidate>* candidates);
  void IntegrateScan(const mapping::ScanView& scan);

  SlamConfig config_;
  std::unique_ptr<ParticleFilter> pf_;
  std::unique_ptr<BeaconMapper> mapper_;
  std::unique_ptr<FastSlam> fastslam_;
  SlamStats stats_;
  LikelihoodField field_;
  AugmentedMcl mcl_;
  std::unique_ptr<mapping::OccupancyGrid> lidar_map_;
  /// Endpoint counts on lidar_map_'s grid (only with lidar.obstacle_hits > 0).
  mapping::HitCounts hits_;
  std::mt19937_64 recovery_rng_;
  /// Whether the last step fitted well enough for the maps to grow (tracking, step p at most
  /// uncertain_p); FastSLAM's landmarks follow it a step late.
  bool maps_open_ = true;
  int next_injection_step_ = 0;
  /// A far place recovery proposed and is confirming (RecoveryConfig::far_confirm_steps): its
  /// offset from the estimate and the step it was first proposed.
  struct FarHypothesis {
    Vec2 offset;
    int since_step;
  };
  std::optional<FarHypothesis> far_hypothesis_;
  std::vector<double> lidar_ll_;
  std::vector<int> touched_;
};

}  // namespace entropy_explorer::localization
