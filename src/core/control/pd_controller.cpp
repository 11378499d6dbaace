#include "entropy_explorer/core/control/pd_controller.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::control {

namespace {

std::string Describe(const char* field, double value, const char* requirement) {
  return entropy_explorer::Describe(std::string("PdControllerConfig.") + field, value, requirement);
}

}  // namespace

const char* ToString(WaypointAdvance advance) {
  switch (advance) {
    case WaypointAdvance::kProgress:
      return "progress";
    case WaypointAdvance::kTolerance:
      return "tolerance";
  }
  return "unknown";
}

std::optional<WaypointAdvance> ParseWaypointAdvance(const std::string& name) {
  if (name == "progress") return WaypointAdvance::kProgress;
  if (name == "tolerance") return WaypointAdvance::kTolerance;
  return std::nullopt;
}

ValidationErrors PdControllerConfig::Validate() const {
  ValidationErrors errors;
  if (!std::isfinite(kp) || kp <= 0.0) errors.push_back(Describe("kp", kp, "finite and > 0"));
  if (!std::isfinite(kd) || kd < 0.0) errors.push_back(Describe("kd", kd, "finite and >= 0"));
  if (!std::isfinite(max_speed_mps) || max_speed_mps <= 0.0) {
    errors.push_back(Describe("max_speed_mps", max_speed_mps, "finite and > 0"));
  }
  if (!std::isfinite(waypoint_tolerance_m) || waypoint_tolerance_m <= 0.0) {
    errors.push_back(Describe("waypoint_tolerance_m", waypoint_tolerance_m, "finite and > 0"));
  }
  return errors;
}

PdController::PdController(const PdControllerConfig& config) : config_(config) {
  const ValidationErrors errors = config_.Validate();
  ThrowIfErrors(errors, "invalid PdControllerConfig:");
}

void PdController::SetPath(const std::vector<Vec2>& waypoints) {
  for (const Vec2& w : waypoints) {
    if (!w.allFinite()) throw std::invalid_argument("PdController::SetPath: non-finite waypoint");
  }
  waypoints_ = waypoints;
  index_ = 0;
  has_previous_error_ = false;
  holding_ = false;
}

Vec2 PdController::Hold(const Vec2& position) {
  if (!config_.hold_position) return Vec2::Zero();
  if (!holding_) {
    holding_ = true;
    hold_ = position;
  }
  return Clamped(config_.kp * (hold_ - position));
}

Vec2 PdController::Clamped(Vec2 u) const {
  const double speed = u.norm();
  if (speed > config_.max_speed_mps) u *= config_.max_speed_mps / speed;
  return u;
}

void PdController::Resume() {
  has_previous_error_ = false;
  holding_ = false;
}

Vec2 PdController::Compute(const Vec2& position, double dt_s) {
  if (!position.allFinite()) return Vec2::Zero();
  if (Done()) return Hold(position);
  while (Reached(position)) {
    ++index_;
    has_previous_error_ = false;
    if (Done()) return Hold(position);
  }
  const Vec2 error = waypoints_[index_] - position;
  Vec2 u = config_.kp * error;
  if (has_previous_error_ && std::isfinite(dt_s) && dt_s > 0.0) {
    u += config_.kd * (error - previous_error_) / dt_s;
  }
  previous_error_ = error;
  has_previous_error_ = true;
  return Clamped(u);
}

bool PdController::Reached(const Vec2& position) const {
  const Vec2& target = waypoints_[index_];
  if ((target - position).norm() < config_.waypoint_tolerance_m) return true;
  if (config_.advance != WaypointAdvance::kProgress || index_ == 0) return false;
  const Vec2 segment = target - waypoints_[index_ - 1];
  return segment.squaredNorm() > 0.0 && (position - target).dot(segment) >= 0.0;
}

}  // namespace entropy_explorer::control
