// Every fill that planning/reachability.h replaced gives the answer it gave before. The
// references below are the replaced implementations, kept small: RRT's depth-first
// Reachable(), the query sampler's per-cell component labelling, the world raster's coverage
// fill, and the exploration's run search (its report order, which CountReachableFrontierCells
// stops in, included).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/planning/grid_moves.h"
#include "entropy_explorer/core/planning/query_sampler.h"
#include "entropy_explorer/core/planning/reachability.h"
#include "entropy_explorer/core/planning/rrt_planner.h"
#include "entropy_explorer/core/world/world_generator.h"
#include "entropy_explorer/core/world/world_raster.h"
#include "test_grids.h"

namespace entropy_explorer::planning {
namespace {

// rrt_planner.cpp's Reachable() as it was (d5c368d): depth first over the planners' moves.
bool ReferenceRrtReachable(const PlanningGrid& grid, const Cell& start, const Cell& goal) {
  if (grid.IsBlocked(start) || grid.IsBlocked(goal)) return false;
  const GridInfo& info = grid.info;
  std::vector<std::uint8_t> seen(grid.blocked.size(), 0);
  std::vector<int> stack = {info.Index(start)};
  seen[stack.back()] = 1;
  while (!stack.empty()) {
    const int index = stack.back();
    stack.pop_back();
    if (index == info.Index(goal)) return true;
    ForEachMove(grid, info.CellOfIndex(index), [&](int, const Cell&, int next) {
      if (seen[next]) return;
      seen[next] = 1;
      stack.push_back(next);
    });
  }
  return false;
}

// query_sampler.cpp's LabelFreeComponents as it was (d5c368d).
std::vector<int> ReferenceLabelFreeComponents(const PlanningGrid& grid) {
  const GridInfo& info = grid.info;
  std::vector<int> label(static_cast<size_t>(info.NumCells()), -1);
  const int dx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  const int dy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  std::vector<int> stack;
  int next_label = 0;
  for (int seed_index = 0; seed_index < info.NumCells(); ++seed_index) {
    if (label[seed_index] >= 0 || grid.blocked[seed_index] != 0) continue;
    label[seed_index] = next_label;
    stack.assign(1, seed_index);
    while (!stack.empty()) {
      const Cell c = info.CellOfIndex(stack.back());
      stack.pop_back();
      for (int k = 0; k < 8; ++k) {
        const Cell n(c.x() + dx[k], c.y() + dy[k]);
        if (grid.IsBlocked(n)) continue;
        if (k >= 4 && (grid.IsBlocked(Cell(n.x(), c.y())) || grid.IsBlocked(Cell(c.x(), n.y())))) {
          continue;
        }
        const int ni = info.Index(n);
        if (label[ni] >= 0) continue;
        label[ni] = next_label;
        stack.push_back(ni);
      }
    }
    ++next_label;
  }
  return label;
}

// world_raster.cpp's ReachableFreeCells() as it was (d5c368d): depth first over all 8
// neighbours of the cells clear of the walls by the robot radius.
std::vector<std::uint8_t> ReferenceReachableFreeCells(const world::World& world,
                                                      const GridInfo& g, double radius_m) {
  std::vector<std::uint8_t> reach(static_cast<size_t>(g.NumCells()), 0);
  const Cell start = g.WorldToCell(world.start);
  if (!g.Contains(start)) return reach;
  const std::vector<float> clearance = world::WallClearance(world, g);
  const double tol = 1e-5 * std::max(1.0, radius_m);
  auto clear = [&](int i) {
    return clearance[i] > 0.0f && static_cast<double>(clearance[i]) >= radius_m - tol;
  };
  if (!clear(g.Index(start))) return reach;
  std::vector<int> stack{g.Index(start)};
  reach[g.Index(start)] = 1;
  while (!stack.empty()) {
    const Cell c = g.CellOfIndex(stack.back());
    stack.pop_back();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n(c.x() + dx, c.y() + dy);
        if ((dx == 0 && dy == 0) || !g.Contains(n)) continue;
        const int ni = g.Index(n);
        if (reach[ni] || !clear(ni)) continue;
        reach[ni] = 1;
        stack.push_back(ni);
      }
    }
  }
  return reach;
}

