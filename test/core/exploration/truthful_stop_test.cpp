// no_candidates is said only when no frontier cell is reachable anywhere in the map: a selector
// whose window is empty falls back (a wider window, then the nearest reachable frontier
// cluster), and blacklisted goals are retried once the map around them changed.
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "entropy_explorer/core/exploration/entropy_goal_selector.h"
#include "entropy_explorer/core/exploration/exploration_state.h"
#include "entropy_explorer/core/exploration/frontier_selector.h"
#include "entropy_explorer/core/exploration/goal_selector_factory.h"
#include "entropy_explorer/core/exploration/planning_grid_cache.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

using testing::FillBox;
using testing::kFree;
using testing::kOccupied;
using testing::UnknownMap;

// A 10 m x 1.6 m corridor inside a wall ring, observed for x < 7 m, unknown beyond: the only
// frontier is the column x = 6.95 m, about 6 m from the robot at (1.0, 0.8).
mapping::OccupancyGrid Corridor() {
  mapping::OccupancyGrid map = UnknownMap(100, 16);
  FillBox(&map, 0, 0, 99, 15, kOccupied);
  FillBox(&map, 1, 1, 69, 14, kFree);
  FillBox(&map, 70, 1, 98, 14, 0.0f);
  return map;
}
const Vec2 kCorridorRobot(1.0, 0.8);

EntropyGoalSelectorConfig ShortWindow(double wider_max_distance_m) {
  EntropyGoalSelectorConfig config;
  config.max_distance_m = 2.0;
  config.wider_max_distance_m = wider_max_distance_m;
  return config;
}

ExplorationStep RunUntilGoalOrStop(ExplorationState* state, const mapping::OccupancyGrid& map,
                                   const Vec2& robot) {
  ExplorationStep s;
  for (int k = 0; k < 40; ++k) {
    s = state->Step(0.5 * k, map, robot, {});
    if (s.has_goal || s.phase == ExplorationPhase::kStopped) break;
  }
  return s;
}

TEST(TruthfulStop, FrontierBeyondTheWindowIsReachedThroughTheWiderWindow) {
  EntropyGoalSelector selector(ShortWindow(8.0));
  const mapping::OccupancyGrid map = Corridor();
  const planning::PlanningGrid grid = PlanningGridFromMap(map, planning::InflationConfig());
  const SelectionResult r = selector.Select(map, grid, kCorridorRobot, {});
  ASSERT_TRUE(r.ok()) << ToString(r.status);
  EXPECT_EQ(r.source, SelectionSource::kWiderWindow);
  EXPECT_GT((r.goal - kCorridorRobot).norm(), 2.0);
  EXPECT_NEAR(r.goal.x(), 7.0, 0.35);
  // Without the wider window the selector's own answer is "nothing in my window".
  EntropyGoalSelector narrow(ShortWindow(0.0));
  EXPECT_EQ(narrow.Select(map, grid, kCorridorRobot, {}).status, SelectionStatus::kNoCandidates);
}

TEST(TruthfulStop, FrontierBeyondEveryWindowIsNotNoCandidates) {
  ExplorationState state(std::make_unique<EntropyGoalSelector>(ShortWindow(4.0)),
                         ExplorationConfig());
  const mapping::OccupancyGrid map = Corridor();
  const ExplorationStep s = RunUntilGoalOrStop(&state, map, kCorridorRobot);
  ASSERT_TRUE(s.has_goal) << ToString(s.stop_reason);
  EXPECT_EQ(s.phase, ExplorationPhase::kExploring);
  EXPECT_EQ(s.source, SelectionSource::kNearestFrontier);
  EXPECT_NEAR(s.goal.x(), 6.95, 1e-9);
  EXPECT_TRUE(s.selection.plan.ok());
  EXPECT_GT(s.reachable_frontier_cells, 0);
  EXPECT_EQ(state.nearest_frontier_selections(), 1);
  EXPECT_EQ(state.wider_window_selections(), 0);

  // The same map with the rule off: the selector's empty window ends the run (the old,
  // untruthful stop the fallback replaces).
  ExplorationConfig off;
  off.min_reachable_frontier_cells = 0;
  ExplorationState untruthful(std::make_unique<EntropyGoalSelector>(ShortWindow(4.0)), off);
  const ExplorationStep u = RunUntilGoalOrStop(&untruthful, map, kCorridorRobot);
  EXPECT_EQ(u.phase, ExplorationPhase::kStopped);
  EXPECT_EQ(u.stop_reason, StopReason::kNoCandidates);
}

