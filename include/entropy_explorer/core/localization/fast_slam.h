#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "entropy_explorer/core/localization/beacon_mapper.h"
#include "entropy_explorer/core/localization/particle_filter.h"

namespace entropy_explorer::localization {

/// FastSLAM 1.0 (Montemerlo, Thrun, Koller, Wegbreit, AAAI 2002) for a position-only robot and
/// point beacons observed relative to it (z = b - x + v, v ~ N(0, R_cam), so the measurement
/// Jacobian with respect to the beacon is I). Every particle carries its own map of 2x2 EKFs.
/// Per particle: the step's observations are assigned one-to-one (AssignGreedy, maximum
/// likelihood first) to the landmarks whose innovation passes the chi-square gate
/// nu^T S^-1 nu <= fastslam_gate_chi2, S = Sigma + R_cam, as the map was before the step;
/// EKF update mu += K nu, Sigma = (I - K) Sigma, K = Sigma S^-1; the particle's weight is
/// multiplied by N(nu; 0, S) when the landmark is confirmed (it had confirm_observations
/// observations), else by p0. When no landmark is assigned the weight is multiplied by
/// p0 = N at the gate boundary for S = 2 R_cam (the likelihood a fresh landmark would give the
/// same observation again at the edge of the gate), and a new, tentative landmark starts at
/// (x + z, R_cam) if no landmark left free by the other observations is within
/// fastslam_new_landmark_chi2 either (otherwise the observation is ambiguous and not mapped by
/// this particle). Then confirmed duplicates in the particle's map are merged (FindMerges with
/// merge_chi2, FuseGaussians). Tentative landmarks are not dropped.
/// The published map is the map of the highest-weight particle.
///
/// Two ways to use it:
/// - full filter ("FastSLAM mode", what Slam does): Initialize / Predict / Correct; it owns its
///   particles (a ParticleFilter used for predict, weights and resampling only);
/// - BeaconMapper over an external ParticleFilter: Update() follows that filter's resampling via
///   ParticleFilter::Ancestors() and updates every particle's map, leaving the weights to it.
/// Maps are shared between particles after resampling and copied only when written
/// (copy-on-write of each particle's landmark vector). Not thread-safe.
class FastSlam : public BeaconMapper {
 public:
  struct Landmark {
    Vec2 mean = Vec2::Zero();
    Mat2 covariance = Mat2::Identity();
    int observation_count = 0;
  };
  using LandmarkMap = std::vector<Landmark>;

  /// Throws std::invalid_argument when either config does not validate.
  FastSlam(const ParticleFilterConfig& pf_config, const BeaconMapperConfig& config);
  FastSlam(const FastSlam&) = delete;
  FastSlam& operator=(const FastSlam&) = delete;

  /// Particles from N(start, init_std_m^2 I), every map empty.
  void Initialize(const Vec2& start);
  void Predict(const Vec2& displacement_m);
  /// Weights every particle by its maps' innovation likelihoods, updates the maps, resamples per
  /// the particle filter config. Stats count the observations associated / new in the
  /// highest-weight particle. Inputs must be finite.
  /// `extra_log_likelihoods` (optional, one per particle, e.g. the LiDAR's) are added to each
  /// particle's log-likelihood; with `weigh_observations` false the observations still update
  /// every particle's map but add nothing to its weight (the LiDAR alone weighs). With
  /// `update_maps` false the observations weigh (as they would) but no map changes (a filter
  /// that may be lost must not map beacons where it thinks it is).
  CorrectionStats Correct(const std::vector<Vec2>& relative_observations, const Mat2& camera_cov,
                          const std::vector<double>* extra_log_likelihoods = nullptr,
                          bool weigh_observations = true, bool update_maps = true);

  void Update(const std::vector<Vec2>& relative_observations, const ParticleFilter& pf,
              const Mat2& camera_cov) override;
  BeaconSet Beacons() const override;

  Vec2 Mean() const { return pf_.Mean(); }
  Mat2 Covariance() const { return pf_.Covariance(); }
  /// The particle positions and weights of the full filter.
  const ParticleFilter& particles() const { return pf_; }
  /// The same, for the recovery's injection (ReplaceParticles keeps every particle's map; the
  /// count must not change, so no AppendParticles).
  ParticleFilter& mutable_particles() { return pf_; }
  /// Particle i's map.
  const LandmarkMap& MapOf(int i) const { return *maps_[i]; }

  /// Updates one particle's map with all observations from pose `x`; returns the log-likelihood
  /// added to its weight. Counts the associated and new observations when the pointers are set
  /// (ambiguous observations count as neither). Not reentrant (shares scratch buffers).
  double UpdateMap(const Vec2& x, const std::vector<Vec2>& relative_observations,
                   const Mat2& camera_cov, std::shared_ptr<LandmarkMap>* map, int* associated,
                   int* created) const;

 private:
  // Per observation, the landmark indices that some particle's map might associate with it
  // (ascending): indices[offsets[o] .. offsets[o+1]).
  struct Candidates {
    std::vector<int> offsets;
    std::vector<int> indices;
  };
  static constexpr int kMaxListed = 64;

  void FollowResampling(const ParticleFilter& pf);
  void PruneCandidates(const ParticleFilter& pf, const std::vector<Vec2>& relative_observations,
                       const Mat2& camera_cov);
  // UpdateMap looking, per observation, only at `pruned`'s indices (all landmarks when `pruned`
  // is null or lists more than kMaxListed): the same result as the full scan, since every
  // observation is associated against the map as it was before the step.
  // With `write` false the map is left as it is and only the log-likelihood (the same) is
  // returned.
  double UpdateMapPruned(const Vec2& x, const std::vector<Vec2>& relative_observations,
                         const Mat2& camera_cov, std::shared_ptr<LandmarkMap>* map, int* associated,
                         int* created, const Candidates* pruned, bool write = true) const;

  // Merges the duplicates FindMerges finds among the landmarks of updated_.
  void MergeDuplicates(std::shared_ptr<LandmarkMap>* map) const;

  BeaconMapperConfig config_;
  ParticleFilter pf_;
  std::vector<std::shared_ptr<LandmarkMap>> maps_;
  std::shared_ptr<LandmarkMap> best_map_;
  // The filter whose resampling the maps follow: &pf_, or the external one of Update().
  const ParticleFilter* followed_ = nullptr;
  std::uint64_t followed_resample_count_ = 0;
  std::vector<double> log_likelihoods_;
  std::vector<std::shared_ptr<LandmarkMap>> maps_tmp_;
  Candidates candidates_;
  // UpdateMap's scratch.
  mutable std::vector<AssociationCandidate> gated_, near_;
  mutable std::vector<int> owner_, updated_;
  mutable std::vector<char> ambiguous_;
  mutable std::vector<double> cost_;
  mutable BeaconSet as_beacons_;
  std::vector<double> box_lo_x_, box_lo_y_, box_hi_x_, box_hi_y_, box_trace_;
};

}  // namespace entropy_explorer::localization
