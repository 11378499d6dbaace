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

/// An SE(2) pose: position in metres and heading in radians (counter-clockwise from the map's
/// x axis, REP 103). The simulated robot keeps yaw = 0; real logs rotate (SPEC section 9).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  Vec2 position() const { return Vec2(x, y); }
};

/// A line segment between two points, metres.
struct Segment {
  Vec2 a;
  Vec2 b;
};

}  // namespace entropy_explorer
