#include "entropy_explorer/core/planning/rrt_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/path_smoothing.h"
#include "test_grids.h"

namespace entropy_explorer::planning {
namespace {

using testing::DenselyFree;
using testing::GridFromRows;
using testing::RandomGrid;

// A 10 m x 6 m room at 0.1 m with a wall across the middle and a 1 m door near the top.
PlanningGrid Room(bool with_door) {
  PlanningGrid grid;
  grid.info.width = 100;
  grid.info.height = 60;
  grid.info.resolution_m = 0.1;
  grid.info.origin = Vec2(-5.0, -3.0);
  grid.blocked.assign(grid.info.NumCells(), 0);
  for (int y = 0; y < 60; ++y) {
    for (int x = 48; x < 52; ++x) {
      if (!(with_door && y >= 45 && y < 55)) grid.blocked[grid.info.Index(Cell(x, y))] = 1;
    }
  }
  return grid;
}

TEST(RrtPlannerTest, FindsAPathThroughTheDoor) {
  const PlanningGrid grid = Room(true);
  RrtPlanner planner;
  const Vec2 start(-4.0, -2.5);
  const Vec2 goal(4.0, -2.5);
  const PlanResult r = planner.PlanWorld(grid, start, goal);
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status);
  EXPECT_TRUE(r.path_m.front().isApprox(start));
  EXPECT_TRUE(r.path_m.back().isApprox(goal));
  EXPECT_GT(r.expansions, 0);
  EXPECT_LE(r.expansions, 5000);
  // Tree edges are at most one step long.
  for (std::size_t i = 1; i < r.cells.size(); ++i) {
    EXPECT_LE((r.cells[i] - r.cells[i - 1]).abs().maxCoeff(), 6);
  }
  // The path must go through the door: every route passes y >= 1.5 m at the wall.
  bool through_door = false;
  for (const Vec2& p : r.path_m) through_door = through_door || p.y() > 1.0;
  EXPECT_TRUE(through_door);
  // Shortcuts are checked by supercover, tree edges by interpolation every res/2: both hold at
  // res/2 sampling, and the straight-line bound holds.
  EXPECT_TRUE(DenselyFree(grid, r.path_m, 0.05));
  EXPECT_LE(r.length_m, r.raw_length_m + 1e-9);
  EXPECT_GE(r.length_m, (goal - start).norm());
  // The shortest 8-connected path is a lower bound up to the 8-connected detour factor
  // (at most 1 / cos(22.5 deg) = 1.0824 longer than the Euclidean shortest path).
  const PlanResult astar = AStarPlanner().PlanWorld(grid, start, goal);
  ASSERT_TRUE(astar.ok());
  EXPECT_GE(r.length_m, astar.raw_length_m / 1.0824 - 0.2);
}

TEST(RrtPlannerTest, ReachableGoalsOnRandomGridsAreFound) {
  int found = 0;
  int tried = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const PlanningGrid grid = RandomGrid(40, 40, 0.15, seed, 0.25);
    RrtConfig config;
    config.seed = seed;
    RrtPlanner planner(config);
    AStarPlanner astar;
    std::mt19937_64 rng(DeriveSeed(seed, "queries"));
    for (int q = 0; q < 10; ++q) {
      const Cell a(static_cast<int>(rng() % 40), static_cast<int>(rng() % 40));
      const Cell b(static_cast<int>(rng() % 40), static_cast<int>(rng() % 40));
      const PlanResult reference = astar.Plan(grid, a, b);
      const PlanResult r = planner.Plan(grid, a, b);
      if (reference.status == PlanStatus::kNoPath) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath);
        EXPECT_EQ(r.expansions, 0);
        continue;
      }
      if (!reference.ok()) {
        EXPECT_EQ(r.status, reference.status);  // blocked endpoints: same typed failure
        continue;
      }
      ++tried;
      if (r.status == PlanStatus::kIterationLimit) continue;
      ASSERT_EQ(r.status, PlanStatus::kOk);
      ++found;
      EXPECT_TRUE(DenselyFree(grid, r.path_m, 0.125)) << "seed " << seed << " q " << q;
      EXPECT_TRUE((grid.info.WorldToCell(r.path_m.back()) == b).all());
    }
  }
  ASSERT_GT(tried, 15);
  // RRT is probabilistic, but on open 15 % random grids with 5000 samples it should almost
  // never fail; allow one failure in ten.
  EXPECT_GE(found, tried - tried / 10);
}

