#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::exploration {

/// The planning grid of an occupancy grid: planning::BuildPlanningGrid with `inflation` (throws
/// as that does), obstacles where P > occupied_threshold (compared on log-odds, no exp per
/// cell), unknown = never observed (L == 0).
planning::PlanningGrid PlanningGridFromMap(const mapping::OccupancyGrid& map,
                                           const planning::InflationConfig& inflation);

/// PlanningGridFromMap kept up to date across selection cycles: Update rebuilds only the rows
/// within the inflation radius of rows whose row stamp (OccupancyGrid::row_stamps) changed
/// since the previous call (planning::RebuildPlanningGridRows), and the whole grid for a new
/// GridInfo or inflation config, so that the grid equals PlanningGridFromMap(map, inflation)
/// after every call (tested). Throws as PlanningGridFromMap does. Not thread-safe.
class PlanningGridCache {
 public:
  const planning::PlanningGrid& Update(const mapping::OccupancyGrid& map,
                                       const planning::InflationConfig& inflation);
  const planning::PlanningGrid& grid() const { return grid_; }
  /// Rows rebuilt by the last Update (all of them after a full build, 0 when unchanged).
  int last_rebuilt_rows() const { return last_rebuilt_rows_; }

 private:
  planning::PlanningGrid grid_;
  planning::InflationConfig inflation_;
  std::vector<std::uint64_t> source_stamps_;  ///< row stamps of the map grid_ was built from
  std::vector<std::uint8_t> obstacle_;
  std::vector<std::uint8_t> unknown_;
  bool valid_ = false;
  int last_rebuilt_rows_ = 0;
};

}  // namespace entropy_explorer::exploration
