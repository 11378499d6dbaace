#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::exploration {

/// Goals kept out of selection for a number of cycles, by position (survives grid growth), or
/// until the map around them changed. Not thread-safe.
class GoalBlacklist {
 public:
  /// Keeps `position` out until cycle current_cycle + duration_cycles; non-finite positions
  /// are ignored. The map around it is recorded by the next ExpireChanged (or by the overload
  /// with a map).
  void Add(const Vec2& position, int current_cycle, int duration_cycles);
  /// As Add, recording the state of `map`'s cells within `change_radius_m` of `position` now.
  void Add(const Vec2& position, int current_cycle, int duration_cycles,
           const mapping::OccupancyGrid& map, double change_radius_m);
  /// Drops entries whose time is up (expire at cycle added + duration).
  void Expire(int current_cycle);
  /// Drops entries around which at least `min_changed_cells` (>= 1) cells of `map` within
  /// `radius_m` (between cell centres and the entry's cell centre) changed state (unknown L ==
  /// 0, free L < 0, occupied L > 0; cells outside the grid count as unknown) since the entry's
  /// map was recorded; records the map of entries that have none yet (or whose resolution
  /// differs). Returns the number dropped.
  int ExpireChanged(const mapping::OccupancyGrid& map, double radius_m, int min_changed_cells);
  /// True when `p` is within `radius_m` of an active entry.
  bool Contains(const Vec2& p, double radius_m) const;
  /// Marks (sets to 1) every cell of `mask` (row-major over `info`) whose centre lies within
  /// `radius_m` of an active entry; `mask` must have info.NumCells() entries.
  void Rasterize(const GridInfo& info, double radius_m, std::vector<std::uint8_t>* mask) const;
  int size() const { return static_cast<int>(entries_.size()); }

 private:
  struct Entry {
    Vec2 position;
    int expires_at_cycle;
    /// Cell states (0 unknown, 1 free, 2 occupied) of the square of half side `half` cells
    /// around the entry's cell, row-major; empty = not recorded yet.
    std::vector<std::uint8_t> states;
    int half = 0;
    double resolution_m = 0.0;
  };
  static void Record(const mapping::OccupancyGrid& map, double radius_m, Entry* entry);
  static int ChangedCells(const mapping::OccupancyGrid& map, double radius_m, const Entry& entry);
  std::vector<Entry> entries_;
};

}  // namespace entropy_explorer::exploration
