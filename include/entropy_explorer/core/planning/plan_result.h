#pragma once

#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::planning {

enum class PlanStatus {
  kOk,
  kStartBlocked,
  kGoalBlocked,
  kStartOutside,
  kGoalOutside,
  kNoPath,
  kIterationLimit,
};

/// "ok", "start blocked", "goal blocked", "start outside the grid", "goal outside the grid",
/// "no path", "iteration limit".
const char* ToString(PlanStatus status);

/// Outcome of one planning query. On any status but kOk the path vectors are empty and the
/// lengths are zero; `expansions` is always filled.
struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  /// The planner's raw path, start to goal, before smoothing (A*: every cell; RRT: the cells of
  /// the tree's nodes).
  std::vector<Cell> cells;
  /// The path to follow, map frame, metres: cell centres (RRT: tree points), smoothed when
  /// the config asks for it.
  std::vector<Vec2> path_m;
  /// Length of path_m, metres.
  double length_m = 0.0;
  /// Length of the raw path `cells` through the cell centres, metres (for A*, the optimal
  /// 8-connected length without extra costs).
  double raw_length_m = 0.0;
  /// Cost the search minimised: raw length plus the extra cost of every cell entered, metres.
  double cost = 0.0;
  /// A*: nodes expanded (closed). RRT: iterations (samples drawn).
  long expansions = 0;

  bool ok() const { return status == PlanStatus::kOk; }
};

}  // namespace entropy_explorer::planning
