#include "entropy_explorer/core/control/path_follower.h"

#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::control {

namespace {

const PathFollowerConfig& CheckedConfig(const PathFollowerConfig& config) {
  const ValidationErrors errors = config.Validate();
  ThrowIfErrors(errors, "invalid PathFollowerConfig:");
  return config;
}

}  // namespace

const char* ToString(ControllerType type) {
  switch (type) {
    case ControllerType::kPd:
      return "pd";
    case ControllerType::kOpenLoop:
      return "open_loop";
  }
  return "unknown";
}

std::optional<ControllerType> ParseControllerType(const std::string& name) {
  if (name == "pd") return ControllerType::kPd;
  if (name == "open_loop") return ControllerType::kOpenLoop;
  return std::nullopt;
}

ValidationErrors PathFollowerConfig::Validate() const {
  ValidationErrors errors;
  const bool is_pd = controller == ControllerType::kPd;
  // "PdControllerConfig.kp = ..." or "kp = ..." -> "pd/kp = ...": the field as a parameter path.
  for (const std::string& e : is_pd ? pd.Validate() : open_loop.Validate()) {
    const std::size_t dot = e.find("Config.");
    const std::size_t space = e.find(' ');
    const bool named = dot != std::string::npos && (space == std::string::npos || dot < space);
    errors.push_back((is_pd ? "pd/" : "open_loop/") + (named ? e.substr(dot + 7) : e));
  }
  return errors;
}

PathFollower::PathFollower(const PathFollowerConfig& config) : config_(CheckedConfig(config)) {
  if (config_.controller == ControllerType::kPd) {
    pd_ = std::make_unique<PdController>(config_.pd);
  } else {
    open_loop_ = std::make_unique<OpenLoopController>(config_.open_loop);
  }
}

bool PathFollower::UpdatePath(const std::vector<Vec2>& waypoints) {
  if (waypoints == path_) return false;
  for (const Vec2& w : waypoints) {
    if (!w.allFinite()) return false;
  }
  path_ = waypoints;
  if (pd_) {
    pd_->SetPath(path_);
  } else {
    open_loop_->SetPath(path_);
  }
  return true;
}

Vec2 PathFollower::Compute(const Vec2& position, double dt_s) {
  return pd_ ? pd_->Compute(position, dt_s) : open_loop_->Compute(position, dt_s);
}

bool PathFollower::Done() const { return pd_ ? pd_->Done() : open_loop_->Done(); }

}  // namespace entropy_explorer::control
