#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "entropy_explorer/core/control/path_follower.h"

namespace entropy_explorer::ros_params {

/// The route follower: a fixed list of waypoints driven with the PD or the open-loop law.
struct RouteFollowerConfig {
  std::vector<Vec2> waypoints;       // ~waypoints: [[x, y], ...] in map frame, metres
  int loops = 1;                     // drive the route this many times
  std::string pose_source = "odom";  // odom | ground_truth (nav_msgs/Odometry) | pose
  std::string controller = "pd";     // ~controller: pd | open_loop
  /// ~pd/kp, ~pd/kd, ~pd/max_speed_mps, ~pd/waypoint_tolerance_m, ~open_loop/nominal_speed_mps.
  /// The route follower has no map, so its PD commands are never guarded (safety.enabled is
  /// false); follower.controller is set from `controller` by the loader.
  control::PathFollowerConfig follower = UnguardedFollower();
  double first_step_dt_s = 0.1;     // dt of the first command (no previous stamp), s
  bool shutdown_when_done = false;  // end the launch once the route is complete
  int done_hold_steps = 10;         // zero commands after the end before shutting down
  std::string map_frame = "map";

  /// Every problem, each naming its parameter; an unknown controller names the allowed values.
  ValidationErrors Validate() const;
  /// The waypoints repeated `loops` times.
  std::vector<Vec2> Route() const;
  /// The path both laws drive: `start` (the robot's first position) followed by Route(). The
  /// open-loop law assumes the robot at the path's first point; PD passes it at once.
  std::vector<Vec2> PathFrom(const Vec2& start) const;

  static control::PathFollowerConfig UnguardedFollower();
};

/// Reads ~waypoints etc.; throws ConfigError listing every problem.
RouteFollowerConfig LoadRouteFollowerConfig(const ros::NodeHandle& pnh);

/// Parses a list of [x, y] pairs from parameter `name`; every malformed entry is an error.
std::vector<Vec2> ReadPointList(const ros::NodeHandle& nh, const std::string& name,
                                ValidationErrors* errors);

}  // namespace entropy_explorer::ros_params
