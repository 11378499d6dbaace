#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::exploration {

/// Work that the parts of one selection cycle would otherwise each redo on a large grid: the
/// frontier mask of the map and the cells reachable from the robot on a planning grid. An
/// ExplorationState shares one with its selector and its fallbacks (GoalSelector::UseCache), so
/// that the truthful stop's count, the selector and the nearest-frontier fallback flood the
/// robot's component once, not three times. Both answers are exact, never stale:
/// - Frontier: kept across cycles and recomputed only around the rows whose stamp changed (a
///   cell's frontier state depends on rows y-1..y+1), so equal to FrontierMask(map).
/// - Reachable: reused while the planning grid's info and blocked cells equal those of the
///   last flood (compared byte for byte) and `start` lies in the flooded component, which is
///   then the same component; else flooded anew. Equal to ReachableCells(grid, start).
/// The references stay valid until the next call of the same method. Not thread-safe.
class SelectionCache {
 public:
  const std::vector<std::uint8_t>& Frontier(const mapping::OccupancyGrid& map);
  const std::vector<std::uint8_t>& Reachable(const planning::PlanningGrid& grid,
                                             const Cell& start);
  /// The frontier cells of `map` reachable from `start` on `grid` (CountReachableFrontierCells
  /// without a limit). `grid` must have the map's GridInfo (RequireMatchingGrids).
  int CountReachableFrontier(const mapping::OccupancyGrid& map, const planning::PlanningGrid& grid,
                             const Cell& start);

  /// Floods run so far (Reachable calls that could not reuse the last one); for tests and
  /// benchmarks.
  int floods() const { return floods_; }
  /// Rows of the frontier mask recomputed by the last Frontier call.
  int last_frontier_rows() const { return last_frontier_rows_; }

 private:
  // Frontier mask and the map it was computed from.
  GridInfo frontier_info_;
  std::vector<std::uint64_t> frontier_stamps_;
  std::vector<std::uint8_t> frontier_;
  bool frontier_valid_ = false;
  int last_frontier_rows_ = 0;
  // Last flood: the grid's info and blocked cells, and the component.
  GridInfo reach_info_;
  std::vector<std::uint8_t> reach_blocked_;
  std::vector<std::uint8_t> reachable_;
  bool reach_valid_ = false;
  int floods_ = 0;
};

}  // namespace entropy_explorer::exploration
