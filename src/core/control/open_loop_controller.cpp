#include "entropy_explorer/core/control/open_loop_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::control {

ValidationErrors OpenLoopControllerConfig::Validate() const {
  ValidationErrors errors;
  if (!std::isfinite(nominal_speed_mps) || nominal_speed_mps <= 0.0) {
    std::ostringstream out;
    out << "OpenLoopControllerConfig.nominal_speed_mps = " << nominal_speed_mps
        << " must be finite and > 0";
    errors.push_back(out.str());
  }
  return errors;
}

OpenLoopController::OpenLoopController(const OpenLoopControllerConfig& config) : config_(config) {
  const ValidationErrors errors = config_.Validate();
  ThrowIfErrors(errors, "invalid OpenLoopControllerConfig:");
}

void OpenLoopController::SetPath(const std::vector<Vec2>& waypoints) {
  for (const Vec2& w : waypoints) {
    if (!w.allFinite()) {
      throw std::invalid_argument("OpenLoopController::SetPath: non-finite waypoint");
    }
  }
  elapsed_s_ = 0.0;
  arrival_s_.clear();
  if (waypoints.size() < 2) {
    waypoints_.clear();
    index_ = 0;
    return;
  }
  waypoints_ = waypoints;
  arrival_s_.push_back(0.0);
  for (std::size_t i = 1; i < waypoints_.size(); ++i) {
    arrival_s_.push_back(arrival_s_.back() +
                         (waypoints_[i] - waypoints_[i - 1]).norm() / config_.nominal_speed_mps);
  }
  index_ = IndexAt(0.0);
}

std::size_t OpenLoopController::IndexAt(double t) const {
  if (t >= arrival_s_.back()) return waypoints_.size();
  // First waypoint whose arrival lies strictly after t (zero-length segments are skipped).
  return static_cast<std::size_t>(
      std::upper_bound(arrival_s_.begin(), arrival_s_.end(), t) - arrival_s_.begin());
}

Vec2 OpenLoopController::PositionAt(double t) const {
  if (t >= arrival_s_.back()) return waypoints_.back();
  const std::size_t i = IndexAt(t);
  const double span = arrival_s_[i] - arrival_s_[i - 1];
  const double s = (t - arrival_s_[i - 1]) / span;
  return waypoints_[i - 1] + s * (waypoints_[i] - waypoints_[i - 1]);
}

Vec2 OpenLoopController::Compute(const Vec2& /*position*/, double dt_s) {
  if (Done() || !std::isfinite(dt_s) || dt_s <= 0.0) return Vec2::Zero();
  const Vec2 from = PositionAt(elapsed_s_);
  elapsed_s_ += dt_s;
  const Vec2 to = PositionAt(elapsed_s_);
  index_ = IndexAt(elapsed_s_);
  return (to - from) / dt_s;
}

}  // namespace entropy_explorer::control
