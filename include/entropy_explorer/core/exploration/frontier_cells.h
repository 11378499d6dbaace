#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::exploration {

/// Marks frontier cells of `map` (an observed cell with P < 0.5, log-odds < 0, that has an
/// unknown, never observed, 8-neighbour inside the grid) in `mask` (NumCells() entries).
void FrontierMask(const mapping::OccupancyGrid& map, std::vector<std::uint8_t>* mask);

/// Rows [y0, y1] (clipped to the grid) of FrontierMask(map) into `mask`, which has NumCells()
/// entries already; the other rows are left as they are.
void FrontierMaskRows(const mapping::OccupancyGrid& map, int y0, int y1,
                      std::vector<std::uint8_t>* mask);

/// The number of frontier cells (FrontierMask's definition) connected to `start` in
/// `planning_grid` by A*'s moves, counted up to `limit` (returns min(count, limit)). The fill
/// stops at the limit, so the cost is the area searched until `limit` frontier cells are found
/// (all of the robot's component only when fewer are left). `reachable` is scratch space.
/// `planning_grid` must have the map's GridInfo (RequireMatchingGrids).
int CountReachableFrontierCells(const mapping::OccupancyGrid& map,
                                const planning::PlanningGrid& planning_grid, const Cell& start,
                                int limit, std::vector<std::uint8_t>* reachable);

}  // namespace entropy_explorer::exploration
