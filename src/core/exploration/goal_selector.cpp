#include "entropy_explorer/core/exploration/goal_selector.h"

#include <cmath>
#include <string>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::exploration {
const char* ToString(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "";
    case StopReason::kNoCandidates:
      return "no_candidates";
    case StopReason::kCoverageReached:
      return "coverage_reached";
    case StopReason::kTimeLimit:
      return "time_limit";
    case StopReason::kStoppedByUser:
      return "stopped_by_user";
  }
  return "";
}

const char* ToString(SelectionStatus status) {
  switch (status) {
    case SelectionStatus::kOk:
      return "ok";
    case SelectionStatus::kNoCandidates:
      return "no_candidates";
    case SelectionStatus::kNoReachableCandidate:
      return "no_reachable_candidate";
    case SelectionStatus::kRobotOutsideMap:
      return "robot_outside_map";
    case SelectionStatus::kRobotBlocked:
      return "robot_blocked";
  }
  return "";
}

const char* ToString(SelectionSource source) {
  switch (source) {
    case SelectionSource::kSelector:
      return "selector";
    case SelectionSource::kWiderWindow:
      return "wider_window";
    case SelectionSource::kNearestFrontier:
      return "nearest_frontier";
    case SelectionSource::kNarrowPassage:
      return "narrow_passage";
  }
  return "";
}

ValidationErrors GoalSearchConfig::Validate(const std::string& prefix) const {
  ValidationErrors errors;
  if (max_plans_per_cycle < 1) {
    errors.push_back(Describe(prefix + "max_plans_per_cycle", max_plans_per_cycle, ">= 1"));
  }
  if (blacklist_duration_cycles < 1) {
    errors.push_back(
        Describe(prefix + "blacklist_duration_cycles", blacklist_duration_cycles, ">= 1"));
  }
  if (!std::isfinite(blacklist_radius_m) || blacklist_radius_m < 0.0) {
    errors.push_back(
        Describe(prefix + "blacklist_radius_m", blacklist_radius_m, "finite and >= 0"));
  }
  if (blacklist_changed_cells < 0) {
    errors.push_back(Describe(prefix + "blacklist_changed_cells", blacklist_changed_cells,
                              ">= 0 (0 = off)"));
  }
  if (!std::isfinite(blacklist_change_radius_m) || blacklist_change_radius_m <= 0.0) {
    errors.push_back(Describe(prefix + "blacklist_change_radius_m", blacklist_change_radius_m,
                              "finite and > 0"));
  }
  if (!std::isfinite(start_search_radius_m) || start_search_radius_m < 0.0) {
    errors.push_back(
        Describe(prefix + "start_search_radius_m", start_search_radius_m, "finite and >= 0"));
  }
  for (std::string e : astar.Validate()) {
    const std::string own = "AStarConfig.";
    if (e.rfind(own, 0) == 0) e = e.substr(own.size());
    errors.push_back(prefix + "astar." + e);
  }
  return errors;
}

}  // namespace entropy_explorer::exploration
