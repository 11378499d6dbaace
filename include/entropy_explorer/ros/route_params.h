#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "entropy_explorer/core/control/pd_controller.h"

namespace entropy_explorer::ros_params {

/// The route follower: a fixed list of waypoints driven with the PD controller.
struct RouteFollowerConfig {
  std::vector<Vec2> waypoints;            // ~waypoints: [[x, y], ...] in map frame, metres
  int loops = 1;                          // drive the route this many times
  std::string pose_source = "odom";       // odom | ground_truth (nav_msgs/Odometry) | pose
  control::PdControllerConfig pd;         // ~pd/kp, ~pd/kd, ~pd/max_speed_mps, ~pd/waypoint_tolerance_m
  bool shutdown_when_done = false;        // end the launch once the route is complete
  int done_hold_steps = 10;               // zero commands after the end before shutting down
  std::string map_frame = "map";

  ValidationErrors Validate() const;
  /// The waypoints repeated `loops` times.
  std::vector<Vec2> Route() const;
};

/// Reads ~waypoints etc.; throws ConfigError listing every problem.
RouteFollowerConfig LoadRouteFollowerConfig(const ros::NodeHandle& pnh);

/// Parses a list of [x, y] pairs from parameter `name`; every malformed entry is an error.
std::vector<Vec2> ReadPointList(const ros::NodeHandle& nh, const std::string& name,
                                ValidationErrors* errors);

}  // namespace entropy_explorer::ros_params
