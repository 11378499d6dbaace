#include "entropy_explorer/core/exploration/cell_search.h"

#include <algorithm>
#include <cmath>

namespace entropy_explorer::exploration {

CellRange CellsAround(const GridInfo& info, const Vec2& p, double radius_m) {
  CellRange range;
  const double reach = radius_m / info.resolution_m + 1.0;
  const double cx = (p.x() - info.origin.x()) / info.resolution_m;
  const double cy = (p.y() - info.origin.y()) / info.resolution_m;
  const double lo_x = std::floor(cx - reach);
  const double hi_x = std::ceil(cx + reach);
  const double lo_y = std::floor(cy - reach);
  const double hi_y = std::ceil(cy + reach);
  if (!(hi_x >= 0.0 && lo_x <= info.width - 1.0 && hi_y >= 0.0 && lo_y <= info.height - 1.0)) {
    return range;
  }
  range.x0 = static_cast<int>(std::max(0.0, lo_x));
  range.y0 = static_cast<int>(std::max(0.0, lo_y));
  range.x1 = static_cast<int>(std::min(info.width - 1.0, hi_x));
  range.y1 = static_cast<int>(std::min(info.height - 1.0, hi_y));
  return range;
}

std::optional<Cell> NearestReachableCell(const GridInfo& info,
                                         const std::vector<std::uint8_t>& reachable,
                                         const Cell& cell, int radius_cells) {
  std::optional<Cell> best;
  long best_d2 = 0;
  int best_index = 0;
  const long r2 = static_cast<long>(radius_cells) * radius_cells;
  if (reachable.size() != static_cast<size_t>(info.NumCells())) return best;
  for (int dy = -radius_cells; dy <= radius_cells; ++dy) {
    for (int dx = -radius_cells; dx <= radius_cells; ++dx) {
      const long d2 = static_cast<long>(dx) * dx + static_cast<long>(dy) * dy;
      if (d2 > r2) continue;
      const Cell c(cell.x() + dx, cell.y() + dy);
      if (!info.Contains(c)) continue;
      const int index = info.Index(c);
      if (!reachable[static_cast<size_t>(index)]) continue;
      if (!best || d2 < best_d2 || (d2 == best_d2 && index < best_index)) {
        best = c;
        best_d2 = d2;
        best_index = index;
      }
    }
  }
  return best;
}

std::optional<Cell> NearestFreeCell(const planning::PlanningGrid& grid, const Cell& cell,
                                    int radius_cells) {
  if (!grid.IsBlocked(cell)) return cell;
  std::optional<Cell> best;
  long best_d2 = 0;
  int best_index = 0;
  const long r2 = static_cast<long>(radius_cells) * radius_cells;
  for (int dy = -radius_cells; dy <= radius_cells; ++dy) {
    for (int dx = -radius_cells; dx <= radius_cells; ++dx) {
      const long d2 = static_cast<long>(dx) * dx + static_cast<long>(dy) * dy;
      if (d2 > r2) continue;
      const Cell c(cell.x() + dx, cell.y() + dy);
      if (grid.IsBlocked(c)) continue;
      const int index = grid.info.Index(c);
      if (!best || d2 < best_d2 || (d2 == best_d2 && index < best_index)) {
        best = c;
        best_d2 = d2;
        best_index = index;
      }
    }
  }
  return best;
}

}  // namespace entropy_explorer::exploration
