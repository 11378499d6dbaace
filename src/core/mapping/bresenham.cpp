#include "entropy_explorer/core/mapping/bresenham.h"

#include <algorithm>

namespace entropy_explorer::mapping {

std::vector<Cell> BresenhamLine(const Cell& from, const Cell& to) {
  std::vector<Cell> cells;
  cells.reserve(static_cast<size_t>(
      std::max(std::abs(to.x() - from.x()), std::abs(to.y() - from.y())) + 1));
  TraceLine(from, to, [&cells](const Cell& c) {
    cells.push_back(c);
    return true;
  });
  return cells;
}

}  // namespace entropy_explorer::mapping
