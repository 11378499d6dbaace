#include "entropy_explorer/core/localization/kalman_beacon_mapper.h"

#include <Eigen/LU>
#include <algorithm>

#include "entropy_explorer/core/common/validation.h"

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
  ThrowIfErrors(config.Validate(), "invalid BeaconMapperConfig:");
}

void KalmanBeaconMapper::Update(const std::vector<Vec2>& relative_observations,
                                const ParticleFilter& pf, const Mat2& camera_cov) {
  if (relative_observations.empty()) {
    UpdateFromEstimate(relative_observations, Vec2::Zero(), Mat2::Zero(), camera_cov);
    return;
  }
  UpdateFromEstimate(relative_observations, pf.Mean(), pf.Covariance(), camera_cov);
}

void KalmanBeaconMapper::UpdateFromEstimate(const std::vector<Vec2>& relative_observations,
                                            const Vec2& pose, const Mat2& pose_cov,
                                            const Mat2& camera_cov) {
  ++step_;
  const Mat2 obs_cov = pose_cov + camera_cov;
  std::vector<Vec2> positions;
  positions.reserve(relative_observations.size());
  for (const Vec2& z : relative_observations) positions.push_back(pose + z);
  std::vector<int> updated;
  if (config_.association == Association::kRadius) {
    AssociateRadius(positions, obs_cov, &updated);
  } else {
    AssociateMahalanobis(positions, obs_cov, &updated);
  }
  Maintain(updated);
}

void KalmanBeaconMapper::AddBeacon(const Vec2& position, const Mat2& covariance) {
  BeaconEstimate b;
  b.id = next_id_++;
  b.position = position;
  b.covariance = covariance;
  b.observation_count = 1;
  b.confirmed = config_.confirm_observations <= 1;
  beacons_.push_back(b);
  last_seen_step_.push_back(step_);
}

void KalmanBeaconMapper::AssociateRadius(const std::vector<Vec2>& positions, const Mat2& obs_cov,
                                         std::vector<int>* updated) {
  const double r2 = config_.association_radius_m * config_.association_radius_m;
  for (const Vec2& p_o : positions) {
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
      AddBeacon(p_o, obs_cov);
      best = static_cast<int>(beacons_.size()) - 1;
    } else {
      BeaconEstimate& b = beacons_[best];
      FuseGaussians(b.position, b.covariance, p_o, obs_cov, &b.position, &b.covariance);
      ++b.observation_count;
    }
    updated->push_back(best);
  }
}

void KalmanBeaconMapper::AssociateMahalanobis(const std::vector<Vec2>& positions,
                                              const Mat2& obs_cov, std::vector<int>* updated) {
  const std::vector<int> assigned =
      AssociateGated(positions, obs_cov, beacons_, config_.association_gate_chi2,
                     config_.new_beacon_chi2, /*confirmed_only=*/false);
  for (size_t o = 0; o < positions.size(); ++o) {
    const int j = assigned[o];
    if (j == kAmbiguous) continue;
    if (j == kNewBeacon) {
      AddBeacon(positions[o], obs_cov);
      updated->push_back(static_cast<int>(beacons_.size()) - 1);
      continue;
    }
    BeaconEstimate& b = beacons_[j];
    FuseGaussians(b.position, b.covariance, positions[o], obs_cov, &b.position, &b.covariance);
    ++b.observation_count;
    updated->push_back(j);
  }
}

void KalmanBeaconMapper::Maintain(const std::vector<int>& updated) {
  for (int j : updated) {
    last_seen_step_[j] = step_;
    if (beacons_[j].observation_count >= config_.confirm_observations)
      beacons_[j].confirmed = true;
  }
  std::vector<char> remove(beacons_.size(), 0);
  for (const auto& [kept, absorbed] : FindMerges(beacons_, updated, config_.merge_chi2)) {
    BeaconEstimate& k = beacons_[kept];
    const BeaconEstimate& a = beacons_[absorbed];
    FuseGaussians(k.position, k.covariance, a.position, a.covariance, &k.position, &k.covariance);
    k.observation_count += a.observation_count;
    last_seen_step_[kept] = std::max(last_seen_step_[kept], last_seen_step_[absorbed]);
    remove[absorbed] = 1;
  }
  const int timeout = config_.tentative_timeout_steps;
  size_t out = 0;
  for (size_t j = 0; j < beacons_.size(); ++j) {
    const bool stale =
        timeout > 0 && !beacons_[j].confirmed && step_ - last_seen_step_[j] >= timeout;
    if (remove[j] || stale) continue;
    beacons_[out] = beacons_[j];
    last_seen_step_[out] = last_seen_step_[j];
    ++out;
  }
  beacons_.resize(out);
  last_seen_step_.resize(out);
}

}  // namespace entropy_explorer::localization
