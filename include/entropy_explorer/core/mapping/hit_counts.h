#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::mapping {

/// How many scan endpoints fell in each cell of a grid: the evidence of a surface with no
/// subtraction. A log-odds cell is also lowered by every ray that crosses it, so at grazing
/// incidence a wall's face is worn away while the cells behind it, which no ray crosses, keep
/// what they got; counting endpoints leaves an obstacle where the returns are (SPEC section 9,
/// the filter's own map). Follows an OccupancyGrid's GridInfo as it grows. Not thread-safe.
class HitCounts {
 public:
  /// Counts saturate here.
  static constexpr std::uint16_t kMaxCount = 65535;

  /// Starts over on `info`, every count 0.
  void Reset(const GridInfo& info);
  /// Moves the counts onto `grown`, a grid of the same resolution and cell alignment that
  /// contains the current one (OccupancyGrid::GrowToContain's result); new cells count 0.
  /// Anything else starts over (Reset). No-op when `grown` equals the current grid.
  void Follow(const GridInfo& grown);

  /// Adds one to the endpoint cell of every ray of `scan` that returned, with
  /// OccupancyGrid::IntegrateScan's range rules and endpoint arithmetic (so the cell is the
  /// one that got l_occ): finite, range_min <= r < range_max. Endpoints outside the grid are
  /// not counted. When `changed` is given, the index of every counted cell is appended (a cell
  /// hit by several rays appears once per ray). Returns the number of endpoints counted.
  int AddEndpoints(const ScanView& scan, std::vector<int>* changed = nullptr);

  const GridInfo& info() const { return info_; }
  /// Row-major on info().
  const std::vector<std::uint16_t>& counts() const { return counts_; }

 private:
  GridInfo info_{0, 0, 0.0, Vec2::Zero()};
  std::vector<std::uint16_t> counts_;
};

}  // namespace entropy_explorer::mapping
