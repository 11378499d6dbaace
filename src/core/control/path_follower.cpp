#include "entropy_explorer/core/control/path_follower.h"

#include <limits>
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
  // "PdControllerConfig.kp = ..." or "kp = ..." -> "pd/kp = ...": the field as a parameter path.
  const auto add = [&errors](const ValidationErrors& inner, const std::string& prefix) {
    for (const std::string& e : inner) {
      const std::size_t dot = e.find("Config.");
      const std::size_t space = e.find(' ');
      const bool named = dot != std::string::npos && (space == std::string::npos || dot < space);
      errors.push_back(prefix + (named ? e.substr(dot + 7) : e));
    }
  };
  if (controller == ControllerType::kPd) {
    add(pd.Validate(), "pd/");
    add(safety.Validate(), "safety/");
    add(scan_guard.Validate(), "");
  } else {
    add(open_loop.Validate(), "open_loop/");
  }
  return errors;
}

PathFollower::PathFollower(const PathFollowerConfig& config)
    : config_(CheckedConfig(config)),
      guard_(config_.controller == ControllerType::kPd ? config_.safety : SafetyConfig{}),
      scan_guard_(config_.controller == ControllerType::kPd ? config_.scan_guard
                                                            : ScanGuardConfig{},
                  config_.controller == ControllerType::kPd ? config_.safety : SafetyConfig{}) {
  last_safety_.clearance_m = clearance_.Clearance(Vec2::Zero());
  last_scan_safety_.clearance_m = std::numeric_limits<double>::infinity();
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

bool PathFollower::SetMap(const GridInfo& info, const std::vector<float>& probability,
                          const std::vector<std::uint8_t>& known) {
  return clearance_.SetProbabilities(info, probability, known, config_.safety.occupied_threshold);
}

bool PathFollower::SetScan(const mapping::ScanView& scan) { return scan_guard_.SetScan(scan); }

void PathFollower::ClearScan() { scan_guard_.Clear(); }

Vec2 PathFollower::ScanGuarded(const Vec2& u, double dt_s) {
  last_scan_safety_ = SafeCommand();
  last_scan_safety_.command = u;
  last_scan_safety_.clearance_m = std::numeric_limits<double>::infinity();
  last_scan_safety_.speed_limit_mps = config_.pd.max_speed_mps;
  if (!config_.safety.enabled || !config_.scan_guard.enabled || !scan_guard_.has_scan()) return u;
  last_scan_safety_ = scan_guard_.Apply(u, dt_s, config_.pd.max_speed_mps);
  if (u != Vec2::Zero() || last_scan_safety_.backed_off) {
    ++stats_.scan_commands;
    if (last_scan_safety_.backed_off || last_scan_safety_.action != GuardAction::kNone) {
      ++stats_.scan_interventions;
    }
    if (last_scan_safety_.action == GuardAction::kStopped) ++stats_.scan_stopped;
  }
  return last_scan_safety_.command;
}

Vec2 PathFollower::Compute(const Vec2& position, double dt_s) {
  if (!pd_) return open_loop_->Compute(position, dt_s);
  const Vec2 u = pd_->Compute(position, dt_s);
  last_safety_ = guard_.Apply(clearance_, position, u, dt_s, config_.pd.max_speed_mps);
  if (!guard_.config().enabled || !clearance_.has_map() || u == Vec2::Zero()) {
    return ScanGuarded(last_safety_.command, dt_s);
  }
  ++stats_.commands;
  if (u.norm() > last_safety_.speed_limit_mps) ++stats_.speed_limited;
  if (last_safety_.backed_off) ++stats_.backed_off;
  if (last_safety_.backed_off || last_safety_.action != GuardAction::kNone) ++stats_.interventions;
  switch (last_safety_.action) {
    case GuardAction::kNone:
      break;
    case GuardAction::kSlowed:
      ++stats_.slowed;
      break;
    case GuardAction::kSlid:
      ++stats_.slid;
      break;
    case GuardAction::kStopped:
      ++stats_.stopped;
      break;
  }
  return ScanGuarded(last_safety_.command, dt_s);
}

void PathFollower::Resume() {
  if (pd_) pd_->Resume();
}

bool PathFollower::Done() const { return pd_ ? pd_->Done() : open_loop_->Done(); }

std::size_t PathFollower::waypoint_index() const {
  return pd_ ? pd_->waypoint_index() : open_loop_->waypoint_index();
}

}  // namespace entropy_explorer::control
