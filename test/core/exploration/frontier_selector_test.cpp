#include "entropy_explorer/core/exploration/frontier_selector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/exploration/planning_grid_cache.h"
#include "entropy_explorer/core/planning/reachability.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

using testing::FillBox;
using testing::kFree;
using testing::kOccupied;
using testing::MapFromRows;
using testing::ThinPlanning;
using testing::UnknownMap;


// 10 m x 4 m: unknown for x < 1 m and x >= 8 m. The known room between has walls on all sides
// with gaps into the unknown: a 4-cell gap C in the left wall (rows 18..21), and two 8-cell
// gaps in the right wall, A (rows 5..12) and B (rows 28..35).
mapping::OccupancyGrid TwoGaps() {
  mapping::OccupancyGrid map = UnknownMap(100, 40);
  FillBox(&map, 10, 0, 79, 39, kOccupied);
  FillBox(&map, 11, 1, 78, 38, kFree);
  FillBox(&map, 10, 18, 10, 21, kFree);
  FillBox(&map, 79, 5, 79, 12, kFree);
  FillBox(&map, 79, 28, 79, 35, kFree);
  return map;
}

TEST(FrontierMaskTest, KnownAnswer) {
  const mapping::OccupancyGrid map = MapFromRows({"??...",  //
                                                  ".....",  //
                                                  "...#.",  //
                                                  "....?"});
  std::vector<std::uint8_t> mask;
  FrontierMask(map, &mask);
  const std::vector<std::uint8_t> expected = {0, 0, 1, 0, 0,  //
                                              1, 1, 1, 0, 0,  //
                                              0, 0, 0, 0, 1,  //
                                              0, 0, 0, 1, 0};
  EXPECT_EQ(mask, expected);

  FrontierSelectorConfig config;
  config.min_cluster_size = 1;
  config.min_distance_m = 0.0;
  FrontierSelector selector(config);
  selector.Select(map, ThinPlanning(map), Vec2(0.25, 0.25), {});
  ASSERT_EQ(selector.clusters().size(), 2u);
  EXPECT_EQ(selector.clusters()[0].size, 4);  // seeded at (2,0); (4,2)-(3,3) touch diagonally
  EXPECT_EQ(selector.clusters()[1].size, 2);
  EXPECT_EQ(selector.frontier_mask(), expected);
}

// Random maps of unknown, free and occupied cells: FrontierMask against the definition cell by
// cell, and CountReachableFrontierCells against min(limit, frontier cells in ReachableCells).
TEST(FrontierMaskTest, RandomMapsAgreeWithTheDefinitionAndTheCountedFill) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 rng(DeriveSeed(seed, "frontier_count_test"));
    mapping::OccupancyGrid map = UnknownMap(37, 23);
    const GridInfo& info = map.info();
    for (int i = 0; i < info.NumCells(); ++i) {
      const double u = NormalSampler::Uniform(rng);
      if (u < 0.7) map.SetLogOdds(info.CellOfIndex(i), u < 0.15 ? kOccupied : kFree);
    }
    std::vector<std::uint8_t> mask;
    FrontierMask(map, &mask);
    for (int i = 0; i < info.NumCells(); ++i) {
      const Cell c = info.CellOfIndex(i);
      bool near_unknown = false;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n(c.x() + dx, c.y() + dy);
          near_unknown |= info.Contains(n) && map.LogOdds(n) == 0.0f;
        }
      }
      ASSERT_EQ(mask[i] != 0, map.LogOdds(c) < 0.0f && near_unknown) << "seed " << seed << " " << i;
    }
    planning::InflationConfig inflation;
    inflation.robot_radius_m = 0.0;
    inflation.margin_m = 0.0;
    const planning::PlanningGrid grid = PlanningGridFromMap(map, inflation);
    for (int start_index = 0; start_index < info.NumCells(); start_index += 7) {
      const Cell start = info.CellOfIndex(start_index);
      std::vector<std::uint8_t> reachable;
      ReachableCells(grid, start, &reachable);
      int all = 0;
      for (int i = 0; i < info.NumCells(); ++i) all += reachable[i] && mask[i];
      std::vector<std::uint8_t> scratch;
      for (int limit : {1, 5, 1000000}) {
        ASSERT_EQ(CountReachableFrontierCells(map, grid, start, limit, &scratch),
                  std::min(all, limit))
            << "seed " << seed << " start " << start.transpose() << " limit " << limit;
      }
    }
  }
}

