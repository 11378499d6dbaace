#include "entropy_explorer/core/exploration/selection_cache.h"

#include <algorithm>
#include <cstring>

#include "entropy_explorer/core/exploration/frontier_cells.h"
#include "entropy_explorer/core/exploration/searching_goal_selector.h"
#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::exploration {

const std::vector<std::uint8_t>& SelectionCache::Frontier(const mapping::OccupancyGrid& map) {
  const GridInfo& info = map.info();
  const std::vector<std::uint64_t>& stamps = map.row_stamps();
  if (!frontier_valid_ || !(frontier_info_ == info) || frontier_stamps_.size() != stamps.size()) {
    FrontierMask(map, &frontier_);
    frontier_info_ = info;
    frontier_stamps_ = stamps;
    frontier_valid_ = true;
    last_frontier_rows_ = info.height;
    return frontier_;
  }
  // A changed row y changes the mask of rows y-1..y+1: spans of changed rows, grown by one.
  last_frontier_rows_ = 0;
  const int h = info.height;
  int y = 0;
  int done = -1;  // the last row recomputed
  while (y < h) {
    if (frontier_stamps_[static_cast<size_t>(y)] == stamps[static_cast<size_t>(y)]) {
      ++y;
      continue;
    }
    int end = y;
    while (end + 1 < h &&
           frontier_stamps_[static_cast<size_t>(end + 1)] != stamps[static_cast<size_t>(end + 1)]) {
      ++end;
    }
    // Row y-1 may have ended the previous span, grown by one, already.
    const int y0 = std::max(done + 1, y - 1);
    const int y1 = std::min(h - 1, end + 1);
    FrontierMaskRows(map, y0, y1, &frontier_);
    last_frontier_rows_ += y1 - y0 + 1;
    done = y1;
    y = end + 1;
  }
  frontier_stamps_ = stamps;
  return frontier_;
}

const std::vector<std::uint8_t>& SelectionCache::Reachable(const planning::PlanningGrid& grid,
                                                           const Cell& start) {
  const GridInfo& info = grid.info;
  const bool inside = info.Contains(start);
  if (reach_valid_ && inside && reach_info_ == info && reach_blocked_.size() == grid.blocked.size() &&
      reachable_[static_cast<size_t>(info.Index(start))] != 0 &&
      std::memcmp(reach_blocked_.data(), grid.blocked.data(), grid.blocked.size()) == 0) {
    return reachable_;
  }
  planning::ReachableCells(grid, start, &reachable_);
  reach_info_ = info;
  reach_blocked_ = grid.blocked;
  reach_valid_ = true;
  ++floods_;
  return reachable_;
}

int SelectionCache::CountReachableFrontier(const mapping::OccupancyGrid& map,
                                           const planning::PlanningGrid& grid, const Cell& start) {
  RequireMatchingGrids(map, grid, "SelectionCache::CountReachableFrontier");
  const std::vector<std::uint8_t>& reachable = Reachable(grid, start);
  const std::vector<std::uint8_t>& frontier = Frontier(map);
  const std::uint8_t* r = reachable.data();
  const std::uint8_t* f = frontier.data();
  const size_t n = frontier.size();
  int count = 0;
  for (size_t i = 0; i < n; ++i) count += f[i] & r[i];
  return count;
}

}  // namespace entropy_explorer::exploration
