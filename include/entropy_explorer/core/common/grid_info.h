#pragma once

#include <cmath>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer {

/// Geometry of a regular 2D grid: cell (0,0) has its lower-left corner at `origin` (map frame),
/// x grows with the column, y with the row, as in nav_msgs/OccupancyGrid. Cells are stored
/// row-major: index = y * width + x.
struct GridInfo {
  int width = 0;
  int height = 0;
  double resolution_m = 0.1;
  Vec2 origin = Vec2::Zero();

  int NumCells() const { return width * height; }
  bool Contains(const Cell& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.x() < width && c.y() < height;
  }
  int Index(const Cell& c) const { return c.y() * width + c.x(); }
  Cell CellOfIndex(int index) const { return Cell(index % width, index / width); }
  /// The cell that contains `p` (may lie outside the grid; check with Contains()).
  Cell WorldToCell(const Vec2& p) const {
    return Cell(static_cast<int>(std::floor((p.x() - origin.x()) / resolution_m)),
                static_cast<int>(std::floor((p.y() - origin.y()) / resolution_m)));
  }
  /// Centre of cell `c`, metres.
  Vec2 CellCenter(const Cell& c) const {
    return origin + Vec2((c.x() + 0.5) * resolution_m, (c.y() + 0.5) * resolution_m);
  }
  bool operator==(const GridInfo& o) const {
    return width == o.width && height == o.height && resolution_m == o.resolution_m &&
           origin == o.origin;
  }
};

}  // namespace entropy_explorer
