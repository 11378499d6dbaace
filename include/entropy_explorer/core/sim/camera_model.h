#pragma once

#include <random>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/sim/segment_index.h"

namespace entropy_explorer::sim {

/// The report's "camera": sees point beacons through clear line of sight (SPEC section 6).
struct CameraConfig {
  /// Beacons farther than this (m) are not seen.
  double range_m = 10.0;
  /// Standard deviation of each coordinate of the relative-position noise, metres.
  double noise_std_m = 0.1;

  /// Every problem found: range not positive and finite, noise negative or non-finite.
  ValidationErrors Validate() const;
};

/// Not thread-safe (the index is not).
class CameraModel {
 public:
  /// Throws std::invalid_argument listing every Validate() error.
  explicit CameraModel(const CameraConfig& config);

  /// Fills `relative` with b - pos + N(0, sigma^2 I) for every beacon b (map frame) with
  /// |b - pos| <= range_m and a clear line of sight (SegmentIndex::Blocked), in the order of
  /// `beacons`. No identities are reported. Draws two normal samples per visible beacon.
  /// The result is in base_link, whose axes are parallel to map.
  void Observe(const SegmentIndex& index, const std::vector<Vec2>& beacons, const Vec2& pos,
               std::mt19937_64& rng, NormalSampler& normal, std::vector<Vec2>* relative) const;

  /// Noise covariance of one observation, sigma^2 I (m^2).
  Mat2 Covariance() const;
  const CameraConfig& config() const { return config_; }

 private:
  CameraConfig config_;
};

}  // namespace entropy_explorer::sim
