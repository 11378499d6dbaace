#include "entropy_explorer/core/planning/path_smoothing.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace entropy_explorer::planning {

namespace {

// From each kept index jump to the farthest later index j with clear(i, j); i + 1 is always
// reachable.
template <typename Clear>
std::vector<int> GreedyShortcut(int n, const Clear& clear) {
  std::vector<int> kept;
  if (n == 0) return kept;
  int i = 0;
  kept.push_back(0);
  while (i < n - 1) {
    int next = i + 1;
    for (int j = n - 1; j > i + 1; --j) {
      if (clear(i, j)) {
        next = j;
        break;
      }
    }
    kept.push_back(next);
    i = next;
  }
  return kept;
}

}  // namespace

namespace {

// The supercover walk of LineOfSight: -1 when the segment touches a blocked cell, otherwise the
// number of soft-band cells it touches (its end cells included).
int SoftCellsOnLine(const PlanningGrid& grid, const Cell& a, const Cell& b) {
  int x = a.x();
  int y = a.y();
  if (grid.IsBlocked(a) || grid.IsBlocked(b)) return -1;
  int soft = grid.IsSoft(a) ? 1 : 0;
  const int nx = std::abs(b.x() - a.x());
  const int ny = std::abs(b.y() - a.y());
  const int sx = b.x() > a.x() ? 1 : -1;
  const int sy = b.y() > a.y() ? 1 : -1;
  // Walk from centre to centre: the next vertical cell edge is crossed at parameter
  // (0.5 + ix) / nx and the next horizontal one at (0.5 + iy) / ny; compare them exactly in
  // integers by cross-multiplying.
  int ix = 0;
  int iy = 0;
  while (ix < nx || iy < ny) {
    const long cross_x = static_cast<long>(1 + 2 * ix) * ny;
    const long cross_y = static_cast<long>(1 + 2 * iy) * nx;
    if (cross_x == cross_y) {
      // Through a corner: the segment touches both side cells.
      const Cell side_x(x + sx, y), side_y(x, y + sy);
      if (grid.IsBlocked(side_x) || grid.IsBlocked(side_y)) return -1;
      soft += (grid.IsSoft(side_x) ? 1 : 0) + (grid.IsSoft(side_y) ? 1 : 0);
      x += sx;
      y += sy;
      ++ix;
      ++iy;
    } else if (cross_x < cross_y) {
      x += sx;
      ++ix;
    } else {
      y += sy;
      ++iy;
    }
    const Cell c(x, y);
    if (grid.IsBlocked(c)) return -1;
    if (grid.IsSoft(c)) ++soft;
  }
  return soft;
}

}  // namespace

bool LineOfSight(const PlanningGrid& grid, const Cell& a, const Cell& b) {
  return SoftCellsOnLine(grid, a, b) >= 0;
}

std::vector<int> ShortcutIndices(const PlanningGrid& grid, const std::vector<Cell>& cells) {
  if (grid.soft.empty()) {
    return GreedyShortcut(static_cast<int>(cells.size()), [&](int i, int j) {
      return LineOfSight(grid, cells[i], cells[j]);
    });
  }
  // With a soft band a shortcut may touch no more soft cells than the path it replaces: it
  // still goes straight through a door, but does not cut a corner the path went round.
  std::vector<int> soft_before(cells.size() + 1, 0);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    soft_before[k + 1] = soft_before[k] + (grid.IsSoft(cells[k]) ? 1 : 0);
  }
  return GreedyShortcut(static_cast<int>(cells.size()), [&](int i, int j) {
    const int on_line = SoftCellsOnLine(grid, cells[i], cells[j]);
    return on_line >= 0 && on_line <= soft_before[j + 1] - soft_before[i];
  });
}

bool SegmentClear(const PlanningGrid& grid, const Vec2& a, const Vec2& b) {
  if (!a.allFinite() || !b.allFinite()) return false;
  constexpr double kCornerEpsilon = 1e-9;
  const double inv_res = 1.0 / grid.info.resolution_m;
  const Vec2 ua = (a - grid.info.origin) * inv_res;
  const Vec2 ub = (b - grid.info.origin) * inv_res;
  const Vec2 d = ub - ua;
  int x = static_cast<int>(std::floor(ua.x()));
  int y = static_cast<int>(std::floor(ua.y()));
  if (grid.IsBlocked(Cell(x, y))) return false;
  const int sx = d.x() > 0.0 ? 1 : -1;
  const int sy = d.y() > 0.0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  // Parameter t in [0, 1] along ab at which the next vertical / horizontal cell edge is crossed.
  double t_x = inf;
  double t_y = inf;
  double dt_x = inf;
  double dt_y = inf;
  if (d.x() != 0.0) {
    dt_x = 1.0 / std::abs(d.x());
    t_x = (sx > 0 ? (x + 1 - ua.x()) : (ua.x() - x)) * dt_x;
  }
  if (d.y() != 0.0) {
    dt_y = 1.0 / std::abs(d.y());
    t_y = (sy > 0 ? (y + 1 - ua.y()) : (ua.y() - y)) * dt_y;
  }
  while (std::min(t_x, t_y) <= 1.0) {
    if (std::abs(t_x - t_y) <= kCornerEpsilon) {
      if (grid.IsBlocked(Cell(x + sx, y)) || grid.IsBlocked(Cell(x, y + sy))) return false;
      x += sx;
      y += sy;
      t_x += dt_x;
      t_y += dt_y;
    } else if (t_x < t_y) {
      x += sx;
      t_x += dt_x;
    } else {
      y += sy;
      t_y += dt_y;
    }
    if (grid.IsBlocked(Cell(x, y))) return false;
  }
  return true;
}

std::vector<int> ShortcutPointIndices(const PlanningGrid& grid, const std::vector<Vec2>& points) {
  return GreedyShortcut(static_cast<int>(points.size()), [&](int i, int j) {
    return SegmentClear(grid, points[i], points[j]);
  });
}

double PolylineLength(const std::vector<Vec2>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

}  // namespace entropy_explorer::planning
