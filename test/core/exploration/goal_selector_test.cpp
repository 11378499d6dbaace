#include "entropy_explorer/core/exploration/goal_selector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/exploration/goal_selector_factory.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

planning::PlanningGrid GridFromRows(const std::vector<std::string>& rows) {
  planning::PlanningGrid grid;
  grid.info.width = static_cast<int>(rows.front().size());
  grid.info.height = static_cast<int>(rows.size());
  grid.info.resolution_m = 1.0;
  for (const std::string& row : rows) {
    for (char ch : row) grid.blocked.push_back(ch == '#' ? 1 : 0);
  }
  return grid;
}

TEST(GoalSelectorStringsTest, SnakeCaseForResults) {
  EXPECT_STREQ(ToString(StopReason::kNone), "");
  EXPECT_STREQ(ToString(StopReason::kNoCandidates), "no_candidates");
  EXPECT_STREQ(ToString(StopReason::kCoverageReached), "coverage_reached");
  EXPECT_STREQ(ToString(StopReason::kTimeLimit), "time_limit");
  EXPECT_STREQ(ToString(StopReason::kStoppedByUser), "stopped_by_user");
  EXPECT_STREQ(ToString(SelectionStatus::kOk), "ok");
  EXPECT_STREQ(ToString(SelectionStatus::kNoCandidates), "no_candidates");
  EXPECT_STREQ(ToString(SelectionStatus::kNoReachableCandidate), "no_reachable_candidate");
  EXPECT_STREQ(ToString(SelectionStatus::kRobotOutsideMap), "robot_outside_map");
  EXPECT_STREQ(ToString(SelectionStatus::kRobotBlocked), "robot_blocked");
}

TEST(GoalSelectorFactoryTest, ParsesAndMakes) {
  EXPECT_EQ(ParseGoalSelectorType("entropy"), GoalSelectorType::kEntropy);
  EXPECT_EQ(ParseGoalSelectorType("frontier"), GoalSelectorType::kFrontier);
  EXPECT_FALSE(ParseGoalSelectorType("Entropy").has_value());
  EXPECT_FALSE(ParseGoalSelectorType("").has_value());
  for (GoalSelectorType type : {GoalSelectorType::kEntropy, GoalSelectorType::kFrontier}) {
    EXPECT_EQ(ParseGoalSelectorType(ToString(type)), type);
    const std::unique_ptr<GoalSelector> selector = MakeGoalSelector(type);
    ASSERT_TRUE(selector);
    EXPECT_STREQ(selector->name(), ToString(type));
    EXPECT_EQ(selector->cycle(), 0);
  }
  EntropyGoalSelectorConfig bad_entropy;
  bad_entropy.w_visit = 2.0;
  FrontierSelectorConfig bad_frontier;
  bad_frontier.min_cluster_size = 0;
  EXPECT_THROW(MakeGoalSelector(GoalSelectorType::kEntropy, bad_entropy), std::invalid_argument);
  EXPECT_NO_THROW(MakeGoalSelector(GoalSelectorType::kEntropy, {}, bad_frontier));
  EXPECT_THROW(MakeGoalSelector(GoalSelectorType::kFrontier, {}, bad_frontier),
               std::invalid_argument);
}

TEST(ReachableCellsTest, NoCornerCutting) {
  const planning::PlanningGrid grid = GridFromRows({".#.",  //
                                                    "#..",  //
                                                    "..#"});
  std::vector<std::uint8_t> reachable;
  ReachableCells(grid, Cell(0, 0), &reachable);
  EXPECT_EQ(reachable, std::vector<std::uint8_t>({1, 0, 0, 0, 0, 0, 0, 0, 0}));
  ReachableCells(grid, Cell(1, 1), &reachable);
  EXPECT_EQ(reachable, std::vector<std::uint8_t>({0, 0, 1, 0, 1, 1, 1, 1, 0}));
  ReachableCells(grid, Cell(1, 0), &reachable);  // blocked start
  EXPECT_EQ(reachable, std::vector<std::uint8_t>(9, 0));
  ReachableCells(grid, Cell(5, 0), &reachable);  // outside
  EXPECT_EQ(reachable, std::vector<std::uint8_t>(9, 0));
}

