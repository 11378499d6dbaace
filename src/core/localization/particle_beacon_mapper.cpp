#include "entropy_explorer/core/localization/particle_beacon_mapper.h"

#include <algorithm>
#include <limits>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/localization/kalman_beacon_mapper.h"

namespace entropy_explorer::localization {

ParticleBeaconMapper::ParticleBeaconMapper(const BeaconMapperConfig& config,
                                           int kalman_after_observations)
    : config_(config),
      kalman_after_observations_(kalman_after_observations),
      rng_(DeriveSeed(config.seed, "beacon_reservoir")) {
  ThrowIfErrors(config.Validate(), "invalid BeaconMapperConfig:");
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

void ParticleBeaconMapper::MakeCluster(const ParticleFilter& pf, const Vec2& z) {
  const int n = pf.NumParticles();
  const std::vector<double>& px = pf.x();
  const std::vector<double>& py = pf.y();
  cluster_.resize(n);
  for (int i = 0; i < n; ++i) cluster_[i] = Vec2(px[i] + z.x(), py[i] + z.y());
}

int ParticleBeaconMapper::Vote(const ParticleFilter& pf, const Vec2& lo, const Vec2& hi,
                               const Vec2& z) {
  const int n = pf.NumParticles();
  const double r2 = config_.association_radius_m * config_.association_radius_m;
  const BeaconSet current = Estimates();
  const std::vector<int> candidates =
      BeaconsNearBox(current, lo + z, hi + z, config_.association_radius_m);
  const int m = static_cast<int>(candidates.size());
  std::vector<int> votes(m, 0);
  for (int i = 0; i < n; ++i) {
    const Vec2& q = cluster_[i];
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
  return take ? candidates[winner] : -1;
}

int ParticleBeaconMapper::TakeCluster(int index, const Vec2& position, const Mat2& obs_cov,
                                      const Mat2& camera_cov) {
  if (index < 0) {
    Beacon fresh;
    fresh.estimate.id = next_id_++;
    fresh.estimate.observation_count = 1;
    fresh.estimate.confirmed = config_.confirm_observations <= 1;
    for (const Vec2& q : cluster_) AddPoint(&fresh, q);
    RefreshEstimate(&fresh);
    beacons_.push_back(std::move(fresh));
    return static_cast<int>(beacons_.size()) - 1;
  }
  Beacon& b = beacons_[index];
  ++b.estimate.observation_count;
  if (b.kalman) {
    FuseGaussians(b.estimate.position, b.estimate.covariance, position, obs_cov,
                  &b.estimate.position, &b.estimate.covariance);
    return index;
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
  return index;
}

void ParticleBeaconMapper::Update(const std::vector<Vec2>& relative_observations,
                                  const ParticleFilter& pf, const Mat2& camera_cov) {
  ++step_;
  std::vector<int> updated;
  if (relative_observations.empty()) {
    Maintain(updated, camera_cov);
    return;
  }
  const int n = pf.NumParticles();
  const Vec2 pose = pf.Mean();
  const Mat2 obs_cov = pf.Covariance() + camera_cov;
  if (config_.association == Association::kRadius) {
    Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
    Vec2 hi = -lo;
    for (int i = 0; i < n; ++i) {
      lo = lo.cwiseMin(pf.Particle(i));
      hi = hi.cwiseMax(pf.Particle(i));
    }
    for (const Vec2& z : relative_observations) {
      MakeCluster(pf, z);
      updated.push_back(TakeCluster(Vote(pf, lo, hi, z), pose + z, obs_cov, camera_cov));
    }
  } else {
    std::vector<Vec2> positions;
    for (const Vec2& z : relative_observations) positions.push_back(pose + z);
    const std::vector<int> assigned =
        AssociateGated(positions, obs_cov, Estimates(), config_.association_gate_chi2,
                       config_.new_beacon_chi2, /*confirmed_only=*/false);
    for (size_t o = 0; o < positions.size(); ++o) {
      if (assigned[o] == kAmbiguous) continue;
      MakeCluster(pf, relative_observations[o]);
      const int index = assigned[o] >= 0 ? assigned[o] : -1;
      updated.push_back(TakeCluster(index, positions[o], obs_cov, camera_cov));
    }
  }
  Maintain(updated, camera_cov);
}

void ParticleBeaconMapper::Maintain(const std::vector<int>& updated, const Mat2& camera_cov) {
  for (int j : updated) {
    beacons_[j].last_seen_step = step_;
    if (beacons_[j].estimate.observation_count >= config_.confirm_observations)
      beacons_[j].estimate.confirmed = true;
  }
  std::vector<char> remove(beacons_.size(), 0);
  for (const auto& [kept, absorbed] : FindMerges(Estimates(), updated, config_.merge_chi2)) {
    Beacon& k = beacons_[kept];
    Beacon& a = beacons_[absorbed];
    if (!k.kalman && !a.kalman) {
      for (const Vec2& q : a.points) AddPoint(&k, q);
      RefreshEstimate(&k);
    } else {
      if (!IsValidCovariance(k.estimate.covariance)) k.estimate.covariance += camera_cov;
      if (!IsValidCovariance(a.estimate.covariance)) a.estimate.covariance += camera_cov;
      FuseGaussians(k.estimate.position, k.estimate.covariance, a.estimate.position,
                    a.estimate.covariance, &k.estimate.position, &k.estimate.covariance);
      k.kalman = true;
      std::vector<Vec2>().swap(k.points);
    }
    k.estimate.observation_count += a.estimate.observation_count;
    k.last_seen_step = std::max(k.last_seen_step, a.last_seen_step);
    remove[absorbed] = 1;
  }
  const int timeout = config_.tentative_timeout_steps;
  size_t out = 0;
  for (size_t j = 0; j < beacons_.size(); ++j) {
    const Beacon& b = beacons_[j];
    const bool stale =
        timeout > 0 && !b.estimate.confirmed && step_ - b.last_seen_step >= timeout;
    if (remove[j] || stale) continue;
    if (out != j) beacons_[out] = std::move(beacons_[j]);
    ++out;
  }
  beacons_.resize(out);
}

BeaconSet ParticleBeaconMapper::Beacons() const {
  BeaconSet out;
  out.reserve(beacons_.size());
  for (const Beacon& b : beacons_) out.push_back(b.estimate);
  return out;
}

}  // namespace entropy_explorer::localization
