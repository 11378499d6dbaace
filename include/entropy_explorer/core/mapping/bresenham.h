#pragma once

#include <cstdlib>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::mapping {

/// Integer Bresenham traversal from cell `from` to cell `to`, both included, in every octant and
/// along the axes. Each step moves one cell along the major axis (|dx| >= |dy| -> x), and the
/// minor coordinate follows the rounded ideal line; ties (error exactly half a cell) step the
/// minor axis. Visits max(|dx|, |dy|) + 1 cells, each exactly once, first `from`, last `to`.
///
/// `visit(const Cell&)` returns true to continue and false to stop early. Returns true when the
/// traversal reached `to`, false when `visit` stopped it.
template <typename Visitor>
bool TraceLine(const Cell& from, const Cell& to, Visitor&& visit) {
  const int dx = std::abs(to.x() - from.x());
  const int dy = std::abs(to.y() - from.y());
  const int sx = to.x() >= from.x() ? 1 : -1;
  const int sy = to.y() >= from.y() ? 1 : -1;
  Cell c = from;
  if (dx >= dy) {
    // err tracks 2 * dx * (minor offset of the ideal line - current minor offset) - dx.
    int err = 2 * dy - dx;
    for (int i = 0; i <= dx; ++i) {
      if (!visit(static_cast<const Cell&>(c))) return false;
      if (err >= 0) {
        c.y() += sy;
        err -= 2 * dx;
      }
      err += 2 * dy;
      c.x() += sx;
    }
  } else {
    int err = 2 * dx - dy;
    for (int i = 0; i <= dy; ++i) {
      if (!visit(static_cast<const Cell&>(c))) return false;
      if (err >= 0) {
        c.x() += sx;
        err -= 2 * dy;
      }
      err += 2 * dx;
      c.y() += sy;
    }
  }
  return true;
}

/// The cells TraceLine visits from `from` to `to`, in order.
std::vector<Cell> BresenhamLine(const Cell& from, const Cell& to);

}  // namespace entropy_explorer::mapping
