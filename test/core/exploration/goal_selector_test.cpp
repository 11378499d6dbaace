#include "entropy_explorer/core/exploration/goal_selector.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/exploration/goal_selector_factory.h"
#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/reachability.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

using testing::GridFromRows;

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

}  // namespace
}  // namespace entropy_explorer::exploration