// The same clear cells filled without corner cutting: what the coverage fill must not be.
std::vector<std::uint8_t> FourConnectedClearCells(const world::World& world, const GridInfo& g,
                                                  double radius_m) {
  const std::vector<float> clearance = world::WallClearance(world, g);
  const double tol = 1e-5 * std::max(1.0, radius_m);
  std::vector<std::uint8_t> blocked(clearance.size());
  for (size_t i = 0; i < blocked.size(); ++i) {
    blocked[i] = clearance[i] > 0.0f && static_cast<double>(clearance[i]) >= radius_m - tol ? 0 : 1;
  }
  std::vector<std::uint8_t> reach;
  FloodRuns({blocked.data(), g.width, g.height}, g.WorldToCell(world.start),
            Connectivity::kNoCornerCutting, &reach, nullptr);
  return reach;
}

using RunReport = std::tuple<int, int, int>;  // y, x0, x1

// The exploration's run search, every row cut up front: breadth first over runs, a run's
// row above before its row below, the runs of a row by column.
std::vector<RunReport> ReferenceRunOrder(const PlanningGrid& grid, const Cell& start) {
  std::vector<RunReport> order;
  if (grid.IsBlocked(start)) return order;
  const int w = grid.info.width;
  std::vector<std::vector<std::pair<int, int>>> runs(static_cast<size_t>(grid.info.height));
  for (int y = 0; y < grid.info.height; ++y) {
    for (int x = 0; x < w; ++x) {
      if (grid.IsBlocked(Cell(x, y))) continue;
      int x1 = x;
      while (x1 + 1 < w && !grid.IsBlocked(Cell(x1 + 1, y))) ++x1;
      runs[static_cast<size_t>(y)].emplace_back(x, x1);
      x = x1;
    }
  }
  std::vector<std::vector<std::uint8_t>> seen(runs.size());
  for (size_t y = 0; y < runs.size(); ++y) seen[y].assign(runs[y].size(), 0);
  std::vector<std::pair<int, size_t>> queue;  // (row, run in row)
  for (size_t r = 0; r < runs[static_cast<size_t>(start.y())].size(); ++r) {
    const auto [x0, x1] = runs[static_cast<size_t>(start.y())][r];
    if (x0 <= start.x() && start.x() <= x1) {
      seen[static_cast<size_t>(start.y())][r] = 1;
      queue.emplace_back(start.y(), r);
    }
  }
  for (size_t next = 0; next < queue.size(); ++next) {
    const auto [y, r] = queue[next];
    const auto [x0, x1] = runs[static_cast<size_t>(y)][r];
    order.emplace_back(y, x0, x1);
    for (const int ny : {y - 1, y + 1}) {
      if (ny < 0 || ny >= grid.info.height) continue;
      for (size_t k = 0; k < runs[static_cast<size_t>(ny)].size(); ++k) {
        const auto [a0, a1] = runs[static_cast<size_t>(ny)][k];
        if (a1 < x0 || a0 > x1 || seen[static_cast<size_t>(ny)][k]) continue;
        seen[static_cast<size_t>(ny)][k] = 1;
        queue.emplace_back(ny, k);
      }
    }
  }
  return order;
}

