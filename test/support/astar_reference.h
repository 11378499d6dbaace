#pragma once

#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/plan_result.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::planning {

/// Plain textbook A* with AStarPlanner's costs, rules and heuristic: std::priority_queue with
/// lazy deletion, std::vector<double> g allocated per query, bounds checks per neighbour
/// (ForEachMove). The oracle of the planning tests and the baseline of bench/astar_bench.cpp;
/// it never smooths (path_m = the cell centres). Test support, not part of the core library.
/// Not thread-safe.
class AStarReference {
 public:
  explicit AStarReference(long max_expansions = AStarConfig().max_expansions)
      : max_expansions_(max_expansions) {}
  /// As AStarPlanner::Plan without smoothing; a malformed grid throws std::invalid_argument.
  PlanResult Plan(const PlanningGrid& grid, const Cell& start, const Cell& goal) const;
  /// Textbook Dijkstra with the same moves and costs (std::priority_queue, ForEachMove): the
  /// baseline and oracle of AStarPlanner::PathLengths, whose lengths it gives bit for bit.
  void PathLengths(const PlanningGrid& grid, const Cell& start, std::vector<double>* length) const;

 private:
  long max_expansions_;
};

}  // namespace entropy_explorer::planning
