#pragma once

#include <ros/node_handle.h>

#include <string>

#include "entropy_explorer/core/control/path_follower.h"
#include "entropy_explorer/core/control/recovery_hold.h"

namespace entropy_explorer::ros_params {

/// The controller nodelet's private parameters (config/controller.yaml documents the defaults).
struct ControllerNodeConfig {
  std::string controller = "pd";         // ~controller: pd | open_loop
  control::PathFollowerConfig follower;  // ~pd/kp, ~pd/kd, ~pd/max_speed_mps, ~pd/advance,
                                         // ~pd/waypoint_tolerance_m, ~safety/*,
                                         // ~open_loop/nominal_speed_mps
  std::string advance = "progress";      // ~pd/advance: progress | tolerance
  double first_step_dt_s = 0.1;          // dt of the first command (no previous stamp), s
  std::string map_frame = "map";         // frame of pose and plan
  std::string base_frame = "base_link";  // frame_id of cmd_vel_stamped
  int sync_queue_size = 10;              // ExactTime synchroniser queue (pose + plan [+ status])
  // ~recovery_hold/enabled, ~recovery_hold/max_hold_s: zero commands while localization/status
  // says `recovering` (enabled, the controller syncs localization/status with pose and plan, so
  // it needs the localization nodelet's status).
  control::RecoveryHoldConfig recovery_hold;

  /// Every problem; an unknown controller names the parameter and the allowed values.
  ValidationErrors Validate() const;
};

/// The checks of a `controller` name (pd | open_loop) and of the parameters of the law it
/// selects in `follower`, for every nodelet that drives with a path follower (the controller,
/// the route follower).
ValidationErrors ValidateControlLaw(const std::string& controller,
                                    const control::PathFollowerConfig& follower);

/// Reads ~controller, ~pd/kp, ~pd/kd, ~pd/max_speed_mps, ~pd/waypoint_tolerance_m and
/// ~open_loop/nominal_speed_mps into `controller` and `follower`, adding read errors to `errors`.
void ReadControlLaw(const ros::NodeHandle& pnh, std::string* controller,
                    control::PathFollowerConfig* follower, ValidationErrors* errors);
/// Sets follower->controller from a valid `controller` name (after validation).
void SetControlLaw(const std::string& controller, control::PathFollowerConfig* follower);

/// Reads the controller's private parameters, sets follower.controller from `controller` and
/// follower.pd.advance from `advance`;
/// throws ConfigError listing every problem.
ControllerNodeConfig LoadControllerNodeConfig(const ros::NodeHandle& pnh);

}  // namespace entropy_explorer::ros_params