TEST(TruthfulStop, WiderWindowGoalsAreCountedAndNamed) {
  ExplorationState state(std::make_unique<EntropyGoalSelector>(ShortWindow(8.0)),
                         ExplorationConfig());
  const ExplorationStep s = RunUntilGoalOrStop(&state, Corridor(), kCorridorRobot);
  ASSERT_TRUE(s.has_goal);
  EXPECT_EQ(s.source, SelectionSource::kWiderWindow);
  EXPECT_EQ(state.wider_window_selections(), 1);
  EXPECT_EQ(state.nearest_frontier_selections(), 0);
  EXPECT_STREQ(ToString(SelectionSource::kSelector), "selector");
  EXPECT_STREQ(ToString(SelectionSource::kWiderWindow), "wider_window");
  EXPECT_STREQ(ToString(SelectionSource::kNearestFrontier), "nearest_frontier");
}

// The frontier selector's own window (clusters of at least min_cluster_size) is empty: the
// fallback, which counts every reachable frontier cell, still finds the frontier.
TEST(TruthfulStop, TooSmallClustersFallBackToTheNearestCluster) {
  FrontierSelectorConfig big;
  big.min_cluster_size = 100;  // the only cluster has 14 cells
  ExplorationState state(std::make_unique<FrontierSelector>(big), ExplorationConfig());
  const ExplorationStep s = RunUntilGoalOrStop(&state, Corridor(), kCorridorRobot);
  ASSERT_TRUE(s.has_goal);
  EXPECT_EQ(s.source, SelectionSource::kNearestFrontier);
}

// Two rooms: the robot's, fully observed, and a sealed one holding an unknown patch (frontier
// cells around it, none reachable). With a door in the wall the same frontier is reachable.
mapping::OccupancyGrid TwoRooms(bool door) {
  mapping::OccupancyGrid map = UnknownMap(60, 30);
  FillBox(&map, 0, 0, 59, 29, kOccupied);
  FillBox(&map, 1, 1, 28, 28, kFree);
  FillBox(&map, 31, 1, 58, 28, kFree);
  FillBox(&map, 29, 1, 30, 28, kOccupied);
  FillBox(&map, 42, 10, 47, 15, 0.0f);
  if (door) FillBox(&map, 29, 8, 30, 20, kFree);
  return map;
}

TEST(TruthfulStop, FrontierOnlyBehindWallsIsNoCandidates) {
  for (GoalSelectorType type :
       {GoalSelectorType::kEntropy, GoalSelectorType::kFrontier, GoalSelectorType::kEntropyGain}) {
    ExplorationState state(MakeGoalSelector(type), ExplorationConfig());
    const ExplorationStep s = RunUntilGoalOrStop(&state, TwoRooms(false), Vec2(1.5, 1.5));
    EXPECT_EQ(s.phase, ExplorationPhase::kStopped) << ToString(type);
    EXPECT_EQ(s.stop_reason, StopReason::kNoCandidates) << ToString(type);
    EXPECT_EQ(s.reachable_frontier_cells, 0) << ToString(type);
    EXPECT_FALSE(s.robot_in_inflation) << ToString(type);
    EXPECT_EQ(state.goals_selected(), 0) << ToString(type);

    ExplorationState open(MakeGoalSelector(type), ExplorationConfig());
    const ExplorationStep o = RunUntilGoalOrStop(&open, TwoRooms(true), Vec2(1.5, 1.5));
    EXPECT_TRUE(o.has_goal) << ToString(type);
    EXPECT_GT(o.reachable_frontier_cells, 0) << ToString(type);
    EXPECT_GT(o.goal.x(), 3.0) << ToString(type) << ": the goal is in the second room";
  }
}

