#include "entropy_explorer/core/exploration/frontier_cells.h"

#include <algorithm>

#include "entropy_explorer/core/exploration/searching_goal_selector.h"
#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::exploration {

void FrontierMask(const mapping::OccupancyGrid& map, std::vector<std::uint8_t>* mask) {
  mask->resize(static_cast<size_t>(map.info().NumCells()));
  FrontierMaskRows(map, 0, map.info().height - 1, mask);
}

void FrontierMaskRows(const mapping::OccupancyGrid& map, int y0, int y1,
                      std::vector<std::uint8_t>* mask) {
  const GridInfo& info = map.info();
  const int w = info.width;
  const int h = info.height;
  y0 = std::max(0, y0);
  y1 = std::min(h - 1, y1);
  if (w <= 0 || y0 > y1) return;
  const float* l = map.log_odds().data();
  // near[r][x] = 1 when row r has an unknown cell (L == 0) in columns x-1..x+1; three rows
  // are kept, each padded so that columns -1 and w (outside the grid) read as known.
  std::vector<std::uint8_t> unknown(static_cast<size_t>(w) + 2, 0);
  std::vector<std::uint8_t> near(3 * static_cast<size_t>(w), 0);
  const std::vector<std::uint8_t> none(static_cast<size_t>(w), 0);
  auto fill_near = [&](int row, std::uint8_t* out) {
    const float* r = l + static_cast<size_t>(row) * w;
    std::uint8_t* u = unknown.data() + 1;
    for (int x = 0; x < w; ++x) u[x] = r[x] == 0.0f ? 1 : 0;
    for (int x = 0; x < w; ++x) out[x] = u[x - 1] | u[x] | u[x + 1];
  };
  auto near_row = [&](int row) -> std::uint8_t* { return near.data() + (row % 3) * w; };
  if (y0 > 0) fill_near(y0 - 1, near_row(y0 - 1));
  fill_near(y0, near_row(y0));
  for (int y = y0; y <= y1; ++y) {
    if (y + 1 < h) fill_near(y + 1, near_row(y + 1));
    const std::uint8_t* above = y + 1 < h ? near_row(y + 1) : none.data();
    const std::uint8_t* below = y > 0 ? near_row(y - 1) : none.data();
    const std::uint8_t* same = near_row(y);
    const float* r = l + static_cast<size_t>(y) * w;
    std::uint8_t* out = mask->data() + static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      out[x] = static_cast<std::uint8_t>((r[x] < 0.0f ? 1 : 0) & (above[x] | same[x] | below[x]));
    }
  }
}

int CountReachableFrontierCells(const mapping::OccupancyGrid& map,
                                const planning::PlanningGrid& planning_grid, const Cell& start,
                                int limit, std::vector<std::uint8_t>* reachable) {
  RequireMatchingGrids(map, planning_grid, "CountReachableFrontierCells");
  const GridInfo& info = map.info();
  const int w = info.width;
  const int h = info.height;
  const float* l = map.log_odds().data();
  int count = 0;
  if (limit <= 0) return 0;
  FloodReachable(planning_grid, start, reachable, [&](int y, int x0, int x1) {
    // Rows y-1..y+1 over columns x0-1..x1+1 hold every neighbour of the run; without an
    // unknown cell there the run has no frontier cell.
    const int c0 = std::max(0, x0 - 1);
    const int c1 = std::min(w - 1, x1 + 1);
    const int r0 = std::max(0, y - 1);
    const int r1 = std::min(h - 1, y + 1);
    bool any_unknown = false;
    for (int r = r0; r <= r1 && !any_unknown; ++r) {
      const float* row = l + static_cast<size_t>(r) * w;
      for (int x = c0; x <= c1; ++x) any_unknown |= row[x] == 0.0f;
    }
    if (!any_unknown) return true;
    const float* row = l + static_cast<size_t>(y) * w;
    for (int x = x0; x <= x1; ++x) {
      if (!(row[x] < 0.0f)) continue;
      bool frontier = false;
      for (int r = r0; r <= r1 && !frontier; ++r) {
        const float* n = l + static_cast<size_t>(r) * w;
        for (int c = std::max(0, x - 1); c <= std::min(w - 1, x + 1); ++c) {
          frontier |= n[c] == 0.0f;
        }
      }
      if (frontier && ++count >= limit) return false;
    }
    return true;
  });
  return count;
}

}  // namespace entropy_explorer::exploration
