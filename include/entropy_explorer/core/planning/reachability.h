#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::planning {

/// Which neighbours of a free cell it is connected to.
enum class Connectivity {
  /// The planners' 8 moves without corner cutting (grid_moves.h): a diagonal only when both
  /// orthogonal neighbours are free. Such a diagonal can always be replaced by those two
  /// orthogonal moves, so the component is the 4-connected one.
  kNoCornerCutting,
  /// All 8 neighbours, a diagonal even between two blocked orthogonal neighbours.
  kEight,
};

/// A row-major mask of width x height cells, a nonzero byte = blocked. Non-owning: `blocked`
/// points at width * height bytes that outlive the view.
struct BlockedMask {
  const std::uint8_t* blocked = nullptr;
  int width = 0;
  int height = 0;

  static BlockedMask Of(const PlanningGrid& grid) {
    return {grid.blocked.data(), grid.info.width, grid.info.height};
  }
};

/// Reports a run of reached cells: row `y`, columns `x0` to `x1` inclusive. Returning false
/// stops the search.
using RunVisitor = std::function<bool(int y, int x0, int x1)>;

/// The free cells connected to `start`, found as a breadth-first search over runs (maximal
/// horizontal stretches of free cells; two runs in adjacent rows are connected when their
/// columns overlap, or touch diagonally for kEight). A row is cut into runs only when the
/// search first reaches it, so a search that stops early reads little of the mask.
/// `reachable` gets width * height entries, 1 = reached (start included); all zero when `start`
/// is blocked or outside. Each run is passed to `on_run` (may be empty) as soon as it is
/// marked; when it returns false the search stops and `reachable` holds the runs reported so
/// far.
void FloodRuns(const BlockedMask& mask, const Cell& start, Connectivity connectivity,
               std::vector<std::uint8_t>* reachable, const RunVisitor& on_run);

/// FloodRuns over grid.blocked with the planners' moves (kNoCornerCutting): exactly the cells
/// A* and RRT can reach from `start`.
void FloodReachable(const PlanningGrid& grid, const Cell& start,
                    std::vector<std::uint8_t>* reachable, const RunVisitor& on_run);

/// FloodReachable without a visitor: every cell the planners can reach from `start`.
void ReachableCells(const PlanningGrid& grid, const Cell& start,
                    std::vector<std::uint8_t>* reachable);

/// True when `goal` can be reached from `start` by the planners' moves; false when either is
/// blocked or outside. The search stops at the goal's run.
bool Reachable(const PlanningGrid& grid, const Cell& start, const Cell& goal);

/// Labels of the components of the free cells of `mask`: -1 for blocked cells, 0, 1, ... in
/// the order of the first cell (row-major) of each component. Built from the same run search
/// as FloodRuns, one search per component.
std::vector<int> LabelComponents(const BlockedMask& mask, Connectivity connectivity);

/// LabelComponents over grid.blocked with the planners' moves (kNoCornerCutting).
std::vector<int> LabelFreeComponents(const PlanningGrid& grid);

}  // namespace entropy_explorer::planning
