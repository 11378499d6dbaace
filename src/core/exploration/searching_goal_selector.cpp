#include "entropy_explorer/core/exploration/searching_goal_selector.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/exploration/cell_search.h"

namespace entropy_explorer::exploration {

SelectionStatus ResolveStart(const planning::PlanningGrid& grid, const Vec2& robot, double radius_m,
                             Cell* start) {
  const GridInfo& info = grid.info;
  const double fx = (robot.x() - info.origin.x()) / info.resolution_m;
  const double fy = (robot.y() - info.origin.y()) / info.resolution_m;
  // Checked in doubles first: casting a huge or NaN coordinate to int is undefined.
  if (!(fx >= 0.0 && fy >= 0.0 && fx < info.width && fy < info.height)) {
    return SelectionStatus::kRobotOutsideMap;
  }
  const Cell cell = grid.info.WorldToCell(robot);
  if (!grid.info.Contains(cell)) return SelectionStatus::kRobotOutsideMap;
  const std::optional<Cell> free =
      NearestFreeCell(grid, cell, static_cast<int>(std::floor(radius_m / grid.info.resolution_m)));
  if (!free) return SelectionStatus::kRobotBlocked;
  *start = *free;
  return SelectionStatus::kOk;
}

SearchingGoalSelector::SearchingGoalSelector(const GoalSearchConfig& search)
    : search_(search), planner_(search.astar) {}

void SearchingGoalSelector::Blacklist(const Vec2& goal) {
  blacklist_.Add(goal, cycle_, search_.blacklist_duration_cycles);
}

void SearchingGoalSelector::BeginCycle(const mapping::OccupancyGrid& map,
                                       const planning::PlanningGrid& planning_grid) {
  RequireMatchingGrids(map, planning_grid, name());
  blacklist_.Expire(cycle_);
  if (search_.blacklist_changed_cells > 0) {
    blacklist_.ExpireChanged(map, search_.blacklist_change_radius_m,
                             search_.blacklist_changed_cells);
  }
  ++cycle_;
}

std::optional<planning::PlanResult> SearchingGoalSelector::TryCandidate(
    const mapping::OccupancyGrid& map, const planning::PlanningGrid& planning_grid,
    const Cell& start, const Cell& cell, SelectionResult* result) {
  const Vec2 center = planning_grid.info.CellCenter(cell);
  if (result->blacklisted > 0 && blacklist_.Contains(center, search_.blacklist_radius_m)) {
    return std::nullopt;
  }
  ++result->plans_tried;
  planning::PlanResult plan = planner_.Plan(planning_grid, start, cell);
  if (!plan.ok()) {
    blacklist_.Add(center, cycle_, search_.blacklist_duration_cycles, map,
                   search_.blacklist_change_radius_m);
    ++result->blacklisted;
    return std::nullopt;
  }
  return plan;
}

void RequireMatchingGrids(const mapping::OccupancyGrid& map,
                          const planning::PlanningGrid& planning_grid, const char* selector) {
  if (!(planning_grid.info == map.info()) ||
      planning_grid.blocked.size() != static_cast<size_t>(map.info().NumCells())) {
    throw std::invalid_argument(std::string(selector) +
                                ": the planning grid does not match the map's GridInfo (build it "
                                "with PlanningGridFromMap from the same map)");
  }
}

}  // namespace entropy_explorer::exploration
