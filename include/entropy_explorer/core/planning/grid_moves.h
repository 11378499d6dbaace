#pragma once

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::planning {

/// The planners' 8-connected move set (SPEC section 6 "A*"), move k = 0..7: orthogonal E, W,
/// N, S, then diagonal NE, NW, SE, SW. Cell (x, y) moves to (x + kMoveDx[k], y + kMoveDy[k]).
inline constexpr int kMoveDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
inline constexpr int kMoveDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};

/// True for the diagonal moves (cost sqrt(2) * resolution instead of resolution).
constexpr bool IsDiagonalMove(int k) { return k >= 4; }

/// The one rule for which moves are allowed: calls `visit(k, next, next_index)` for each move
/// k from cell `c`, in the order above, whose target `next` is a free cell of `grid` (inside,
/// not blocked) and, for a diagonal, whose two orthogonal neighbours are both free (no corner
/// cutting). `next_index` is grid.info.Index(next). `c` itself is not checked. AStarPlanner's
/// inner loop applies the same rule on its padded copy of the grid without bounds checks
/// (astar_planner.cpp); the reference A* and the reachability tests (planning/reachability.h
/// searches the same component over runs) share this definition.
template <typename Visit>
inline void ForEachMove(const PlanningGrid& grid, const Cell& c, Visit&& visit) {
  for (int k = 0; k < 8; ++k) {
    const Cell next(c.x() + kMoveDx[k], c.y() + kMoveDy[k]);
    if (grid.IsBlocked(next)) continue;
    if (IsDiagonalMove(k) && (grid.IsBlocked(Cell(next.x(), c.y())) ||
                              grid.IsBlocked(Cell(c.x(), next.y())))) {
      continue;
    }
    visit(k, next, grid.info.Index(next));
  }
}

}  // namespace entropy_explorer::planning
