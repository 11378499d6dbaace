#include "entropy_explorer/core/localization/kalman_beacon_mapper.h"

#include <Eigen/LU>
#include <stdexcept>

namespace entropy_explorer::localization {

void FuseGaussians(const Vec2& p1, const Mat2& cov1, const Vec2& p2, const Mat2& cov2, Vec2* p,
                   Mat2* cov) {
  const Mat2 info1 = cov1.inverse();
  const Mat2 info2 = cov2.inverse();
  Mat2 fused = (info1 + info2).inverse();
  fused = 0.5 * (fused + fused.transpose());
  const Vec2 mean = fused * (info1 * p1 + info2 * p2);
  *p = mean;  // p may alias p1 or p2
  *cov = fused;
}

KalmanBeaconMapper::KalmanBeaconMapper(const BeaconMapperConfig& config) : config_(config) {
  const ValidationErrors errors = config.Validate();
  if (!errors.empty()) throw std::invalid_argument("invalid BeaconMapperConfig: " + errors.front());
}

void KalmanBeaconMapper::Update(const std::vector<Vec2>& relative_observations,
                                const ParticleFilter& pf, const Mat2& camera_cov) {
  if (relative_observations.empty()) return;
  UpdateFromEstimate(relative_observations, pf.Mean(), pf.Covariance(), camera_cov);
}

void KalmanBeaconMapper::UpdateFromEstimate(const std::vector<Vec2>& relative_observations,
                                            const Vec2& pose, const Mat2& pose_cov,
                                            const Mat2& camera_cov) {
  const Mat2 obs_cov = pose_cov + camera_cov;
  const double r2 = config_.association_radius_m * config_.association_radius_m;
  for (const Vec2& z : relative_observations) {
    const Vec2 p_o = pose + z;
    int best = -1;
    double best_d2 = r2;
    for (int j = 0; j < static_cast<int>(beacons_.size()); ++j) {
      const double d2 = (beacons_[j].position - p_o).squaredNorm();
      if (d2 <= best_d2) {
        best_d2 = d2;
        best = j;
      }
    }
    if (best < 0) {
      BeaconEstimate b;
      b.id = static_cast<int>(beacons_.size());
      b.position = p_o;
      b.covariance = obs_cov;
      b.observation_count = 1;
      beacons_.push_back(b);
    } else {
      BeaconEstimate& b = beacons_[best];
      FuseGaussians(b.position, b.covariance, p_o, obs_cov, &b.position, &b.covariance);
      ++b.observation_count;
    }
  }
}

}  // namespace entropy_explorer::localization