TEST(ReachableCellsTest, AgreesWithAStarOnRandomGrids) {
  planning::AStarConfig config;
  config.smooth = false;
  planning::AStarPlanner planner(config);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    std::mt19937_64 rng(DeriveSeed(seed, "reachable_test"));
    planning::PlanningGrid grid;
    grid.info.width = 24;
    grid.info.height = 19;
    for (int i = 0; i < grid.info.NumCells(); ++i) {
      grid.blocked.push_back(NormalSampler::Uniform(rng) < 0.35 ? 1 : 0);
    }
    const Cell start(3, 4);
    grid.blocked[grid.info.Index(start)] = 0;
    std::vector<std::uint8_t> reachable;
    ReachableCells(grid, start, &reachable);
    int count = 0;
    for (int i = 0; i < grid.info.NumCells(); ++i) {
      const Cell c = grid.info.CellOfIndex(i);
      const bool ok = planner.Plan(grid, start, c).ok();
      ASSERT_EQ(reachable[i] != 0, ok) << "seed " << seed << " cell " << c.transpose();
      count += ok ? 1 : 0;
    }
    EXPECT_GT(count, 1);
  }
}

// The cache equals a fresh PlanningGridFromMap after every change: interior and edge boxes,
// a wall appearing and disappearing, no change (nothing rebuilt), an unknown penalty, a new
// config and a new GridInfo (full builds).
// Run with the hard inflation alone and with a soft band beyond it.
void CheckCacheEqualsAFreshBuild(const planning::InflationConfig& base) {
  mapping::OccupancyGrid map = testing::UnknownMap(53, 41);
  testing::FillBox(&map, 3, 3, 45, 35, testing::kFree);
  std::mt19937_64 rng(DeriveSeed(2, "planning_grid_cache_test"));
  planning::InflationConfig inflation = base;
  PlanningGridCache cache;
  auto check = [&](const std::string& what) {
    const planning::PlanningGrid& cached = cache.Update(map, inflation);
    const planning::PlanningGrid fresh = PlanningGridFromMap(map, inflation);
    EXPECT_TRUE(cached.info == fresh.info) << what;
    EXPECT_EQ(cached.blocked, fresh.blocked) << what;
    EXPECT_EQ(cached.extra_cost, fresh.extra_cost) << what;
    EXPECT_EQ(cached.soft, fresh.soft) << what;
    EXPECT_EQ(cached.soft.empty(), !inflation.HasSoftBand()) << what;
  };
  check("first");
  EXPECT_EQ(cache.last_rebuilt_rows(), 41);
  cache.Update(map, inflation);
  EXPECT_EQ(cache.last_rebuilt_rows(), 0);
  const int boxes[][4] = {{20, 15, 30, 22}, {0, 0, 52, 1}, {0, 38, 10, 40}, {50, 5, 52, 30}};
  for (int round = 0; round < 2; ++round) {
    for (const auto& b : boxes) {
      for (int y = b[1]; y <= b[3]; ++y) {
        for (int x = b[0]; x <= b[2]; ++x) {
          // Continuous values: every row of the box changes (40 % become obstacles, L > 0).
          map.SetLogOdds(Cell(x, y), static_cast<float>(NormalSampler::Uniform(rng) * 10.0 - 6.0));
        }
      }
      check("box " + std::to_string(b[0]) + "," + std::to_string(b[1]));
      // The changed rows grown by the outer radius in cells, rounded up (0.3 m / 0.1 m
      // computes to just above 3 in doubles: 4 rows).
      const int reach =
          static_cast<int>(std::ceil(inflation.OuterRadiusM() / map.info().resolution_m));
      EXPECT_EQ(cache.last_rebuilt_rows(),
                std::min(40, b[3] + reach) - std::max(0, b[1] - reach) + 1);
    }
    testing::FillBox(&map, 10, 10, 40, 10, testing::kOccupied);  // a wall
    check("wall");
    testing::FillBox(&map, 10, 10, 40, 10, testing::kFree);  // gone again
    check("wall removed");
    inflation.unknown_penalty = 0.5 + round;  // another config each round, with extra costs
    check("penalty");
    EXPECT_EQ(cache.last_rebuilt_rows(), 41);
  }
  // Two copies that diverge, in turns: the row stamps tell the shared rows from the changed
  // ones in both directions.
  inflation = base;
  check("base inflation");
  const mapping::OccupancyGrid original = map;
  testing::FillBox(&map, 5, 30, 9, 31, testing::kOccupied);
  mapping::OccupancyGrid changed = map;
  map = original;
  testing::FillBox(&map, 40, 3, 44, 4, testing::kOccupied);
  for (int turn = 0; turn < 4; ++turn) {
    if (turn % 2 == 0) std::swap(map, changed);
    check("turn " + std::to_string(turn));
    EXPECT_LT(cache.last_rebuilt_rows(), 41) << turn;
    if (turn % 2 == 0) std::swap(map, changed);
  }
  map = testing::UnknownMap(20, 30);
  check("new grid");
  EXPECT_EQ(cache.last_rebuilt_rows(), 30);
}

