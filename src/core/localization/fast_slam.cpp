#include "entropy_explorer/core/localization/fast_slam.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace entropy_explorer::localization {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

ParticleFilterConfig Checked(const ParticleFilterConfig& pf_config,
                             const BeaconMapperConfig& config) {
  ValidationErrors errors = pf_config.Validate();
  for (const std::string& e : config.Validate()) errors.push_back(e);
  if (!errors.empty()) {
    std::string joined;
    for (const std::string& e : errors) joined += (joined.empty() ? "" : "; ") + e;
    throw std::invalid_argument("invalid FastSlam config: " + joined);
  }
  // Each particle carries its own landmark map, indexed like the particles: the count is fixed.
  ParticleFilterConfig fixed = pf_config;
  fixed.kld.enabled = false;
  return fixed;
}

void MakeOwned(std::shared_ptr<FastSlam::LandmarkMap>* map) {
  if (map->use_count() > 1) *map = std::make_shared<FastSlam::LandmarkMap>(**map);
}

}  // namespace

FastSlam::FastSlam(const ParticleFilterConfig& pf_config, const BeaconMapperConfig& config)
    : config_(config), pf_(Checked(pf_config, config)) {
  Initialize(Vec2::Zero());
}

void FastSlam::Initialize(const Vec2& start) {
  pf_.Initialize(start);
  maps_.assign(pf_.NumParticles(), std::make_shared<LandmarkMap>());
  best_map_.reset();
  followed_ = &pf_;
  followed_resample_count_ = pf_.resample_count();
}

void FastSlam::Predict(const Vec2& displacement_m) { pf_.Predict(displacement_m); }

double FastSlam::UpdateMap(const Vec2& x, const std::vector<Vec2>& relative_observations,
                           const Mat2& camera_cov, std::shared_ptr<LandmarkMap>* map,
                           int* associated, int* created) const {
  return UpdateMapPruned(x, relative_observations, camera_cov, map, associated, created, nullptr);
}

double FastSlam::UpdateMapPruned(const Vec2& x, const std::vector<Vec2>& relative_observations,
                                 const Mat2& camera_cov, std::shared_ptr<LandmarkMap>* map,
                                 int* associated, int* created, const Candidates* pruned) const {
  const double gate = config_.fastslam_gate_chi2;
  const double new_gate = config_.fastslam_new_landmark_chi2;
  const double log_p0 = -0.5 * gate - 0.5 * std::log((2.0 * camera_cov).determinant()) - kLog2Pi;
  const double r00 = camera_cov(0, 0);
  const double r01 = 0.5 * (camera_cov(0, 1) + camera_cov(1, 0));
  const double r11 = camera_cov(1, 1);
  const int size_before = static_cast<int>((*map)->size());
  // Landmarks this call changed or created: the pruned lists were made from the maps as they
  // were, so these are always looked at again with their current values.
  int changed[kMaxChanged];
  int num_changed = 0;
  bool overflow = false;
  double log_likelihood = 0.0;
  for (size_t o = 0; o < relative_observations.size(); ++o) {
    const Vec2& z = relative_observations[o];
    const double qx = x.x() + z.x();
    const double qy = x.y() + z.y();
    const LandmarkMap& landmarks = **map;
    const int size = static_cast<int>(landmarks.size());
    int best = -1;
    double best_score = -std::numeric_limits<double>::infinity();
    double min_d2 = std::numeric_limits<double>::infinity();
    auto consider = [&](int j) {
      const Landmark& l = landmarks[j];
      const double nx = qx - l.mean.x();
      const double ny = qy - l.mean.y();
      const double s00 = l.covariance(0, 0) + r00;
      const double s01 = l.covariance(0, 1) + r01;
      const double s11 = l.covariance(1, 1) + r11;
      // nu^T S^-1 nu >= |nu|^2 / lambda_max(S) and lambda_max(S) <= trace(S): a cheap reject.
      const double n2 = nx * nx + ny * ny;
      if (n2 > new_gate * (s00 + s11)) return;
      const double det = s00 * s11 - s01 * s01;
      const double d2 = (s11 * nx * nx - 2.0 * s01 * nx * ny + s00 * ny * ny) / det;
      min_d2 = std::min(min_d2, d2);
      if (!(d2 <= gate)) return;
      const double score = -0.5 * d2 - 0.5 * std::log(det);
      if (score > best_score) {
        best_score = score;
        best = j;
      }
    };
    if (pruned == nullptr || overflow) {
      for (int j = 0; j < size; ++j) consider(j);
    } else {
      // Ascending index order, as the full scan, so ties resolve the same way.
      int list[kMaxChanged + kMaxListed];
      int count = 0;
      for (int k = pruned->offsets[o]; k < pruned->offsets[o + 1]; ++k) {
        const int j = pruned->indices[k];
        if (j >= size_before) break;
        bool is_changed = false;
        for (int c = 0; c < num_changed; ++c) is_changed |= changed[c] == j;
        if (!is_changed && count < kMaxListed) list[count++] = j;
      }
      if (pruned->offsets[o + 1] - pruned->offsets[o] > kMaxListed) {
        for (int j = 0; j < size; ++j) consider(j);
        count = -1;
      } else {
        for (int c = 0; c < num_changed; ++c) list[count++] = changed[c];
        std::sort(list, list + count);
        for (int k = 0; k < count; ++k) consider(list[k]);
      }
    }
    if (best < 0 && min_d2 <= new_gate) {
      log_likelihood += log_p0;
      continue;
    }
    MakeOwned(map);
    LandmarkMap& owned = **map;
    if (best < 0) {
      Landmark l;
      l.mean = Vec2(qx, qy);
      l.covariance = camera_cov;
      l.observation_count = 1;
      owned.push_back(l);
      log_likelihood += log_p0;
      if (created) ++*created;
      best = static_cast<int>(owned.size()) - 1;
    } else {
      Landmark& l = owned[best];
      const Mat2 s = l.covariance + camera_cov;
      const Mat2 gain = l.covariance * s.inverse();
      const Vec2 innovation(qx - l.mean.x(), qy - l.mean.y());
      l.mean += gain * innovation;
      Mat2 cov = (Mat2::Identity() - gain) * l.covariance;
      l.covariance = 0.5 * (cov + cov.transpose());
      ++l.observation_count;
      log_likelihood += best_score - kLog2Pi;
      if (associated) ++*associated;
    }
    bool known = false;
    for (int c = 0; c < num_changed; ++c) known |= changed[c] == best;
    if (!known) {
      if (num_changed < kMaxChanged) {
        changed[num_changed++] = best;
      } else {
        overflow = true;
      }
    }
  }
  return log_likelihood;
}

