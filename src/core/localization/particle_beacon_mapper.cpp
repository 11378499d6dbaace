#include "entropy_explorer/core/localization/particle_beacon_mapper.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/localization/kalman_beacon_mapper.h"

namespace entropy_explorer::localization {

ParticleBeaconMapper::ParticleBeaconMapper(const BeaconMapperConfig& config,
                                           int kalman_after_observations)
    : config_(config),
      kalman_after_observations_(kalman_after_observations),
      rng_(DeriveSeed(config.seed, "beacon_reservoir")) {
  const ValidationErrors errors = config.Validate();
  if (!errors.empty()) throw std::invalid_argument("invalid BeaconMapperConfig: " + errors.front());
}

void ParticleBeaconMapper::AddPoint(Beacon* beacon, const Vec2& p) {
  if (beacon->points.empty() && beacon->points_seen == 0) beacon->anchor = p;
  ++beacon->points_seen;
  const Vec2 rel = p - beacon->anchor;
  const auto capacity = static_cast<std::uint64_t>(config_.reservoir_size);
  if (beacon->points.size() < capacity) {
    beacon->points.push_back(p);
  } else {
    const std::uint64_t slot = rng_() % beacon->points_seen;
    if (slot >= capacity) return;
    const Vec2 old = beacon->points[slot] - beacon->anchor;
    beacon->sum -= old;
    beacon->sum_outer -= old * old.transpose();
    beacon->points[slot] = p;
  }
  beacon->sum += rel;
  beacon->sum_outer += rel * rel.transpose();
}

void ParticleBeaconMapper::RefreshEstimate(Beacon* beacon) {
  const double n = static_cast<double>(beacon->points.size());
  const Vec2 mean_rel = beacon->sum / n;
  Mat2 cov = beacon->sum_outer / n - mean_rel * mean_rel.transpose();
  cov = 0.5 * (cov + cov.transpose());
  beacon->estimate.position = beacon->anchor + mean_rel;
  beacon->estimate.covariance = cov;
}

void ParticleBeaconMapper::Update(const std::vector<Vec2>& relative_observations,
                                  const ParticleFilter& pf, const Mat2& camera_cov) {
  if (relative_observations.empty()) return;
  const int n = pf.NumParticles();
  const std::vector<double>& px = pf.x();
  const std::vector<double>& py = pf.y();
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(Vec2(px[i], py[i]));
    hi = hi.cwiseMax(Vec2(px[i], py[i]));
  }
  const double r2 = config_.association_radius_m * config_.association_radius_m;
  bool have_estimate = false;
  Vec2 pose = Vec2::Zero();
  Mat2 pose_cov = Mat2::Zero();
  BeaconSet current;
  std::vector<int> votes;
  for (const Vec2& z : relative_observations) {
    current.clear();
    for (const Beacon& b : beacons_) current.push_back(b.estimate);
    const std::vector<int> candidates =
        BeaconsNearBox(current, lo + z, hi + z, config_.association_radius_m);
    const int m = static_cast<int>(candidates.size());
    votes.assign(m, 0);
    cluster_.resize(n);
    for (int i = 0; i < n; ++i) {
      const Vec2 q(px[i] + z.x(), py[i] + z.y());
      cluster_[i] = q;
      int best = -1;
      double best_d2 = r2;
      for (int c = 0; c < m; ++c) {
        const double d2 = (current[candidates[c]].position - q).squaredNorm();
        if (d2 <= best_d2) {
          best_d2 = d2;
          best = c;
        }
      }
      if (best >= 0) ++votes[best];
    }
    int winner = -1;
    for (int c = 0; c < m; ++c) {
      if (winner < 0 || votes[c] > votes[winner]) winner = c;
    }
    const bool take = winner >= 0 && votes[winner] >= config_.vote_fraction * n;
    if (!take) {
      Beacon fresh;
      fresh.estimate.id = static_cast<int>(beacons_.size());
      fresh.estimate.observation_count = 1;
      for (const Vec2& q : cluster_) AddPoint(&fresh, q);
      RefreshEstimate(&fresh);
      beacons_.push_back(std::move(fresh));
      continue;
    }
    Beacon& b = beacons_[candidates[winner]];
    ++b.estimate.observation_count;
    if (b.kalman) {
      if (!have_estimate) {
        pose = pf.Mean();
        pose_cov = pf.Covariance();
        have_estimate = true;
      }
      FuseGaussians(b.estimate.position, b.estimate.covariance, pose + z, pose_cov + camera_cov,
                    &b.estimate.position, &b.estimate.covariance);
      continue;
    }
    for (const Vec2& q : cluster_) AddPoint(&b, q);
    RefreshEstimate(&b);
    if (kalman_after_observations_ > 0 &&
        b.estimate.observation_count >= kalman_after_observations_) {
      b.kalman = true;
      // A cluster of identical points (e.g. one particle) has a singular covariance, which the
      // information fusion cannot invert.
      if (!IsValidCovariance(b.estimate.covariance)) b.estimate.covariance += camera_cov;
      std::vector<Vec2>().swap(b.points);
    }
  }
}

BeaconSet ParticleBeaconMapper::Beacons() const {
  BeaconSet out;
  out.reserve(beacons_.size());
  for (const Beacon& b : beacons_) out.push_back(b.estimate);
  return out;
}

}  // namespace entropy_explorer::localization
