#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/sim/segment_index.h"

namespace entropy_explorer::sim {

/// A planar 360 degree LiDAR (SPEC section 6). Angles are in base_link, whose axes stay parallel
/// to map (the robot does not rotate).
struct LidarConfig {
  int num_rays = 120;
  /// Angle of ray 0, radians (counter-clockwise from base_link +x).
  double angle_min_rad = -M_PI;
  /// Angle between consecutive rays, radians; 0 means 2 pi / num_rays (a full turn).
  double angle_increment_rad = 2.0 * M_PI / 120.0;
  double min_range_m = 0.1;
  double max_range_m = 5.0;
  /// Standard deviation of the additive Gaussian range noise, metres.
  double range_noise_std_m = 0.02;

  /// Every problem found: num_rays < 1, negative or non-finite angles, a scan that covers more
  /// than one full turn (num_rays * increment > 2 pi), min_range < 0, min >= max range,
  /// negative or non-finite noise.
  ValidationErrors Validate() const;
  /// angle_increment_rad, or 2 pi / num_rays when it is 0.
  double EffectiveAngleIncrement() const;
};

/// Simulated scans by ray casting against the true walls. Not thread-safe (the index is not).
class LidarModel {
 public:
  /// Throws std::invalid_argument listing every Validate() error. config() holds the effective
  /// angle increment (never 0).
  explicit LidarModel(const LidarConfig& config);

  /// Fills `ranges` (resized to num_rays) with one scan from `pos` (map frame): ray i at angle
  /// angle_min + i * increment. Each ray draws exactly one normal sample from `normal`/`rng`
  /// (also rays without a return, so the stream does not depend on the geometry). Values follow
  /// REP 117: no wall within max_range -> +Inf; true + noise below min_range -> -Inf (too
  /// close); true + noise above max_range -> max_range.
  void Scan(const SegmentIndex& index, const Vec2& pos, std::mt19937_64& rng, NormalSampler& normal,
            std::vector<float>* ranges) const;

  const LidarConfig& config() const { return config_; }
  /// Unit direction of ray i in base_link (= map axes).
  const std::vector<Vec2>& directions() const { return directions_; }

 private:
  LidarConfig config_;
  std::vector<Vec2> directions_;
};

}  // namespace entropy_explorer::sim
