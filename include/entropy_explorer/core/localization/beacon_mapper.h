#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/localization/beacon.h"
#include "entropy_explorer/core/localization/beacon_association.h"
#include "entropy_explorer/core/localization/particle_filter.h"

namespace entropy_explorer::localization {

/// Which beacon mapper builds the map (the launch argument `beacon_mapper:=`; SPEC section 6,
/// "Beacon mappers").
enum class BeaconMapperType {
  kKalman,    ///< "kalman": one Kalman-fused Gaussian per beacon
  kParticle,  ///< "particle": a point cluster per beacon
  kHybrid,    ///< "hybrid": a point cluster, then Kalman fusion after hybrid_switch_count looks
  kFastSlam,  ///< "fastslam": per-particle landmark EKFs (FastSLAM 1.0)
};
/// "kalman", "particle", "hybrid" or "fastslam".
const char* ToString(BeaconMapperType type);
/// The type named `name` ("kalman", "particle", "hybrid", "fastslam"); nullopt for any other
/// string.
std::optional<BeaconMapperType> ParseBeaconMapperType(const std::string& name);

struct BeaconMapperConfig {
  BeaconMapperType type = BeaconMapperType::kKalman;
  /// kalman / particle / hybrid: kMahalanobis (gate and one-to-one) or kRadius (the report's
  /// nearest beacon within association_radius_m; particle / hybrid: the report's cluster vote).
  Association association = Association::kMahalanobis;
  /// r_b for kRadius association, metres.
  double association_radius_m = 1.0;
  /// kMahalanobis: an observation p_o = p̂ + z, P_o = C + R_cam may take beacon b when
  /// d^T (P_o + P_b)^-1 d <= this, d = p_o - b (squared Mahalanobis distance; chi-square with
  /// 2 dof: 9.21 = 99 %).
  double association_gate_chi2 = 9.21;
  /// kMahalanobis: an observation that takes no beacon starts one only when no free beacon is
  /// within this squared Mahalanobis distance (>= association_gate_chi2); in between it is
  /// ambiguous and not mapped.
  double new_beacon_chi2 = 40.0;
  /// Every mapper: a new beacon is tentative until it has this many observations (1 = confirmed
  /// at once, the report). Tentative beacons do not weight the particle filter, FastSLAM's
  /// particles, the metrics or the goal selector.
  int confirm_observations = 3;
  /// kalman / particle / hybrid: a tentative beacon not observed for this many steps is dropped
  /// (0 = never).
  int tentative_timeout_steps = 20;
  /// Every mapper: two confirmed beacons whose estimates agree within this squared Mahalanobis
  /// distance, d^T (P_a + P_b)^-1 d, and that were not observed in the same step are merged into
  /// the one with more observations (0 = never merge, the report).
  double merge_chi2 = 4.0;
  /// particle / hybrid: points kept per beacon (reservoir sampling bounds the memory).
  int reservoir_size = 4096;
  /// particle / hybrid: the best beacon takes a cluster when it has at least this share of votes.
  double vote_fraction = 0.5;
  /// hybrid: observations after which a beacon switches from its point cluster to Kalman fusion.
  int hybrid_switch_count = 20;
  /// fastslam: squared Mahalanobis gate for association (chi-square, 2 dof; 9.21 = 99 %).
  double fastslam_gate_chi2 = 9.21;
  /// fastslam: a new landmark starts only when every landmark's squared Mahalanobis distance
  /// exceeds this (>= the gate); observations between the two thresholds are ambiguous and
  /// ignored by that particle. Setting it equal to the gate gives the single-gate textbook rule,
  /// which starts a duplicate landmark for every outlier look (>= 1 % of them); and a particle's
  /// landmark EKFs ignore the jitter of its own sampled path, so they grow overconfident and
  /// real innovations exceed the 99 % gate more often than 1 %. 40 (about 6.3 sigma) keeps the
  /// map free of duplicates in the loop test (18.42, 99.99 %, still left 4 to 10 of them).
  double fastslam_new_landmark_chi2 = 40.0;
  /// Master seed; the reservoir draws from DeriveSeed(seed, "beacon_reservoir").
  std::uint64_t seed = 0;

  ValidationErrors Validate() const;
};

/// Builds the world-frame beacon map from relative observations and the particle cloud.
/// Implementations are not thread-safe.
class BeaconMapper {
 public:
  virtual ~BeaconMapper() = default;

  /// Called once per step after the particle filter's correction of this step (the pose
  /// estimate p̂ = pf.Mean(), C = pf.Covariance() and the particles come from `pf`).
  /// `relative_observations` are beacon positions relative to the robot (metres, map-aligned),
  /// `camera_cov` their noise covariance R_cam (m^2). Inputs must be finite.
  virtual void Update(const std::vector<Vec2>& relative_observations, const ParticleFilter& pf,
                      const Mat2& camera_cov) = 0;

  /// The published map; also the map the particle filter weights against.
  virtual BeaconSet Beacons() const = 0;
};

/// Makes the mapper config.type selects. Throws std::invalid_argument listing every error when
/// the config does not validate. kFastSlam returns a FastSlam used as a mapper over an external
/// particle filter; Slam runs FastSLAM as the full filter instead.
std::unique_ptr<BeaconMapper> MakeBeaconMapper(const BeaconMapperConfig& config);

}  // namespace entropy_explorer::localization
