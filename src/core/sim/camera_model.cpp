#include "entropy_explorer/core/sim/camera_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::sim {

ValidationErrors CameraConfig::Validate() const {
  ValidationErrors errors;
  if (!std::isfinite(range_m) || range_m <= 0.0) {
    errors.push_back("range_m must be > 0 and finite, got " + Num(range_m));
  }
  if (!std::isfinite(noise_std_m) || noise_std_m < 0.0) {
    errors.push_back("noise_std_m must be >= 0 and finite, got " + Num(noise_std_m));
  }
  return errors;
}

CameraModel::CameraModel(const CameraConfig& config) : config_(config) {
  ThrowIfErrors(config_.Validate(), "invalid CameraConfig:");
}

void CameraModel::Observe(const SegmentIndex& index, const std::vector<Vec2>& beacons,
                          const Vec2& pos, std::mt19937_64& rng, NormalSampler& normal,
                          std::vector<Vec2>* relative) const {
  relative->clear();
  const double range2 = config_.range_m * config_.range_m;
  for (const Vec2& b : beacons) {
    const Vec2 d = b - pos;
    if (d.squaredNorm() > range2 || index.Blocked(pos, b)) continue;
    const double nx = normal(rng);
    const double ny = normal(rng);
    relative->push_back(d + config_.noise_std_m * Vec2(nx, ny));
  }
}

Mat2 CameraModel::Covariance() const {
  return config_.noise_std_m * config_.noise_std_m * Mat2::Identity();
}

}  // namespace entropy_explorer::sim
