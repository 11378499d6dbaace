#include "entropy_explorer/ros/route_params.h"

#include <XmlRpcValue.h>

#include <cmath>

#include "entropy_explorer/ros/controller_params.h"
#include "entropy_explorer/ros/params.h"

namespace entropy_explorer::ros_params {
namespace {

bool ToDouble(const XmlRpc::XmlRpcValue& v, double* out) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    *out = static_cast<double>(const_cast<XmlRpc::XmlRpcValue&>(v));
    return true;
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *out = static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(v));
    return true;
  }
  return false;
}

}  // namespace

std::vector<Vec2> ReadPointList(const ros::NodeHandle& nh, const std::string& name,
                                ValidationErrors* errors) {
  std::vector<Vec2> points;
  XmlRpc::XmlRpcValue list;
  if (!nh.getParam(name, list)) return points;
  const std::string full = nh.resolveName(name);
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    errors->push_back("parameter '" + full + "' must be a list of [x, y] pairs");
    return points;
  }
  for (int i = 0; i < list.size(); ++i) {
    const XmlRpc::XmlRpcValue& item = list[i];
    double x = 0.0, y = 0.0;
    if (item.getType() != XmlRpc::XmlRpcValue::TypeArray || item.size() != 2 ||
        !ToDouble(item[0], &x) || !ToDouble(item[1], &y)) {
      errors->push_back("parameter '" + full + "[" + std::to_string(i) +
                        "]' must be a pair of numbers [x, y]");
      continue;
    }
    if (!std::isfinite(x) || !std::isfinite(y)) {
      errors->push_back("parameter '" + full + "[" + std::to_string(i) + "]' is not finite");
      continue;
    }
    points.emplace_back(x, y);
  }
  return points;
}

control::PathFollowerConfig RouteFollowerConfig::UnguardedFollower() {
  control::PathFollowerConfig f;
  f.safety.enabled = false;
  // A route's end is the end of its mission: zero from then on (the report's rule), which is
  // how slam_eval, experiment D and the round-trip test tell that the route is done.
  f.pd.hold_position = false;
  return f;
}

ValidationErrors RouteFollowerConfig::Validate() const {
  ValidationErrors e = ValidateControlLaw(controller, follower);
  if (waypoints.empty()) e.push_back("waypoints must list at least one [x, y] point");
  if (loops < 1) e.push_back("loops must be >= 1, got " + std::to_string(loops));
  if (pose_source != "odom" && pose_source != "ground_truth" && pose_source != "pose") {
    e.push_back("pose_source must be one of odom, ground_truth, pose; got '" + pose_source + "'");
  }
  if (!std::isfinite(first_step_dt_s) || first_step_dt_s <= 0.0) {
    e.push_back("first_step_dt_s must be finite and > 0, got " + std::to_string(first_step_dt_s));
  }
  if (done_hold_steps < 0) e.push_back("done_hold_steps must be >= 0");
  return e;
}

std::vector<Vec2> RouteFollowerConfig::Route() const {
  std::vector<Vec2> route;
  for (int i = 0; i < loops; ++i) route.insert(route.end(), waypoints.begin(), waypoints.end());
  return route;
}

std::vector<Vec2> RouteFollowerConfig::PathFrom(const Vec2& start) const {
  std::vector<Vec2> path{start};
  const std::vector<Vec2> route = Route();
  path.insert(path.end(), route.begin(), route.end());
  return path;
}

RouteFollowerConfig LoadRouteFollowerConfig(const ros::NodeHandle& pnh) {
  RouteFollowerConfig c;
  ValidationErrors e;
  c.waypoints = ReadPointList(pnh, "waypoints", &e);
  Read(pnh, "loops", &c.loops, &e);
  Read(pnh, "pose_source", &c.pose_source, &e);
  ReadControlLaw(pnh, &c.controller, &c.follower, &e);
  Read(pnh, "first_step_dt_s", &c.first_step_dt_s, &e);
  Read(pnh, "shutdown_when_done", &c.shutdown_when_done, &e);
  Read(pnh, "done_hold_steps", &c.done_hold_steps, &e);
  Read(pnh, "map_frame", &c.map_frame, &e);
  for (const std::string& problem : c.Validate()) {
    // "pd/kp must ..." -> "parameter '/route_follower/pd/kp': pd/kp must ...": the full name.
    const std::string name = problem.substr(0, problem.find(' '));
    e.push_back("parameter '" + pnh.resolveName(name) + "': " + problem);
  }
  ThrowIfInvalid("route follower (" + pnh.getNamespace() + ")", e);
  SetControlLaw(c.controller, &c.follower);
  return c;
}

}  // namespace entropy_explorer::ros_params