TEST(PlanningGridCacheTest, EqualsAFreshBuildAfterEveryChange) {
  CheckCacheEqualsAFreshBuild(planning::InflationConfig());  // 0.3 m = 3 cells at 0.1 m
}

TEST(PlanningGridCacheTest, EqualsAFreshBuildWithASoftBand) {
  planning::InflationConfig soft;  // blocked within 0.2 m, soft band to 0.4 m
  soft.margin_m = 0.1;
  soft.soft_margin_m = 0.2;
  soft.soft_cost_m = 0.5;
  CheckCacheEqualsAFreshBuild(soft);
}

TEST(PlanningGridCacheTest, BadInputsThrowAndTheNextCallRebuilds) {
  PlanningGridCache cache;
  planning::InflationConfig bad;
  bad.margin_m = -1.0;
  const mapping::OccupancyGrid map = testing::UnknownMap(10, 10);
  EXPECT_THROW(cache.Update(map, bad), std::invalid_argument);
  const planning::PlanningGrid& grid = cache.Update(map, planning::InflationConfig());
  EXPECT_EQ(cache.last_rebuilt_rows(), 10);
  EXPECT_EQ(grid.blocked, PlanningGridFromMap(map, planning::InflationConfig()).blocked);
}

TEST(NearestFreeCellTest, KnownAnswersAndTies) {
  const planning::PlanningGrid grid = GridFromRows({".....",  //
                                                    ".###.",  //
                                                    ".###.",  //
                                                    ".###.",  //
                                                    "....."});
  EXPECT_EQ(NearestFreeCell(grid, Cell(0, 0), 0)->matrix(), Cell(0, 0).matrix());
  // From (2, 1): (2, 0) is 1 away.
  EXPECT_EQ(NearestFreeCell(grid, Cell(2, 1), 1)->matrix(), Cell(2, 0).matrix());
  // From the centre (2, 2) the four cells 2 away tie: the lowest index, (2, 0), wins.
  EXPECT_EQ(NearestFreeCell(grid, Cell(2, 2), 2)->matrix(), Cell(2, 0).matrix());
  EXPECT_FALSE(NearestFreeCell(grid, Cell(2, 2), 1).has_value());
}

TEST(GoalBlacklistTest, AddExpireContainsRasterize) {
  GoalBlacklist blacklist;
  blacklist.Add(Vec2(1.0, 1.0), 0, 2);
  blacklist.Add(Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0), 0, 2);
  EXPECT_EQ(blacklist.size(), 1);
  EXPECT_TRUE(blacklist.Contains(Vec2(1.25, 1.0), 0.3));
  EXPECT_FALSE(blacklist.Contains(Vec2(1.35, 1.0), 0.3));
  GridInfo info;
  info.width = 20;
  info.height = 20;
  info.resolution_m = 0.1;
  std::vector<std::uint8_t> mask(400, 0);
  blacklist.Rasterize(info, 0.15, &mask);
  // Centres within 0.15 m of (1.0, 1.0): the four cells around the corner at (1.0, 1.0)
  // (0.071 m) and the eight next ones at 0.158 m are out.
  int marked = 0;
  for (std::uint8_t m : mask) marked += m;
  EXPECT_EQ(marked, 4);
  EXPECT_EQ(mask[info.Index(Cell(9, 9))], 1);
  EXPECT_EQ(mask[info.Index(Cell(10, 10))], 1);
  blacklist.Expire(1);
  EXPECT_EQ(blacklist.size(), 1);
  blacklist.Expire(2);
  EXPECT_EQ(blacklist.size(), 0);
  // An entry far outside the grid rasterizes to nothing (and does not hang).
  blacklist.Add(Vec2(1e300, -1e300), 0, 5);
  std::vector<std::uint8_t> empty(400, 0);
  blacklist.Rasterize(info, 0.5, &empty);
  EXPECT_EQ(empty, std::vector<std::uint8_t>(400, 0));
}

