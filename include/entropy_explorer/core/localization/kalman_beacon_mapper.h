#pragma once

#include <vector>

#include "entropy_explorer/core/localization/beacon_mapper.h"

namespace entropy_explorer::localization {

/// Information-form fusion of two Gaussian estimates of one point (the report's Kalman update):
/// P = (P1^-1 + P2^-1)^-1, p = P (P1^-1 p1 + P2^-1 p2). Covariances must be positive definite.
void FuseGaussians(const Vec2& p1, const Mat2& cov1, const Vec2& p2, const Mat2& cov2, Vec2* p,
                   Mat2* cov);

/// The report's Kalman beacon mapper: each observation becomes p_o = p̂ + z, P_o = C + R_cam; it
/// is fused into its beacon, or else starts a new, tentative beacon (p_o, P_o). Its beacon is the
/// nearest within r_b (kRadius) or the one AssociateGated assigns (kMahalanobis). After the
/// fusion: beacons with confirm_observations observations are confirmed, tentative ones unseen
/// for tentative_timeout_steps steps are dropped, and FindMerges' duplicates are fused
/// (FuseGaussians, the observation counts added). Beacon ids are never reused.
class KalmanBeaconMapper : public BeaconMapper {
 public:
  /// Throws std::invalid_argument when `config` does not validate.
  explicit KalmanBeaconMapper(const BeaconMapperConfig& config);

  void Update(const std::vector<Vec2>& relative_observations, const ParticleFilter& pf,
              const Mat2& camera_cov) override;
  /// The same step for a given pose estimate and its covariance C (for tests and other filters).
  void UpdateFromEstimate(const std::vector<Vec2>& relative_observations, const Vec2& pose,
                          const Mat2& pose_cov, const Mat2& camera_cov);
  BeaconSet Beacons() const override { return beacons_; }

 private:
  // Per observation, the index of the beacon it is fused into, or a new beacon's index.
  void AssociateRadius(const std::vector<Vec2>& positions, const Mat2& obs_cov,
                       std::vector<int>* updated);
  void AssociateMahalanobis(const std::vector<Vec2>& positions, const Mat2& obs_cov,
                            std::vector<int>* updated);
  void AddBeacon(const Vec2& position, const Mat2& covariance);
  void Maintain(const std::vector<int>& updated);

  BeaconMapperConfig config_;
  BeaconSet beacons_;
  std::vector<int> last_seen_step_;  // parallel to beacons_
  int step_ = 0;
  int next_id_ = 0;
};

}  // namespace entropy_explorer::localization
