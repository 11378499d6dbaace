#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::metrics {

/// Coverage of a map against the TRUE world (SPEC section 6): the share of the true reachable
/// free cells (world::ReachableFreeCells at `robot_radius_m`) that the map has observed. The
/// reachable raster is built on the map's own GridInfo the first time a map of that geometry is
/// seen and rebuilt only when the geometry changes (about 9 ms for 400 x 400 cells), so
/// evaluating one map costs one pass over its cells. Not thread-safe.
class CoverageEvaluator {
 public:
  /// Takes a copy of the world. `robot_radius_m` must be finite and >= 0 (throws
  /// std::invalid_argument otherwise).
  CoverageEvaluator(world::World world, double robot_radius_m);

  /// Share in [0, 1] of the true reachable free cells whose value in `data` (row-major as
  /// nav_msgs/OccupancyGrid: -1 unknown, 0..100 occupancy) is not -1. NaN when the map is
  /// empty, `data` does not hold info.NumCells() values, or no cell of the grid is reachable
  /// (for example a grid that does not cover the start).
  double Coverage(const GridInfo& info, const std::vector<std::int8_t>& data);

  /// Number of true reachable free cells on the last evaluated geometry.
  int reachable_cells() const { return reachable_count_; }
  /// How many times the reachable raster was built (1 while the geometry stays the same).
  int raster_builds() const { return raster_builds_; }

 private:
  world::World world_;
  double robot_radius_m_;
  GridInfo info_;
  bool has_raster_ = false;
  std::vector<int> reachable_indices_;
  int reachable_count_ = 0;
  int raster_builds_ = 0;
};

}  // namespace entropy_explorer::metrics