// The same two rooms joined by a 0.6 m door (rows 12..17) that the usual 0.3 m inflation
// closes: without the narrow-passage grid that is no_candidates; with narrow_margin_m 0.1 the
// nearest frontier through the door is the goal ("narrow_passage"), and it stays the goal on the
// next cycles (it is checked on the narrow grid, not moved or blacklisted by the usual one).
TEST(TruthfulStop, FrontierThroughADoorOnlyTheNarrowGridOpensIsAGoal) {
  mapping::OccupancyGrid map = TwoRooms(false);
  FillBox(&map, 29, 12, 30, 17, kFree);
  for (GoalSelectorType type :
       {GoalSelectorType::kEntropy, GoalSelectorType::kFrontier, GoalSelectorType::kEntropyGain}) {
    ExplorationState usual(MakeGoalSelector(type), ExplorationConfig());
    const ExplorationStep u = RunUntilGoalOrStop(&usual, map, Vec2(1.5, 1.5));
    EXPECT_EQ(u.stop_reason, StopReason::kNoCandidates) << ToString(type);

    ExplorationConfig config;
    config.inflation.narrow_margin_m = 0.1;
    ExplorationState state(MakeGoalSelector(type), config);
    const ExplorationStep s = RunUntilGoalOrStop(&state, map, Vec2(1.5, 1.5));
    ASSERT_TRUE(s.has_goal) << ToString(type) << ": " << ToString(s.stop_reason);
    EXPECT_EQ(s.source, SelectionSource::kNarrowPassage) << ToString(type);
    EXPECT_STREQ(ToString(s.source), "narrow_passage");
    EXPECT_GT(s.goal.x(), 3.0) << ToString(type) << ": the goal is in the second room";
    EXPECT_GT(s.reachable_frontier_cells, 0) << ToString(type);
    EXPECT_EQ(state.narrow_passage_selections(), 1) << ToString(type);
    const Vec2 goal = s.goal;
    for (int k = 0; k < 5; ++k) {
      const ExplorationStep next = state.Step(20.0 + 0.5 * k, map, Vec2(1.5, 1.5), {});
      EXPECT_TRUE(next.has_goal) << ToString(type);
      EXPECT_EQ(next.goal, goal) << ToString(type) << " cycle " << k;
    }
    EXPECT_EQ(state.goals_blacklisted(), 0) << ToString(type);

    // A wall without a door stays no_candidates with the narrow grid too.
    ExplorationState walled(MakeGoalSelector(type), config);
    EXPECT_EQ(RunUntilGoalOrStop(&walled, TwoRooms(false), Vec2(1.5, 1.5)).stop_reason,
              StopReason::kNoCandidates)
        << ToString(type);
  }
}

// The robot in a 0.5 m passage that the 0.3 m inflation closes (its cell and every cell
// around it blocked), unknown space at the passage's end: no reachable frontier, and the state
// says why.
TEST(TruthfulStop, RobotBoxedInByTheInflationIsFlagged) {
  mapping::OccupancyGrid map = UnknownMap(60, 12);
  FillBox(&map, 0, 0, 59, 11, kOccupied);
  FillBox(&map, 1, 3, 40, 7, kFree);  // rows 3..7: 0.5 m wide
  FillBox(&map, 41, 3, 58, 7, 0.0f);
  ExplorationState state(MakeGoalSelector(GoalSelectorType::kFrontier), ExplorationConfig());
  const ExplorationStep s = RunUntilGoalOrStop(&state, map, Vec2(2.05, 0.55));
  EXPECT_EQ(s.stop_reason, StopReason::kNoCandidates);
  EXPECT_EQ(s.reachable_frontier_cells, 0);
  EXPECT_TRUE(s.robot_in_inflation);
  EXPECT_TRUE(state.robot_in_inflation());
}

TEST(TruthfulStop, CountAtTheTimeLimitStop) {
  ExplorationConfig config;
  config.time_limit_s = 1.0;
  ExplorationState state(MakeGoalSelector(GoalSelectorType::kFrontier), config);
  state.Step(0.0, Corridor(), kCorridorRobot, {});
  const ExplorationStep s = state.Step(1.0, Corridor(), kCorridorRobot, {});
  EXPECT_EQ(s.stop_reason, StopReason::kTimeLimit);
  // Frontier column x = 69, rows whose centres are clear of the inflated walls (0.3 m).
  std::vector<std::uint8_t> scratch;
  const mapping::OccupancyGrid map = Corridor();
  const planning::PlanningGrid grid = PlanningGridFromMap(map, config.inflation);
  const int expected =
      CountReachableFrontierCells(map, grid, grid.info.WorldToCell(kCorridorRobot),
                                  std::numeric_limits<int>::max(), &scratch);
  EXPECT_GT(expected, 0);
  EXPECT_EQ(s.reachable_frontier_cells, expected);
}

