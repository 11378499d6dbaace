#pragma once

#include <random>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::planning::testing {

inline std::string MovingAiPath(const std::string& file) {
  return std::string(EE_SOURCE_DIR) + "/../shared/data/movingai/" + file;
}

/// Grid from rows of '#' (blocked) and '.' (free); rows[0] is y = 0.
inline PlanningGrid GridFromRows(const std::vector<std::string>& rows, double resolution = 1.0) {
  PlanningGrid grid;
  grid.info.width = static_cast<int>(rows.front().size());
  grid.info.height = static_cast<int>(rows.size());
  grid.info.resolution_m = resolution;
  for (const std::string& row : rows) {
    for (char ch : row) grid.blocked.push_back(ch == '#' ? 1 : 0);
  }
  return grid;
}

/// Random grid with each cell blocked with probability `density`.
inline PlanningGrid RandomGrid(int width, int height, double density, std::uint64_t seed,
                               double resolution = 1.0) {
  std::mt19937_64 rng(DeriveSeed(seed, "test_grid"));
  PlanningGrid grid;
  grid.info.width = width;
  grid.info.height = height;
  grid.info.resolution_m = resolution;
  grid.info.origin = Vec2(-1.5, 2.25);
  for (int i = 0; i < width * height; ++i) {
    grid.blocked.push_back(NormalSampler::Uniform(rng) < density ? 1 : 0);
  }
  return grid;
}

/// Independent collision check of a polyline: samples every `spacing` metres (a fraction of a
/// cell) and requires every sample to be in a free cell.
inline bool DenselyFree(const PlanningGrid& grid, const std::vector<Vec2>& path, double spacing) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec2 d = path[i + 1] - path[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing)));
    for (int k = 0; k <= n; ++k) {
      if (grid.IsBlocked(grid.info.WorldToCell(path[i] + d * (static_cast<double>(k) / n)))) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace entropy_explorer::planning::testing
