#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::exploration {

/// Inclusive cell range x0..x1, y0..y1; empty when x0 > x1.
struct CellRange {
  int x0 = 0;
  int y0 = 0;
  int x1 = -1;
  int y1 = -1;
};

/// The cells of the square circumscribing the disc of `radius_m` around `p` (plus one cell),
/// clipped to the grid; empty when it misses the grid or `p` is not finite. Clipped in
/// doubles, so huge coordinates are safe.
CellRange CellsAround(const GridInfo& info, const Vec2& p, double radius_m);

/// The free cell nearest to `cell` (Euclidean between centres, ties by lower index) within
/// `radius_cells`; `cell` itself when free; nullopt when none.
std::optional<Cell> NearestFreeCell(const planning::PlanningGrid& grid, const Cell& cell,
                                    int radius_cells);

/// The cell nearest to `cell` (Euclidean between centres, ties by lower index) within
/// `radius_cells` whose entry in `reachable` (planning::ReachableCells over `info`) is set; nullopt
/// when none is.
std::optional<Cell> NearestReachableCell(const GridInfo& info,
                                         const std::vector<std::uint8_t>& reachable,
                                         const Cell& cell, int radius_cells);

}  // namespace entropy_explorer::exploration