TEST(ReachabilityCallersTest, RrtReachableAnswersAsBefore) {
  int reachable_pairs = 0;
  int pairs = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const double density : {0.1, 0.35, 0.5}) {
      const PlanningGrid grid = testing::RandomGrid(33, 21, density, seed);
      std::mt19937_64 rng(DeriveSeed(seed, "rrt_reachable_pairs"));
      for (int k = 0; k < 60; ++k) {
        const Cell s(static_cast<int>(NormalSampler::Uniform(rng) * 35) - 1,
                     static_cast<int>(NormalSampler::Uniform(rng) * 23) - 1);
        const Cell g(static_cast<int>(NormalSampler::Uniform(rng) * 35) - 1,
                     static_cast<int>(NormalSampler::Uniform(rng) * 23) - 1);
        const bool expected = ReferenceRrtReachable(grid, s, g);
        ASSERT_EQ(Reachable(grid, s, g), expected)
            << "seed " << seed << " density " << density << " " << s.transpose() << " -> "
            << g.transpose();
        reachable_pairs += expected ? 1 : 0;
        ++pairs;
      }
    }
  }
  EXPECT_GT(reachable_pairs, pairs / 10);
  EXPECT_LT(reachable_pairs, pairs * 9 / 10);
}

TEST(ReachabilityCallersTest, QuerySamplerLabelsAsBefore) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const double density : {0.0, 0.2, 0.4, 0.6, 1.0}) {
      const PlanningGrid grid = testing::RandomGrid(29, 26, density, seed);
      ASSERT_EQ(LabelFreeComponents(grid), ReferenceLabelFreeComponents(grid))
          << "seed " << seed << " density " << density;
    }
  }
}

TEST(ReachabilityCallersTest, WorldRasterReachableCellsAsBefore) {
  int nonempty = 0;
  int corner_cut_matters = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    world::WorldGeneratorConfig config;
    config.seed = seed;
    // Small but valid: rooms of at least 3.14 m (after jitter) take a 1.2 m doorway.
    config.width_m = 10.0;
    config.height_m = 9.0;
    config.rooms_x = 2;
    config.rooms_y = 2;
    config.clutter_polygons = 4;
    config.clutter_clearance_m = 0.3;
    const world::World w = world::GenerateWorld(config);
    for (const double resolution : {0.1, 0.15}) {
      const GridInfo g = world::WorldGridInfo(w, resolution, 0.5);
      for (const double radius : {0.0, 0.1, 0.25, 0.45, 5.0}) {
        const auto expected = ReferenceReachableFreeCells(w, g, radius);
        ASSERT_EQ(world::ReachableFreeCells(w, g, radius), expected)
            << "seed " << seed << " resolution " << resolution << " radius " << radius;
        nonempty += std::count(expected.begin(), expected.end(), 1) > 0 ? 1 : 0;
        corner_cut_matters += expected != FourConnectedClearCells(w, g, radius) ? 1 : 0;
      }
      world::World outside = w;
      outside.start = Vec2(-100.0, 0.0);
      EXPECT_EQ(world::ReachableFreeCells(outside, g, 0.1),
                ReferenceReachableFreeCells(outside, g, 0.1));
    }
  }
  EXPECT_GT(nonempty, 16);
  // The worlds tell the 8-connected fill from the planners' one, so a caller that lost the
  // kEight variant would fail above.
  EXPECT_GT(corner_cut_matters, 0);
}

TEST(ReachabilityCallersTest, ExplorationRunOrderAsBefore) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const double density : {0.15, 0.35, 0.5}) {
      const PlanningGrid grid = testing::RandomGrid(45, 31, density, seed);
      for (const Cell& start : {Cell(22, 15), Cell(0, 0), Cell(44, 30), Cell(3, 29)}) {
        std::vector<RunReport> order;
        std::vector<std::uint8_t> reachable;
        FloodReachable(grid, start, &reachable, [&](int y, int x0, int x1) {
          order.emplace_back(y, x0, x1);
          return true;
        });
        ASSERT_EQ(order, ReferenceRunOrder(grid, start))
            << "seed " << seed << " density " << density << " start " << start.transpose();
      }
    }
  }
}

}  // namespace
}  // namespace entropy_explorer::planning