void FastSlam::PruneCandidates(const ParticleFilter& pf,
                               const std::vector<Vec2>& relative_observations,
                               const Mat2& camera_cov) {
  // Per landmark index j, the box of its means over every particle's map and the largest
  // trace-bound radius^2 new_gate (Sigma_00 + Sigma_11 + R_00 + R_11); an observation can reach
  // index j in some particle only when the box of its predictions q_i = x_i + z over the cloud
  // comes within that radius of the box. Exact: a pruned landmark fails the cheap reject of the
  // full scan in every particle (a relative margin of 1e-9 covers the rounding).
  const int n = pf.NumParticles();
  const std::vector<double>& px = pf.x();
  const std::vector<double>& py = pf.y();
  double lo_x = px[0], hi_x = px[0], lo_y = py[0], hi_y = py[0];
  for (int i = 1; i < n; ++i) {
    lo_x = std::min(lo_x, px[i]);
    hi_x = std::max(hi_x, px[i]);
    lo_y = std::min(lo_y, py[i]);
    hi_y = std::max(hi_y, py[i]);
  }
  size_t max_size = 0;
  for (const auto& m : maps_) max_size = std::max(max_size, m->size());
  const double inf = std::numeric_limits<double>::infinity();
  box_lo_x_.assign(max_size, inf);
  box_lo_y_.assign(max_size, inf);
  box_hi_x_.assign(max_size, -inf);
  box_hi_y_.assign(max_size, -inf);
  box_trace_.assign(max_size, 0.0);
  const LandmarkMap* previous = nullptr;
  for (const auto& m : maps_) {
    if (m.get() == previous) continue;  // resampled copies share maps, adjacent after resampling
    previous = m.get();
    for (size_t j = 0; j < m->size(); ++j) {
      const Landmark& l = (*m)[j];
      box_lo_x_[j] = std::min(box_lo_x_[j], l.mean.x());
      box_hi_x_[j] = std::max(box_hi_x_[j], l.mean.x());
      box_lo_y_[j] = std::min(box_lo_y_[j], l.mean.y());
      box_hi_y_[j] = std::max(box_hi_y_[j], l.mean.y());
      box_trace_[j] = std::max(box_trace_[j], l.covariance(0, 0) + l.covariance(1, 1));
    }
  }
  const double gate = config_.fastslam_new_landmark_chi2 * (1.0 + 1e-9);
  const double r_trace = camera_cov(0, 0) + camera_cov(1, 1);
  candidates_.offsets.assign(1, 0);
  candidates_.indices.clear();
  for (const Vec2& z : relative_observations) {
    const double q_lo_x = lo_x + z.x(), q_hi_x = hi_x + z.x();
    const double q_lo_y = lo_y + z.y(), q_hi_y = hi_y + z.y();
    for (size_t j = 0; j < max_size; ++j) {
      const double dx = std::max({0.0, box_lo_x_[j] - q_hi_x, q_lo_x - box_hi_x_[j]});
      const double dy = std::max({0.0, box_lo_y_[j] - q_hi_y, q_lo_y - box_hi_y_[j]});
      if (dx * dx + dy * dy <= gate * (box_trace_[j] + r_trace))
        candidates_.indices.push_back(static_cast<int>(j));
    }
    candidates_.offsets.push_back(static_cast<int>(candidates_.indices.size()));
  }
}

