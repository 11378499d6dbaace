#pragma once

#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::planning {

/// One row of a Moving AI `.map.scen` file (Sturtevant 2012). x = column, y = row, 0-based.
struct MovingAiScenario {
  int bucket = 0;
  std::string map;  ///< as written in the file (may hold a path)
  int map_width = 0;
  int map_height = 0;
  Cell start = Cell::Zero();
  Cell goal = Cell::Zero();
  /// 8-connected shortest length, diagonal sqrt(2), no corner cutting; ~6 significant figures.
  double optimal_length = 0.0;
};

/// Loads a Moving AI `.map` (header `type octile`, `height H`, `width W`, `map`, then H rows of
/// W characters; `.` `G` `S` passable, `@` `O` `T` `W` blocked) as a PlanningGrid of
/// resolution 1 with origin (0, 0): grid cell (x, y) is character x of map row y, the same
/// convention as the scenario files. (Map row 0 is the top of the picture but the grid's y = 0
/// row, so the map appears mirrored top to bottom when drawn in a y-up frame; distances are
/// unaffected.) Throws std::runtime_error naming the file and line on a missing file, a bad
/// header, a wrong row length or count, or an unknown character.
PlanningGrid LoadMovingAiMap(const std::string& path);

/// Loads every row of a `.map.scen` file (first line `version 1` or `version 1.0`, then
/// tab-separated rows `bucket map W H start_x start_y goal_x goal_y optimal_length`).
/// Throws std::runtime_error naming the file and line on a missing file or a malformed row.
std::vector<MovingAiScenario> LoadMovingAiScenarios(const std::string& path);

}  // namespace entropy_explorer::planning
