#pragma once

#include <optional>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/exploration/goal_blacklist.h"
#include "entropy_explorer/core/exploration/goal_selector.h"
#include "entropy_explorer/core/exploration/selection_cache.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/plan_result.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::exploration {

/// What the selectors share (entropy, frontier, entropy_gain): the A* planner of their
/// reachability check, the blacklist and the cycle count, with GoalSearchConfig's rules.
/// Not thread-safe.
class SearchingGoalSelector : public GoalSelector {
 public:
  void Blacklist(const Vec2& goal) override;
  void UseCache(SelectionCache* cache) override { shared_cache_ = cache; }
  int cycle() const override { return cycle_; }

 protected:
  /// `search` must be valid: the derived class validates its whole config first, so that its
  /// error lists every problem.
  explicit SearchingGoalSelector(const GoalSearchConfig& search);

  /// Starts a selection cycle: throws std::invalid_argument (naming name()) when the grids do
  /// not match, drops expired blacklist entries (by cycles and, with
  /// search.blacklist_changed_cells, where the map changed) and counts the cycle.
  void BeginCycle(const mapping::OccupancyGrid& map, const planning::PlanningGrid& planning_grid);
  /// One A* attempt from `start` at the candidate `cell`, counted in result->plans_tried: the
  /// plan when A* reached it. A failure is blacklisted (counted in result->blacklisted) with
  /// `map` as the map it failed on. A cell near a goal blacklisted earlier in this cycle is
  /// skipped without a plan (nullopt, not counted).
  std::optional<planning::PlanResult> TryCandidate(const mapping::OccupancyGrid& map,
                                                   const planning::PlanningGrid& planning_grid,
                                                   const Cell& start, const Cell& cell,
                                                   SelectionResult* result);
  const GoalBlacklist& blacklist() const { return blacklist_; }
  planning::AStarPlanner& planner() { return planner_; }
  /// The shared cache (UseCache) or the selector's own.
  SelectionCache& cache() { return shared_cache_ != nullptr ? *shared_cache_ : own_cache_; }

 private:
  GoalSearchConfig search_;
  planning::AStarPlanner planner_;
  GoalBlacklist blacklist_;
  SelectionCache own_cache_;
  SelectionCache* shared_cache_ = nullptr;
  int cycle_ = 0;
};

/// The cell plans start from: the robot's cell when free, else NearestFreeCell within
/// radius_m. Returns kOk and sets `start`, or kRobotOutsideMap / kRobotBlocked.
SelectionStatus ResolveStart(const planning::PlanningGrid& grid, const Vec2& robot, double radius_m,
                             Cell* start);

/// Throws std::invalid_argument naming `selector` when `planning_grid` was not built from a map
/// with `map`'s GridInfo (a broken contract of every selector's Select).
void RequireMatchingGrids(const mapping::OccupancyGrid& map,
                          const planning::PlanningGrid& planning_grid, const char* selector);

}  // namespace entropy_explorer::exploration