void FastSlam::FollowResampling(const ParticleFilter& pf) {
  if (pf.resample_count() == followed_resample_count_) return;
  const std::vector<int>& ancestors = pf.Ancestors();
  maps_tmp_.resize(ancestors.size());
  for (size_t k = 0; k < ancestors.size(); ++k) maps_tmp_[k] = maps_[ancestors[k]];
  maps_.swap(maps_tmp_);
  maps_tmp_.clear();
  followed_resample_count_ = pf.resample_count();
}

CorrectionStats FastSlam::Correct(const std::vector<Vec2>& relative_observations,
                                  const Mat2& camera_cov) {
  CorrectionStats stats;
  const int n = pf_.NumParticles();
  if (relative_observations.empty()) {
    double sum_w2 = 0.0;
    for (double lw : pf_.log_weights()) sum_w2 += std::exp(2.0 * lw);
    stats.n_eff = 1.0 / sum_w2;
    return stats;
  }
  log_likelihoods_.resize(n);
  int best = 0;
  double best_log_weight = -std::numeric_limits<double>::infinity();
  int best_associated = 0;
  int best_created = 0;
  PruneCandidates(pf_, relative_observations, camera_cov);
  for (int i = 0; i < n; ++i) {
    int associated = 0;
    int created = 0;
    log_likelihoods_[i] = UpdateMapPruned(pf_.Particle(i), relative_observations, camera_cov,
                                          &maps_[i], &associated, &created, &candidates_);
    const double lw = pf_.log_weights()[i] + log_likelihoods_[i];
    if (lw > best_log_weight) {
      best_log_weight = lw;
      best = i;
      best_associated = associated;
      best_created = created;
    }
  }
  best_map_ = maps_[best];
  const CorrectionStats reweight = pf_.Reweight(log_likelihoods_);
  FollowResampling(pf_);
  stats = reweight;
  stats.associated_observations = best_associated;
  stats.new_beacon_observations = best_created;
  return stats;
}

void FastSlam::Update(const std::vector<Vec2>& relative_observations, const ParticleFilter& pf,
                      const Mat2& camera_cov) {
  if (followed_ != &pf || static_cast<int>(maps_.size()) != pf.NumParticles()) {
    maps_.assign(pf.NumParticles(), std::make_shared<LandmarkMap>());
    best_map_.reset();
    followed_ = &pf;
    followed_resample_count_ = pf.resample_count();
  } else {
    FollowResampling(pf);
  }
  if (relative_observations.empty()) return;
  int best = 0;
  double best_log_weight = -std::numeric_limits<double>::infinity();
  PruneCandidates(pf, relative_observations, camera_cov);
  for (int i = 0; i < pf.NumParticles(); ++i) {
    const double ll = UpdateMapPruned(pf.Particle(i), relative_observations, camera_cov, &maps_[i],
                                      nullptr, nullptr, &candidates_);
    const double lw = pf.log_weights()[i] + ll;
    if (lw > best_log_weight) {
      best_log_weight = lw;
      best = i;
    }
  }
  best_map_ = maps_[best];
}

BeaconSet FastSlam::Beacons() const {
  BeaconSet out;
  if (!best_map_) return out;
  out.reserve(best_map_->size());
  for (size_t j = 0; j < best_map_->size(); ++j) {
    const Landmark& l = (*best_map_)[j];
    BeaconEstimate b;
    b.id = static_cast<int>(j);
    b.position = l.mean;
    b.covariance = l.covariance;
    b.observation_count = l.observation_count;
    out.push_back(b);
  }
  return out;
}

}  // namespace entropy_explorer::localization
