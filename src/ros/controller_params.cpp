#include "entropy_explorer/ros/controller_params.h"

#include <cmath>

#include "entropy_explorer/ros/params.h"

namespace entropy_explorer::ros_params {

ValidationErrors ValidateControlLaw(const std::string& controller,
                                    const control::PathFollowerConfig& follower) {
  ValidationErrors e;
  const auto type = control::ParseControllerType(controller);
  if (!type) {
    e.push_back("controller must be one of pd, open_loop; got '" + controller + "'");
  } else {
    control::PathFollowerConfig selected = follower;
    selected.controller = *type;
    const ValidationErrors inner = selected.Validate();
    e.insert(e.end(), inner.begin(), inner.end());
  }
  return e;
}

void ReadControlLaw(const ros::NodeHandle& pnh, std::string* controller,
                    control::PathFollowerConfig* follower, ValidationErrors* errors) {
  Read(pnh, "controller", controller, errors);
  Read(pnh, "pd/kp", &follower->pd.kp, errors);
  Read(pnh, "pd/kd", &follower->pd.kd, errors);
  Read(pnh, "pd/max_speed_mps", &follower->pd.max_speed_mps, errors);
  Read(pnh, "pd/waypoint_tolerance_m", &follower->pd.waypoint_tolerance_m, errors);
  Read(pnh, "pd/hold_position", &follower->pd.hold_position, errors);
  Read(pnh, "open_loop/nominal_speed_mps", &follower->open_loop.nominal_speed_mps, errors);
}

void SetControlLaw(const std::string& controller, control::PathFollowerConfig* follower) {
  if (const auto type = control::ParseControllerType(controller)) follower->controller = *type;
}

ValidationErrors ControllerNodeConfig::Validate() const {
  ValidationErrors e = ValidateControlLaw(controller, follower);
  if (!control::ParseWaypointAdvance(advance)) {
    e.push_back("pd/advance must be one of progress, tolerance; got '" + advance + "'");
  }
  if (!std::isfinite(first_step_dt_s) || first_step_dt_s <= 0.0) {
    e.push_back("first_step_dt_s must be finite and > 0, got " + std::to_string(first_step_dt_s));
  }
  if (map_frame.empty()) e.push_back("map_frame must not be empty");
  if (base_frame.empty()) e.push_back("base_frame must not be empty");
  if (sync_queue_size < 1) {
    e.push_back("sync_queue_size must be >= 1, got " + std::to_string(sync_queue_size));
  }
  const ValidationErrors hold = recovery_hold.Validate();
  e.insert(e.end(), hold.begin(), hold.end());
  return e;
}

ControllerNodeConfig LoadControllerNodeConfig(const ros::NodeHandle& pnh) {
  ControllerNodeConfig c;
  control::PathFollowerConfig& f = c.follower;
  ValidationErrors e;
  ReadControlLaw(pnh, &c.controller, &f, &e);
  Read(pnh, "pd/advance", &c.advance, &e);
  control::SafetyConfig& s = f.safety;
  Read(pnh, "safety/enabled", &s.enabled, &e);
  Read(pnh, "safety/robot_radius_m", &s.robot_radius_m, &e);
  Read(pnh, "safety/occupied_threshold", &s.occupied_threshold, &e);
  Read(pnh, "safety/slow_clearance_m", &s.slow_clearance_m, &e);
  Read(pnh, "safety/full_speed_clearance_m", &s.full_speed_clearance_m, &e);
  Read(pnh, "safety/min_speed_mps", &s.min_speed_mps, &e);
  Read(pnh, "safety/guard_margin_m", &s.guard_margin_m, &e);
  Read(pnh, "safety/guard_horizon_steps", &s.guard_horizon_steps, &e);
  Read(pnh, "safety/guard_halvings", &s.guard_halvings, &e);
  Read(pnh, "scan_guard/enabled", &f.scan_guard.enabled, &e);
  Read(pnh, "scan_guard/resolution_m", &f.scan_guard.resolution_m, &e);
  Read(pnh, "scan_guard/radius_m", &f.scan_guard.radius_m, &e);
  Read(pnh, "scan_guard/margin_m", &f.scan_guard.margin_m, &e);
  Read(pnh, "scan_guard/horizon_steps", &f.scan_guard.horizon_steps, &e);
  Read(pnh, "scan_guard/speed_limit", &f.scan_guard.speed_limit, &e);
  Read(pnh, "first_step_dt_s", &c.first_step_dt_s, &e);
  Read(pnh, "map_frame", &c.map_frame, &e);
  Read(pnh, "base_frame", &c.base_frame, &e);
  Read(pnh, "sync_queue_size", &c.sync_queue_size, &e);
  Read(pnh, "recovery_hold/enabled", &c.recovery_hold.enabled, &e);
  Read(pnh, "recovery_hold/max_hold_s", &c.recovery_hold.max_hold_s, &e);
  for (const std::string& problem : c.Validate()) {
    const bool names_choice =
        problem.rfind("controller must", 0) == 0 || problem.rfind("pd/advance must", 0) == 0;
    const std::string name = problem.substr(0, problem.find(' '));
    e.push_back(names_choice ? "parameter '" + pnh.resolveName(name) + "': " + problem
                             : problem);
  }
  ThrowIfInvalid("controller (" + pnh.getNamespace() + ")", e);
  SetControlLaw(c.controller, &f);
  if (const auto advance = control::ParseWaypointAdvance(c.advance)) f.pd.advance = *advance;
  return c;
}

}  // namespace entropy_explorer::ros_params
