#pragma once

#include <cmath>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::slam2d {

/// Wraps an angle into [-pi, pi), radians.
inline double NormalizeAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

/// a * b: pose b (given in a's frame) expressed in a's parent frame.
inline Pose2 Compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return Pose2{a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, NormalizeAngle(a.yaw + b.yaw)};
}

/// inv(a): the parent frame seen from a.
inline Pose2 Inverse(const Pose2& a) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return Pose2{-c * a.x - s * a.y, s * a.x - c * a.y, NormalizeAngle(-a.yaw)};
}

/// inv(a) * b: pose b in the frame of pose a (both in the same parent frame).
inline Pose2 Between(const Pose2& a, const Pose2& b) { return Compose(Inverse(a), b); }

/// A point given in pose p's frame, in p's parent frame.
inline Vec2 Transform(const Pose2& p, const Vec2& q) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  return Vec2(p.x + c * q.x() - s * q.y(), p.y + s * q.x() + c * q.y());
}

}  // namespace entropy_explorer::slam2d
