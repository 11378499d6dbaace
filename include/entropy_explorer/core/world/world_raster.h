#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::world {

/// The grid over the world boundary plus `margin_m` on every side:
/// ceil((size + 2 * margin_m) / resolution_m) cells per axis, origin at boundary_min - margin.
/// This is the grid of the mapper and of the coverage metric. Requires resolution_m > 0 and a
/// world that passes ValidateWorld() (so the cell count fits the budget).
GridInfo WorldGridInfo(const World& world, double resolution_m, double margin_m);

/// Cell count of WorldGridInfo() computed in floating point, so an oversized world can be
/// detected without overflowing int. Returns +inf for a non-finite or inverted size.
double WorldGridCellCount(const World& world, double resolution_m, double margin_m);

/// 1 where the centre of the cell is not free (World::IsFree() is false: outside or on the
/// boundary, in an obstacle polygon, in a solid raster cell), 0 elsewhere. Row-major as
/// GridInfo::Index(). Polygons are filled by scanline, O(cells + edges * rows).
std::vector<std::uint8_t> RasterizeOccupied(const World& world, const GridInfo& grid);

/// 1 for cells whose centre is free, at least `robot_radius_m` from every wall, and 8-connected
/// through such cells to the cell of world.start; 0 elsewhere (all 0 when the start cell
/// itself fails). The denominator of the coverage metric.
///
/// The wall distance comes from a Euclidean distance transform of RasterizeOccupied(): the
/// distance from a free cell centre to the nearest occupied cell centre, minus half a cell
/// (the wall lies between the two centres). It is exact for axis-aligned walls on cell edges
/// and within about one cell otherwise; a wall thinner than a cell can slip between cell
/// centres and be missed entirely. Cells outside `grid` count as occupied. O(cells + edges *
/// rows): about 9 ms CPU for a 400 x 400 grid with 500 edges, some 200 times faster than
/// testing the distance to every segment per cell (bench/world_raster_bench.cpp).
std::vector<std::uint8_t> ReachableFreeCells(const World& world, const GridInfo& grid,
                                             double robot_radius_m);

/// Distance of every cell centre to the nearest wall as ReachableFreeCells() measures it,
/// metres; 0 for occupied cells. Row-major as GridInfo::Index().
std::vector<float> WallClearance(const World& world, const GridInfo& grid);

}  // namespace entropy_explorer::world