TEST(FrontierMaskTest, CountWithAMismatchedPlanningGridIsAnError) {
  const mapping::OccupancyGrid map = UnknownMap(10, 10);
  const planning::PlanningGrid grid = ThinPlanning(UnknownMap(11, 10));
  std::vector<std::uint8_t> scratch;
  EXPECT_THROW(CountReachableFrontierCells(map, grid, Cell(1, 1), 5, &scratch),
               std::invalid_argument);
}

TEST(FrontierSelectorTest, PicksTheNearestClusterAndSnapsToItsCentre) {
  const mapping::OccupancyGrid map = TwoGaps();
  const planning::PlanningGrid planning_grid = ThinPlanning(map);
  FrontierSelector selector;
  const SelectionResult low = selector.Select(map, planning_grid, Vec2(6.0, 1.0), {});
  ASSERT_TRUE(low.ok()) << ToString(low.status);
  // Gap A: cells (79, 5..12), centroid row 8.5; rows 8 and 9 tie, the lower index wins.
  EXPECT_EQ(low.goal_cell.matrix(), Cell(79, 8).matrix());
  EXPECT_EQ(low.cluster_size, 8);
  EXPECT_EQ(selector.frontier_mask()[map.info().Index(low.goal_cell)], 1);
  EXPECT_NEAR(low.terms.distance_m, low.plan.raw_length_m, 1e-12);
  EXPECT_EQ(low.terms.score, -low.terms.distance_m);
  EXPECT_EQ(selector.clusters().size(), 2u);  // the 4-cell gap C is below min_cluster_size

  const SelectionResult high = selector.Select(map, planning_grid, Vec2(6.0, 3.2), {});
  ASSERT_TRUE(high.ok());
  EXPECT_EQ(high.goal_cell.matrix(), Cell(79, 31).matrix());
}

TEST(FrontierSelectorTest, IgnoresClustersBelowTheMinimumSize) {
  const mapping::OccupancyGrid map = TwoGaps();
  const planning::PlanningGrid planning_grid = ThinPlanning(map);
  const Vec2 robot(1.6, 1.5);  // next to the small gap C
  FrontierSelector selector;   // min_cluster_size 5
  const SelectionResult r = selector.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.goal_cell.x(), 79);
  FrontierSelectorConfig config;
  config.min_cluster_size = 4;
  FrontierSelector small(config);
  const SelectionResult s = small.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.goal_cell.x(), 10);
  EXPECT_EQ(s.cluster_size, 4);
}

// 6 m x 4 m known room; an internal wall at x = 2 m from the bottom up to y = 3.5 m. Unknown
// blob X just right of the wall near the bottom (straight-line near, path far: over the wall's
// end); unknown blob Y left of the wall, farther in a straight line but with a short path.
mapping::OccupancyGrid WallWithBlobs() {
  mapping::OccupancyGrid map = UnknownMap(60, 40);
  FillBox(&map, 0, 0, 59, 39, kOccupied);
  FillBox(&map, 1, 1, 58, 38, kFree);
  FillBox(&map, 20, 0, 20, 34, kOccupied);
  FillBox(&map, 23, 1, 27, 5, 0.0f);  // X
  FillBox(&map, 5, 20, 9, 24, 0.0f);  // Y
  return map;
}