TEST(GoalBlacklistTest, ExpiresWhereTheMapChanged) {
  mapping::OccupancyGrid map = testing::UnknownMap(40, 40);
  testing::FillBox(&map, 0, 0, 39, 39, testing::kFree);
  GoalBlacklist blacklist;
  const Vec2 goal(2.05, 2.05);  // cell (20, 20)
  blacklist.Add(goal, 0, 1000, map, 1.0);
  blacklist.Add(Vec2(0.55, 0.55), 0, 1000);  // recorded by the first ExpireChanged
  EXPECT_EQ(blacklist.ExpireChanged(map, 1.0, 20), 0);
  EXPECT_EQ(blacklist.size(), 2);
  // 18 cells within 1 m change, and one farther out: not yet.
  testing::FillBox(&map, 21, 20, 29, 21, testing::kOccupied);
  map.SetLogOdds(Cell(35, 35), testing::kOccupied);
  EXPECT_EQ(blacklist.ExpireChanged(map, 1.0, 20), 0);
  // A change of value within a state (free stays free) is no change.
  testing::FillBox(&map, 15, 15, 18, 18, -2.0f);
  EXPECT_EQ(blacklist.ExpireChanged(map, 1.0, 20), 0);
  // The 19th and 20th (unknown counts as a state too).
  map.SetLogOdds(Cell(20, 22), 0.0f);
  map.SetLogOdds(Cell(20, 23), 0.0f);
  EXPECT_EQ(blacklist.ExpireChanged(map, 1.0, 20), 1);
  EXPECT_EQ(blacklist.size(), 1);
  EXPECT_FALSE(blacklist.Contains(goal, 0.1));
  EXPECT_TRUE(blacklist.Contains(Vec2(0.55, 0.55), 0.1));
  // The grid grows (new cells unknown, as outside counted): no change for the remaining entry.
  mapping::OccupancyGrid grown = map;
  ASSERT_TRUE(grown.GrowToContain(Vec2(-3.0, -3.0), Vec2(1.0, 1.0)));
  EXPECT_EQ(blacklist.ExpireChanged(grown, 1.0, 1), 0);
  EXPECT_EQ(blacklist.size(), 1);
}

TEST(NearestReachableCellTest, KnownAnswers) {
  GridInfo info;
  info.width = 5;
  info.height = 5;
  info.resolution_m = 1.0;
  std::vector<std::uint8_t> reachable(25, 0);
  reachable[info.Index(Cell(4, 2))] = 1;
  reachable[info.Index(Cell(2, 4))] = 1;
  // Both two away from (2, 2): the lower index wins.
  EXPECT_EQ(NearestReachableCell(info, reachable, Cell(2, 2), 2)->matrix(), Cell(4, 2).matrix());
  EXPECT_FALSE(NearestReachableCell(info, reachable, Cell(2, 2), 1).has_value());
  EXPECT_EQ(NearestReachableCell(info, reachable, Cell(3, 4), 1)->matrix(), Cell(2, 4).matrix());
  EXPECT_FALSE(NearestReachableCell(info, {}, Cell(2, 2), 5).has_value());  // wrong size
}

TEST(CellsAroundTest, ClipsAndRejects) {
  GridInfo info;
  info.width = 10;
  info.height = 8;
  info.resolution_m = 0.5;
  const CellRange all = CellsAround(info, Vec2(2.0, 2.0), 100.0);
  EXPECT_EQ(all.x0, 0);
  EXPECT_EQ(all.y0, 0);
  EXPECT_EQ(all.x1, 9);
  EXPECT_EQ(all.y1, 7);
  const CellRange one = CellsAround(info, Vec2(1.25, 1.25), 0.0);  // cell (2, 2), plus one
  EXPECT_EQ(one.x0, 1);
  EXPECT_EQ(one.x1, 4);
  EXPECT_GT(CellsAround(info, Vec2(-10.0, 2.0), 1.0).x0,
            CellsAround(info, Vec2(-10.0, 2.0), 1.0).x1);
  const CellRange nan = CellsAround(info, Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0), 1.0);
  EXPECT_GT(nan.x0, nan.x1);
  const CellRange huge = CellsAround(info, Vec2(1e300, 1.0), 1.0);
  EXPECT_GT(huge.x0, huge.x1);
}

TEST(PlanningGridFromMapTest, InflatesOccupiedAndKeepsUnknownFree) {
  mapping::OccupancyGrid map = testing::UnknownMap(20, 10);
  testing::FillBox(&map, 0, 0, 9, 9, testing::kFree);
  map.SetLogOdds(Cell(5, 5), testing::kOccupied);
  planning::InflationConfig inflation;  // 0.1 + 0.2 m
  const planning::PlanningGrid grid = PlanningGridFromMap(map, inflation);
  EXPECT_TRUE(grid.IsBlocked(Cell(5, 5)));
  EXPECT_TRUE(grid.IsBlocked(Cell(8, 5)));    // 0.3 m: inside (the rim counts)
  EXPECT_FALSE(grid.IsBlocked(Cell(9, 5)));   // 0.4 m
  EXPECT_FALSE(grid.IsBlocked(Cell(15, 5)));  // unknown
  EXPECT_EQ(grid.info, map.info());
}

}  // namespace
}  // namespace entropy_explorer::exploration
