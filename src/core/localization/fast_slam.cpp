#include "entropy_explorer/core/localization/fast_slam.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/localization/kalman_beacon_mapper.h"

namespace entropy_explorer::localization {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

ParticleFilterConfig Checked(const ParticleFilterConfig& pf_config,
                             const BeaconMapperConfig& config) {
  ValidationErrors errors = pf_config.Validate();
  for (const std::string& e : config.Validate()) errors.push_back(e);
  ThrowIfErrors(errors, "invalid FastSlam config:");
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
                                 int* associated, int* created, const Candidates* pruned,
                                 bool write) const {
  const double gate = config_.fastslam_gate_chi2;
  const double new_gate = config_.fastslam_new_landmark_chi2;
  const double log_p0 = -0.5 * gate - 0.5 * std::log((2.0 * camera_cov).determinant()) - kLog2Pi;
  const double r00 = camera_cov(0, 0);
  const double r01 = 0.5 * (camera_cov(0, 1) + camera_cov(1, 0));
  const double r11 = camera_cov(1, 1);
  const int num_obs = static_cast<int>(relative_observations.size());
  const LandmarkMap& landmarks = **map;
  const int size = static_cast<int>(landmarks.size());
  // Association against the map as it was before this step: the gated pairs (cost = negative
  // log-likelihood, so the greedy assignment is maximum likelihood) and the pairs within
  // new_gate, which make an unassigned observation ambiguous rather than a new landmark.
  gated_.clear();
  near_.clear();
  for (int o = 0; o < num_obs; ++o) {
    const double qx = x.x() + relative_observations[o].x();
    const double qy = x.y() + relative_observations[o].y();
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
      if (!(d2 <= new_gate)) return;
      near_.push_back({o, j, d2});
      if (d2 <= gate) gated_.push_back({o, j, 0.5 * d2 + 0.5 * std::log(det)});
    };
    const bool use_pruned =
        pruned != nullptr && pruned->offsets[o + 1] - pruned->offsets[o] <= kMaxListed;
    if (use_pruned) {
      for (int k = pruned->offsets[o]; k < pruned->offsets[o + 1]; ++k) {
        if (pruned->indices[k] < size) consider(pruned->indices[k]);
      }
    } else {
      for (int j = 0; j < size; ++j) consider(j);
    }
  }
  const std::vector<int> assigned = AssignGreedy(&gated_, num_obs);
  owner_.assign(size, -1);
  for (int o = 0; o < num_obs; ++o) {
    if (assigned[o] >= 0) owner_[assigned[o]] = o;
  }
  ambiguous_.assign(num_obs, 0);
  for (const AssociationCandidate& c : near_) {
    if (assigned[c.observation] < 0 && owner_[c.beacon] < 0) ambiguous_[c.observation] = 1;
  }
  cost_.assign(num_obs, 0.0);
  for (const AssociationCandidate& c : gated_) {
    if (assigned[c.observation] == c.beacon) cost_[c.observation] = c.cost;
  }

  double log_likelihood = 0.0;
  updated_.clear();
  for (int o = 0; o < num_obs; ++o) {
    const int j = assigned[o];
    if (j < 0 && ambiguous_[o]) {
      log_likelihood += log_p0;
      continue;
    }
    // The weight and the counts, from the map as it was before this step (every landmark
    // takes at most one observation). A tentative landmark does not weight the particle: it
    // scores like a fresh one.
    const bool confirmed = j >= 0 && landmarks[j].observation_count >= config_.confirm_observations;
    log_likelihood += confirmed ? -cost_[o] - kLog2Pi : log_p0;
    if (j < 0 && created) ++*created;
    if (j >= 0 && associated) ++*associated;
    if (!write) continue;
    MakeOwned(map);
    LandmarkMap& owned = **map;
    const Vec2 q = x + relative_observations[o];
    if (j < 0) {
      Landmark l;
      l.mean = q;
      l.covariance = camera_cov;
      l.observation_count = 1;
      owned.push_back(l);
      updated_.push_back(static_cast<int>(owned.size()) - 1);
      continue;
    }
    Landmark& l = owned[j];
    const Mat2 s = l.covariance + camera_cov;
    const Mat2 gain = l.covariance * s.inverse();
    l.mean += gain * (q - l.mean);
    Mat2 cov = (Mat2::Identity() - gain) * l.covariance;
    l.covariance = 0.5 * (cov + cov.transpose());
    ++l.observation_count;
    updated_.push_back(j);
  }
  if (write) MergeDuplicates(map);
  return log_likelihood;
}

void FastSlam::MergeDuplicates(std::shared_ptr<LandmarkMap>* map) const {
  if (!(config_.merge_chi2 > 0.0) || updated_.empty()) return;
  const LandmarkMap& landmarks = **map;
  as_beacons_.resize(landmarks.size());
  for (size_t j = 0; j < landmarks.size(); ++j) {
    as_beacons_[j].position = landmarks[j].mean;
    as_beacons_[j].covariance = landmarks[j].covariance;
    as_beacons_[j].observation_count = landmarks[j].observation_count;
    as_beacons_[j].confirmed = landmarks[j].observation_count >= config_.confirm_observations;
  }
  const std::vector<std::pair<int, int>> merges =
      FindMerges(as_beacons_, updated_, config_.merge_chi2);
  if (merges.empty()) return;
  MakeOwned(map);
  LandmarkMap& owned = **map;
  std::vector<char> remove(owned.size(), 0);
  for (const auto& [kept, absorbed] : merges) {
    Landmark& k = owned[kept];
    const Landmark& a = owned[absorbed];
    FuseGaussians(k.mean, k.covariance, a.mean, a.covariance, &k.mean, &k.covariance);
    k.observation_count += a.observation_count;
    remove[absorbed] = 1;
  }
  size_t out = 0;
  for (size_t j = 0; j < owned.size(); ++j) {
    if (!remove[j]) owned[out++] = owned[j];
  }
  owned.resize(out);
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
                                  const Mat2& camera_cov,
                                  const std::vector<double>* extra_log_likelihoods,
                                  bool weigh_observations, bool update_maps) {
  CorrectionStats stats;
  const int n = pf_.NumParticles();
  const bool observed = !relative_observations.empty();
  if (!observed && extra_log_likelihoods == nullptr) {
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
  if (observed) PruneCandidates(pf_, relative_observations, camera_cov);
  for (int i = 0; i < n; ++i) {
    int associated = 0;
    int created = 0;
    double ll = 0.0;
    if (observed) {
      ll = UpdateMapPruned(pf_.Particle(i), relative_observations, camera_cov, &maps_[i],
                           &associated, &created, &candidates_, update_maps);
      if (!weigh_observations) ll = 0.0;
    }
    if (extra_log_likelihoods != nullptr) ll += (*extra_log_likelihoods)[i];
    log_likelihoods_[i] = ll;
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
    b.confirmed = l.observation_count >= config_.confirm_observations;
    out.push_back(b);
  }
  return out;
}

}  // namespace entropy_explorer::localization
