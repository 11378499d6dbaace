#include "entropy_explorer/core/sim/lidar_model.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::sim {

ValidationErrors LidarConfig::Validate() const {
  ValidationErrors errors;
  if (num_rays < 1) errors.push_back("num_rays must be >= 1, got " + std::to_string(num_rays));
  if (!std::isfinite(angle_min_rad))
    errors.push_back("angle_min_rad must be finite, got " + Num(angle_min_rad));
  if (!std::isfinite(angle_increment_rad) || angle_increment_rad < 0.0) {
    errors.push_back("angle_increment_rad must be >= 0 and finite (0 = 2 pi / num_rays), got " +
                     Num(angle_increment_rad));
  } else if (num_rays >= 1 && num_rays * angle_increment_rad > 2.0 * M_PI * (1.0 + 1e-9)) {
    errors.push_back("angle_increment_rad * num_rays must not exceed 2 pi (one turn), got " +
                     Num(angle_increment_rad) + " * " + std::to_string(num_rays));
  }
  if (!std::isfinite(min_range_m) || min_range_m < 0.0) {
    errors.push_back("min_range_m must be >= 0 and finite, got " + Num(min_range_m));
  }
  if (!std::isfinite(max_range_m) || max_range_m <= 0.0) {
    errors.push_back("max_range_m must be > 0 and finite, got " + Num(max_range_m));
  } else if (std::isfinite(min_range_m) && min_range_m >= max_range_m) {
    errors.push_back("min_range_m must be < max_range_m, got min_range_m " + Num(min_range_m) +
                     " >= max_range_m " + Num(max_range_m));
  }
  if (!std::isfinite(range_noise_std_m) || range_noise_std_m < 0.0) {
    errors.push_back("range_noise_std_m must be >= 0 and finite, got " + Num(range_noise_std_m));
  }
  return errors;
}

double LidarConfig::EffectiveAngleIncrement() const {
  if (angle_increment_rad == 0.0 && num_rays >= 1) return 2.0 * M_PI / num_rays;
  return angle_increment_rad;
}

LidarModel::LidarModel(const LidarConfig& config) : config_(config) {
  ThrowIfErrors(config_.Validate(), "invalid LidarConfig:");
  config_.angle_increment_rad = config_.EffectiveAngleIncrement();
  directions_.reserve(config_.num_rays);
  for (int i = 0; i < config_.num_rays; ++i) {
    const double angle = config_.angle_min_rad + i * config_.angle_increment_rad;
    directions_.emplace_back(std::cos(angle), std::sin(angle));
  }
}

void LidarModel::Scan(const SegmentIndex& index, const Vec2& pos, std::mt19937_64& rng,
                      NormalSampler& normal, std::vector<float>* ranges) const {
  constexpr float kInfF = std::numeric_limits<float>::infinity();
  ranges->resize(directions_.size());
  for (size_t i = 0; i < directions_.size(); ++i) {
    const double noise = config_.range_noise_std_m * normal(rng);
    const std::optional<double> hit = index.CastRay(pos, directions_[i], config_.max_range_m);
    if (!hit) {
      (*ranges)[i] = kInfF;
      continue;
    }
    const double r = *hit + noise;
    if (r < config_.min_range_m) {
      (*ranges)[i] = -kInfF;
    } else if (r > config_.max_range_m) {
      (*ranges)[i] = static_cast<float>(config_.max_range_m);
    } else {
      (*ranges)[i] = static_cast<float>(r);
    }
  }
}

}  // namespace entropy_explorer::sim
