#pragma once

#include <geometry_msgs/Point.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::ros_conv {

/// Time of step `step` for a clock that starts at `start_ns` and advances `dt_ns` per step.
/// Integer nanoseconds so every stage computes bit-identical stamps.
inline ros::Time StepStamp(std::int64_t start_ns, std::int64_t dt_ns, std::int64_t step) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(start_ns + dt_ns * step));
  return t;
}

inline geometry_msgs::Point ToPoint(const Vec2& p) {
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  out.z = 0.0;
  return out;
}

inline Vec2 ToEigen(const geometry_msgs::Point& p) { return Vec2(p.x, p.y); }

/// A translation-only transform parent -> child (the robot never rotates: REP 103 axes of
/// base_link stay parallel to map).
geometry_msgs::TransformStamped TranslationTransform(const ros::Time& stamp,
                                                     const std::string& parent,
                                                     const std::string& child,
                                                     const Vec2& translation);

/// nav_msgs/Odometry at `position` with velocity `velocity_mps` (child frame axes = parent's).
nav_msgs::Odometry MakeOdometry(const ros::Time& stamp, const std::string& frame,
                                const std::string& child_frame, const Vec2& position,
                                const Vec2& velocity_mps, const Mat2& position_covariance);

/// True when every component is finite.
inline bool AllFinite(double a, double b) { return std::isfinite(a) && std::isfinite(b); }

}  // namespace entropy_explorer::ros_conv