// Blacklist expiry: a goal blacklisted by position is tried again once enough cells around it
// changed state, and not before (the cycle count alone would take 1000 cycles here).
mapping::OccupancyGrid Room() {
  mapping::OccupancyGrid map = UnknownMap(40, 40);
  FillBox(&map, 0, 0, 39, 39, kOccupied);
  FillBox(&map, 1, 1, 29, 38, kFree);
  FillBox(&map, 30, 1, 38, 38, 0.0f);
  return map;
}

TEST(TruthfulStop, BlacklistedGoalIsRetriedOnceTheMapAroundItChanged) {
  for (const int changed_cells : {0, 20}) {
    FrontierSelectorConfig config;
    config.search.blacklist_duration_cycles = 1000;
    config.search.blacklist_changed_cells = changed_cells;
    FrontierSelector selector(config);
    mapping::OccupancyGrid map = Room();
    const Vec2 robot(1.5, 2.0);
    const planning::PlanningGrid grid = PlanningGridFromMap(map, planning::InflationConfig());
    const SelectionResult first = selector.Select(map, grid, robot, {});
    ASSERT_TRUE(first.ok());
    selector.Blacklist(first.goal);
    const SelectionResult second = selector.Select(map, grid, robot, {});
    ASSERT_TRUE(second.ok());
    EXPECT_GT((second.goal - first.goal).norm(), config.search.blacklist_radius_m);
    // 21 unknown cells 0.4-0.7 m beyond the frontier become an obstacle: the frontier and the
    // planning grid near the goal stay as they were.
    const Cell g = map.info().WorldToCell(first.goal);
    FillBox(&map, g.x() + 4, g.y() - 3, g.x() + 6, g.y() + 3, kOccupied);
    const planning::PlanningGrid changed = PlanningGridFromMap(map, planning::InflationConfig());
    ASSERT_EQ(changed.IsBlocked(g), grid.IsBlocked(g));
    const SelectionResult third = selector.Select(map, changed, robot, {});
    ASSERT_TRUE(third.ok());
    if (changed_cells > 0) {
      EXPECT_EQ(third.goal, first.goal) << "retried once the map around it changed";
    } else {
      EXPECT_EQ(third.goal, second.goal) << "off: stays out for the cycle count";
    }
  }
}

TEST(TruthfulStop, BadSearchAndWindowParametersAreNamed) {
  GoalSearchConfig search;
  EXPECT_TRUE(search.Validate().empty());
  search.blacklist_changed_cells = -1;
  search.blacklist_change_radius_m = 0.0;
  testing::ExpectOneErrorPerField(
      search.Validate(), {"search.blacklist_changed_cells", "search.blacklist_change_radius_m"});
  search.blacklist_change_radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(search.Validate().size(), 2u);

  EntropyGoalSelectorConfig entropy;
  EXPECT_TRUE(entropy.Validate().empty());
  entropy.wider_max_distance_m = 0.0;  // off
  EXPECT_TRUE(entropy.Validate().empty());
  for (const double bad : {5.0, 12.0, -1.0, std::numeric_limits<double>::infinity()}) {
    entropy.wider_max_distance_m = bad;
    testing::ExpectOneErrorPerField(entropy.Validate(), {"wider_max_distance_m"});
  }
  EXPECT_THROW(EntropyGoalSelector{entropy}, std::invalid_argument);

  ExplorationConfig config;
  config.min_reachable_frontier_cells = -1;
  config.goal_move_radius_m = std::numeric_limits<double>::infinity();
  config.fallback.min_distance_m = -1.0;
  config.fallback.search.blacklist_changed_cells = -5;
  const ValidationErrors errors = config.Validate();
  testing::ExpectOneErrorPerField(
      errors, {"min_reachable_frontier_cells", "goal_move_radius_m", "fallback.min_distance_m",
               "fallback.search.blacklist_changed_cells"});
  EXPECT_THROW(ExplorationState(MakeGoalSelector(GoalSelectorType::kFrontier), config),
               std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::exploration
