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
  return pf_config;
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
  const double gate = config_.fastslam_gate_chi2;
  const double new_gate = config_.fastslam_new_landmark_chi2;
  const double log_p0 = -0.5 * gate - 0.5 * std::log((2.0 * camera_cov).determinant()) - kLog2Pi;
  const double r00 = camera_cov(0, 0);
  const double r01 = 0.5 * (camera_cov(0, 1) + camera_cov(1, 0));
  const double r11 = camera_cov(1, 1);
  double log_likelihood = 0.0;
  for (const Vec2& z : relative_observations) {
    const double qx = x.x() + z.x();
    const double qy = x.y() + z.y();
    const LandmarkMap& landmarks = **map;
    int best = -1;
    double best_score = -std::numeric_limits<double>::infinity();
    double min_d2 = std::numeric_limits<double>::infinity();
    for (int j = 0; j < static_cast<int>(landmarks.size()); ++j) {
      const Landmark& l = landmarks[j];
      const double nx = qx - l.mean.x();
      const double ny = qy - l.mean.y();
      const double s00 = l.covariance(0, 0) + r00;
      const double s01 = l.covariance(0, 1) + r01;
      const double s11 = l.covariance(1, 1) + r11;
      // nu^T S^-1 nu <= |nu|^2 / lambda_min(S) and lambda_max(S) <= trace(S): a cheap reject first.
      const double n2 = nx * nx + ny * ny;
      if (n2 > new_gate * (s00 + s11)) continue;
      const double det = s00 * s11 - s01 * s01;
      const double d2 = (s11 * nx * nx - 2.0 * s01 * nx * ny + s00 * ny * ny) / det;
      min_d2 = std::min(min_d2, d2);
      if (!(d2 <= gate)) continue;
      const double score = -0.5 * d2 - 0.5 * std::log(det);
      if (score > best_score) {
        best_score = score;
        best = j;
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
      continue;
    }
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
  return log_likelihood;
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
  for (int i = 0; i < n; ++i) {
    int associated = 0;
    int created = 0;
    log_likelihoods_[i] = UpdateMap(pf_.Particle(i), relative_observations, camera_cov, &maps_[i],
                                    &associated, &created);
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
  for (int i = 0; i < pf.NumParticles(); ++i) {
    const double ll =
        UpdateMap(pf.Particle(i), relative_observations, camera_cov, &maps_[i], nullptr, nullptr);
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
