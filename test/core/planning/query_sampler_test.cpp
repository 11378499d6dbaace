#include "entropy_explorer/core/planning/query_sampler.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "entropy_explorer/core/planning/rrt_planner.h"
#include "test_grids.h"

namespace entropy_explorer::planning {
namespace {

bool Same(const Cell& a, const Cell& b) { return (a == b).all(); }

std::vector<std::uint8_t> AllCells(const PlanningGrid& grid) {
  return std::vector<std::uint8_t>(static_cast<size_t>(grid.info.NumCells()), 1);
}

TEST(QuerySampler, ComponentsDoNotJoinThroughACorner) {
  // The two free cells touch only diagonally across blocked corners: no corner cutting.
  const PlanningGrid grid = testing::GridFromRows({".#", "#."});
  const std::vector<int> label = LabelFreeComponents(grid);
  EXPECT_EQ(label, (std::vector<int>{0, -1, -1, 1}));
}

TEST(QuerySampler, EveryPairIsReachableFreeAndFarEnough) {
  const PlanningGrid grid = testing::RandomGrid(40, 30, 0.3, 5, 0.1);
  QuerySamplerConfig config;
  config.count = 200;
  config.min_distance_m = 0.8;
  const auto queries = SampleReachableQueries(grid, AllCells(grid), config, 1);
  ASSERT_EQ(queries.size(), 200u);
  for (const PlanningQuery& q : queries) {
    EXPECT_FALSE(grid.IsBlocked(q.start));
    EXPECT_FALSE(grid.IsBlocked(q.goal));
    EXPECT_TRUE(Reachable(grid, q.start, q.goal));  // the flood fill RRT uses
    EXPECT_GE((grid.info.CellCenter(q.start) - grid.info.CellCenter(q.goal)).norm(), 0.8 - 1e-12);
  }
}

TEST(QuerySampler, OnlyCandidateCellsAndReproducible) {
  const PlanningGrid grid = testing::GridFromRows({"......", "......", "......"});
  std::vector<std::uint8_t> candidates(18, 0);
  candidates[0] = 1;   // (0, 0)
  candidates[17] = 1;  // (5, 2)
  QuerySamplerConfig config;
  config.count = 20;
  const auto a = SampleReachableQueries(grid, candidates, config, 3);
  const auto b = SampleReachableQueries(grid, candidates, config, 3);
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), 20u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(Same(a[i].start, b[i].start));
    EXPECT_TRUE(Same(a[i].goal, b[i].goal));
    EXPECT_FALSE(Same(a[i].start, a[i].goal));  // 1 m apart at least: never the same cell
    EXPECT_TRUE(Same(a[i].start, Cell(0, 0)) || Same(a[i].start, Cell(5, 2)));
  }
}

TEST(QuerySampler, ReturnsFewerWhenNoPairExists) {
  const PlanningGrid walled = testing::GridFromRows({".#.", ".#.", ".#."});
  QuerySamplerConfig config;
  // Cells on one side are at most 2 m apart; only pairs across the wall are 2.5 m apart.
  config.min_distance_m = 2.5;
  EXPECT_TRUE(SampleReachableQueries(walled, AllCells(walled), config, 0).empty());
  const PlanningGrid blocked = testing::GridFromRows({"##", "##"});
  EXPECT_TRUE(SampleReachableQueries(blocked, AllCells(blocked), config, 0).empty());
}

TEST(QuerySampler, BadInputThrowsNamingEveryProblem) {
  const PlanningGrid grid = testing::GridFromRows({"..", ".."});
  QuerySamplerConfig bad;
  bad.count = 0;
  bad.min_distance_m = -1.0;
  bad.max_attempts = 0;
  try {
    SampleReachableQueries(grid, std::vector<std::uint8_t>(3, 1), bad, 0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("count"), std::string::npos) << m;
    EXPECT_NE(m.find("min_distance_m"), std::string::npos) << m;
    EXPECT_NE(m.find("max_attempts"), std::string::npos) << m;
    EXPECT_NE(m.find("candidates has 3 entries"), std::string::npos) << m;
  }
  QuerySamplerConfig nan_distance;
  nan_distance.min_distance_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(nan_distance.Validate().empty());
}

}  // namespace
}  // namespace entropy_explorer::planning
