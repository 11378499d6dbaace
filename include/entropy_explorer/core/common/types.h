#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <string>
#include <vector>

namespace entropy_explorer {

/// A position or displacement in metres (map frame unless stated otherwise).
using Vec2 = Eigen::Vector2d;
/// A 2x2 covariance, m^2.
using Mat2 = Eigen::Matrix2d;
/// A grid cell index (x = column, y = row).
using Cell = Eigen::Array2i;

/// Problems found by a config's Validate(); empty means valid.
using ValidationErrors = std::vector<std::string>;

/// A line segment between two points, metres.
struct Segment {
  Vec2 a;
  Vec2 b;
};

}  // namespace entropy_explorer
