#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "entropy_explorer/core/exploration/planning_grid_cache.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::exploration::testing {

constexpr float kOccupied = 10.0f;  // the default clamp limits: a converged map
constexpr float kFree = -10.0f;

/// Map from rows of '#' (occupied), '.' (free), '?' (unknown); rows[0] is y = 0, origin (0, 0).
inline mapping::OccupancyGrid MapFromRows(const std::vector<std::string>& rows,
                                          double resolution = 0.1) {
  GridInfo info;
  info.width = static_cast<int>(rows.front().size());
  info.height = static_cast<int>(rows.size());
  info.resolution_m = resolution;
  mapping::OccupancyGrid map(info);
  for (int y = 0; y < info.height; ++y) {
    for (int x = 0; x < info.width; ++x) {
      const char ch = rows[y][x];
      if (ch == '#') map.SetLogOdds(Cell(x, y), kOccupied);
      if (ch == '.') map.SetLogOdds(Cell(x, y), kFree);
    }
  }
  return map;
}

/// Sets every cell of the box [x0, x1] x [y0, y1] (inclusive, clipped) to `log_odds`.
inline void FillBox(mapping::OccupancyGrid* map, int x0, int y0, int x1, int y1, float log_odds) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (map->info().Contains(Cell(x, y))) map->SetLogOdds(Cell(x, y), log_odds);
    }
  }
}

/// A width x height map, every cell unknown, resolution 0.1 m, origin (0, 0).
inline mapping::OccupancyGrid UnknownMap(int width, int height, double resolution = 0.1) {
  GridInfo info;
  info.width = width;
  info.height = height;
  info.resolution_m = resolution;
  return mapping::OccupancyGrid(info);
}

/// The planning grid with the robot radius only, no margin: the 1-cell walls of the test maps
/// block one cell on each side and narrow gaps keep free cells.
inline planning::PlanningGrid ThinPlanning(const mapping::OccupancyGrid& map) {
  planning::InflationConfig inflation;
  inflation.margin_m = 0.0;
  return PlanningGridFromMap(map, inflation);
}

/// `errors` holds one entry per name in `fields`, each starting "<field> = " (Describe's form).
inline void ExpectOneErrorPerField(const ValidationErrors& errors,
                                   const std::vector<std::string>& fields) {
  EXPECT_EQ(errors.size(), fields.size());
  for (const std::string& field : fields) {
    bool found = false;
    for (const std::string& e : errors) found = found || e.rfind(field + " = ", 0) == 0;
    EXPECT_TRUE(found) << field;
  }
}

/// Planning grid from rows of '#' (blocked) and anything else (free); rows[0] is y = 0, 1 m cells.
inline planning::PlanningGrid GridFromRows(const std::vector<std::string>& rows) {
  planning::PlanningGrid grid;
  grid.info.width = static_cast<int>(rows.front().size());
  grid.info.height = static_cast<int>(rows.size());
  grid.info.resolution_m = 1.0;
  for (const std::string& row : rows) {
    for (char ch : row) grid.blocked.push_back(ch == '#' ? 1 : 0);
  }
  return grid;
}

}  // namespace entropy_explorer::exploration::testing
