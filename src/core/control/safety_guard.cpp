#include "entropy_explorer/core/control/safety_guard.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::control {

namespace {

std::string Field(const char* name) { return std::string("SafetyConfig.") + name; }

// Rounding slack of the interpolated clearance, metres: a motion along a wall keeps its
// clearance up to this.
constexpr double kClearanceSlackM = 1e-6;

}  // namespace

ValidationErrors SafetyConfig::Validate() const {
  ValidationErrors e;
  if (!std::isfinite(robot_radius_m) || robot_radius_m <= 0.0) {
    e.push_back(Describe(Field("robot_radius_m"), robot_radius_m, "finite and > 0"));
  }
  if (!(occupied_threshold > 0.0 && occupied_threshold < 1.0)) {
    e.push_back(Describe(Field("occupied_threshold"), occupied_threshold, "in (0, 1)"));
  }
  if (!FiniteAtLeast(slow_clearance_m, 0.0)) {
    e.push_back(Describe(Field("slow_clearance_m"), slow_clearance_m, "finite and >= 0"));
  }
  if (!std::isfinite(full_speed_clearance_m) ||
      !(full_speed_clearance_m > slow_clearance_m)) {
    e.push_back(Describe(Field("full_speed_clearance_m"), full_speed_clearance_m,
                         "finite and > slow_clearance_m (" + Num(slow_clearance_m) + ")"));
  }
  if (!std::isfinite(min_speed_mps) || min_speed_mps <= 0.0) {
    e.push_back(Describe(Field("min_speed_mps"), min_speed_mps, "finite and > 0"));
  }
  if (!FiniteAtLeast(guard_margin_m, 0.0)) {
    e.push_back(Describe(Field("guard_margin_m"), guard_margin_m, "finite and >= 0"));
  }
  if (guard_horizon_steps < 1 || guard_horizon_steps > 100) {
    e.push_back(Describe(Field("guard_horizon_steps"), guard_horizon_steps, "in [1, 100]"));
  }
  if (guard_halvings < 0 || guard_halvings > 20) {
    e.push_back(Describe(Field("guard_halvings"), guard_halvings, "in [0, 20]"));
  }
  return e;
}

const char* ToString(GuardAction action) {
  switch (action) {
    case GuardAction::kNone:
      return "none";
    case GuardAction::kSlowed:
      return "slowed";
    case GuardAction::kSlid:
      return "slid";
    case GuardAction::kStopped:
      return "stopped";
  }
  return "unknown";
}

SafetyGuard::SafetyGuard(const SafetyConfig& config)
    : config_(Validated(config, "SafetyConfig")) {}

double SafetyGuard::SpeedLimit(double clearance_m, double max_speed_mps) const {
  const double low = std::min(config_.min_speed_mps, max_speed_mps);
  if (!(clearance_m > config_.slow_clearance_m)) return low;  // NaN counts as no clearance
  if (clearance_m >= config_.full_speed_clearance_m) return max_speed_mps;
  const double f = (clearance_m - config_.slow_clearance_m) /
                   (config_.full_speed_clearance_m - config_.slow_clearance_m);
  return low + f * (max_speed_mps - low);
}

bool SafetyGuard::SweepClear(const ClearanceMap& map, const Vec2& from, const Vec2& to,
                             double required_m) const {
  const double bound = std::min(required_m, map.Clearance(from));
  const double spacing = 0.25 * map.info().resolution_m;
  const int samples = std::max(1, static_cast<int>(std::ceil((to - from).norm() / spacing)));
  for (int i = 1; i <= samples; ++i) {
    const Vec2 q = from + (to - from) * (static_cast<double>(i) / samples);
    if (map.Clearance(q) < bound - kClearanceSlackM) return false;
  }
  return true;
}

double SafetyGuard::ClearScale(const ClearanceMap& map, const Vec2& position, const Vec2& u,
                               double horizon_s) const {
  const double required = config_.robot_radius_m + config_.guard_margin_m;
  double scale = 1.0;
  for (int i = 0; i <= config_.guard_halvings; ++i, scale *= 0.5) {
    if (SweepClear(map, position, position + scale * horizon_s * u, required)) return scale;
  }
  return 0.0;
}

SafeCommand SafetyGuard::Apply(const ClearanceMap& map, const Vec2& position, const Vec2& command,
                               double dt_s, double max_speed_mps) const {
  SafeCommand out;
  out.command = command;
  out.speed_limit_mps = max_speed_mps;
  if (!config_.enabled || !map.has_map() || !position.allFinite() || !command.allFinite()) {
    out.clearance_m = map.Clearance(position);
    return out;
  }
  out.clearance_m = map.Clearance(position);
  out.speed_limit_mps = SpeedLimit(out.clearance_m, max_speed_mps);
  Vec2 u = command;
  const double speed = u.norm();
  if (speed > out.speed_limit_mps) u *= out.speed_limit_mps / speed;
  out.command = u;
  if (speed == 0.0) return out;
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    out.command = Vec2::Zero();
    out.scale = 0.0;
    out.action = GuardAction::kStopped;
    return out;
  }
  const double horizon_s = config_.guard_horizon_steps * dt_s;
  Guard(map, position, u, horizon_s, &out);
  // Inside the margin already (noise, a new wall): back out along the clearance gradient so that
  // the margin is restored over the horizon, or the noise would walk a stopped or sliding robot
  // into the wall.
  const double required = config_.robot_radius_m + config_.guard_margin_m;
  if (out.clearance_m < required) {
    const Vec2 away = map.Gradient(position);
    if (away != Vec2::Zero()) {
      out.command += away * ((required - out.clearance_m) / horizon_s);
      out.backed_off = true;
    }
  }
  return out;
}

void SafetyGuard::Guard(const ClearanceMap& map, const Vec2& position, const Vec2& u,
                        double horizon_s, SafeCommand* out) const {
  double scale = ClearScale(map, position, u, horizon_s);
  if (scale > 0.0) {
    out->command = scale * u;
    out->scale = scale;
    out->action = scale < 1.0 ? GuardAction::kSlowed : GuardAction::kNone;
    return;
  }
  const Vec2 away = map.Gradient(position);
  const double towards = u.dot(away);
  if (towards < 0.0) {
    const Vec2 slide = u - towards * away;
    scale = slide.norm() > 1e-9 ? ClearScale(map, position, slide, horizon_s) : 0.0;
    if (scale > 0.0) {
      out->command = scale * slide;
      out->scale = out->command.norm() / u.norm();
      out->action = GuardAction::kSlid;
      return;
    }
  }
  out->command = Vec2::Zero();
  out->scale = 0.0;
  out->action = GuardAction::kStopped;
}

}  // namespace entropy_explorer::control