TEST(FrontierSelectorTest, NearestByPathLengthNotStraightLine) {
  const mapping::OccupancyGrid map = WallWithBlobs();
  const planning::PlanningGrid planning_grid = ThinPlanning(map);
  FrontierSelector selector;
  const Vec2 robot(1.5, 0.5);
  const SelectionResult r = selector.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(r.ok());
  EXPECT_LT(r.goal.x(), 2.0) << r.goal.transpose();  // Y
  EXPECT_GT(r.goal.y(), 1.8);
  EXPECT_EQ(r.plans_tried, 2);  // X first (smaller bound), then Y, then the bound stops it
  EXPECT_LT(r.terms.distance_m, 3.0);
}

TEST(FrontierSelectorTest, EnclosedClusterIsSkippedOrBlacklisted) {
  mapping::OccupancyGrid map = WallWithBlobs();
  // A closed box (walls x in [0.6, 1.6], y in [0.6, 1.6]) with a free ring inside around an
  // unknown centre: its frontier is right next to the robot, and unreachable.
  FillBox(&map, 6, 6, 16, 16, kOccupied);
  FillBox(&map, 7, 7, 15, 15, kFree);
  FillBox(&map, 9, 9, 13, 13, 0.0f);
  const planning::PlanningGrid planning_grid = ThinPlanning(map);
  const Vec2 robot(0.4, 0.4);  // the box goal is the nearest in a straight line
  FrontierSelector selector;
  const SelectionResult r = selector.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.blacklisted, 0);
  EXPECT_FALSE(r.goal.x() > 0.6 && r.goal.x() < 1.6 && r.goal.y() > 0.6 && r.goal.y() < 1.6);

  FrontierSelectorConfig config;
  config.search.reachability_prefilter = false;
  FrontierSelector report(config);
  const SelectionResult b = report.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b.blacklisted, 1);
  EXPECT_EQ(b.goal_cell.matrix(), r.goal_cell.matrix());
}

TEST(FrontierSelectorTest, NoFrontierMeansNoCandidates) {
  mapping::OccupancyGrid map = UnknownMap(40, 30);
  FillBox(&map, 0, 0, 39, 29, kOccupied);
  FillBox(&map, 1, 1, 38, 28, kFree);
  FrontierSelector selector;
  const SelectionResult r = selector.Select(map, ThinPlanning(map), Vec2(2.0, 1.5), {});
  EXPECT_EQ(r.status, SelectionStatus::kNoCandidates);
  EXPECT_EQ(r.stop_reason, StopReason::kNoCandidates);
  // Unknown outside the grid is not a frontier: a fully known grid edge is closed.
  mapping::OccupancyGrid open = UnknownMap(40, 30);
  FillBox(&open, 0, 0, 39, 29, kFree);
  EXPECT_EQ(selector.Select(open, ThinPlanning(open), Vec2(2.0, 1.5), {}).status,
            SelectionStatus::kNoCandidates);
}

TEST(FrontierSelectorTest, RobotOutsideAndBadInputs) {
  const mapping::OccupancyGrid map = TwoGaps();
  FrontierSelector selector;
  EXPECT_EQ(selector.Select(map, ThinPlanning(map), Vec2(-5.0, 1.0), {}).status,
            SelectionStatus::kRobotOutsideMap);
  EXPECT_THROW(selector.Select(map, ThinPlanning(WallWithBlobs()), Vec2(6.0, 1.0), {}),
               std::invalid_argument);
}

TEST(FrontierSelectorTest, BadConfigsAreNamed) {
  FrontierSelectorConfig config;
  EXPECT_TRUE(config.Validate().empty());
  config.min_cluster_size = 0;
  config.min_distance_m = -1.0;
  config.search.max_plans_per_cycle = 0;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].rfind("min_cluster_size = 0", 0), 0u) << errors[0];
  EXPECT_EQ(errors[1].rfind("min_distance_m = -1", 0), 0u) << errors[1];
  EXPECT_EQ(errors[2].rfind("search.max_plans_per_cycle = 0", 0), 0u) << errors[2];
  EXPECT_THROW(FrontierSelector{config}, std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::exploration