TEST(RrtPlannerTest, NoPathAndIterationLimit) {
  const PlanningGrid closed = Room(false);
  RrtPlanner planner;
  const PlanResult r = planner.PlanWorld(closed, Vec2(-4.0, 0.0), Vec2(4.0, 0.0));
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_TRUE(r.path_m.empty());
  // Reachable, but 3 samples cannot cross 8 m with 0.5 m steps.
  RrtConfig config;
  config.max_iterations = 3;
  RrtPlanner limited(config);
  const PlanResult l = limited.PlanWorld(Room(true), Vec2(-4.0, -2.5), Vec2(4.0, -2.5));
  EXPECT_EQ(l.status, PlanStatus::kIterationLimit);
  EXPECT_EQ(l.expansions, 3);
  EXPECT_TRUE(l.path_m.empty());
}

TEST(RrtPlannerTest, EndpointFailuresAndTrivialPlans) {
  const PlanningGrid grid = GridFromRows({"....", ".#..", "...."}, 0.5);
  RrtPlanner planner;
  EXPECT_EQ(planner.Plan(grid, Cell(1, 1), Cell(3, 2)).status, PlanStatus::kStartBlocked);
  EXPECT_EQ(planner.Plan(grid, Cell(0, 0), Cell(1, 1)).status, PlanStatus::kGoalBlocked);
  EXPECT_EQ(planner.Plan(grid, Cell(0, 5), Cell(1, 1)).status, PlanStatus::kStartOutside);
  EXPECT_EQ(planner.PlanWorld(grid, Vec2(0.1, 0.1), Vec2(2.1, 0.1)).status,
            PlanStatus::kGoalOutside);
  EXPECT_EQ(planner.PlanWorld(grid, Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0),
                              Vec2(0.1, 0.1)).status,
            PlanStatus::kStartOutside);
  const PlanResult near = planner.PlanWorld(grid, Vec2(0.1, 0.1), Vec2(0.4, 0.2));
  ASSERT_TRUE(near.ok());
  EXPECT_EQ(near.path_m.size(), 2u);  // within one step and free: joined directly
  EXPECT_EQ(near.expansions, 0);
}

TEST(RrtPlannerTest, SameSeedSamePath) {
  const PlanningGrid grid = Room(true);
  RrtConfig config;
  config.seed = 42;
  const PlanResult a = RrtPlanner(config).PlanWorld(grid, Vec2(-4, -2), Vec2(4, -2));
  const PlanResult b = RrtPlanner(config).PlanWorld(grid, Vec2(-4, -2), Vec2(4, -2));
  config.seed = 43;
  const PlanResult c = RrtPlanner(config).PlanWorld(grid, Vec2(-4, -2), Vec2(4, -2));
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a.path_m.size(), b.path_m.size());
  for (std::size_t i = 0; i < a.path_m.size(); ++i) EXPECT_EQ(a.path_m[i], b.path_m[i]);
  EXPECT_NE(a.raw_length_m, c.raw_length_m);
}

TEST(RrtPlannerTest, BadConfigListsEveryField) {
  RrtConfig config;
  config.goal_bias = 1.5;
  config.step_m = 0.0;
  config.max_iterations = -1;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("goal_bias = 1.5"), std::string::npos);
  EXPECT_NE(errors[1].find("step_m = 0"), std::string::npos);
  EXPECT_NE(errors[2].find("max_iterations = -1"), std::string::npos);
  EXPECT_THROW(RrtPlanner{config}, std::invalid_argument);
  EXPECT_TRUE(RrtConfig().Validate().empty());
  PlanningGrid grid = GridFromRows({"..", ".."});
  grid.blocked.resize(3);
  EXPECT_THROW(RrtPlanner().PlanWorld(grid, Vec2(0.5, 0.5), Vec2(1.5, 0.5)),
               std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::planning
