#include "entropy_explorer/core/planning/replanner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/planning/path_smoothing.h"
#include "test_grids.h"

namespace entropy_explorer::planning {
namespace {

using testing::DenselyFree;

// A 4 m x 2 m room at 0.1 m: a wall at x in [1.9, 2.1] with one opening.
GridInfo RoomInfo() {
  GridInfo info;
  info.width = 40;
  info.height = 20;
  info.resolution_m = 0.1;
  return info;
}

std::vector<float> Probability(const std::function<bool(int, int)>& occupied) {
  const GridInfo info = RoomInfo();
  std::vector<float> p(info.NumCells(), 0.05f);
  for (int y = 0; y < info.height; ++y) {
    for (int x = 0; x < info.width; ++x) {
      if (occupied(x, y)) p[info.Index(Cell(x, y))] = 0.95f;
    }
  }
  return p;
}

// Opening at the top (y in [1.3, 2.0]).
std::vector<float> TopOpening() {
  return Probability([](int x, int y) { return (x == 19 || x == 20) && y < 13; });
}
// Opening at the bottom (y in [0, 0.7]).
std::vector<float> BottomOpening() {
  return Probability([](int x, int y) { return (x == 19 || x == 20) && y >= 7; });
}

ReplannerConfig TestConfig(PlannerType type = PlannerType::kAStar) {
  ReplannerConfig config;
  config.planner = type;
  config.inflation.robot_radius_m = 0.1;
  config.inflation.margin_m = 0.1;
  config.replan_every_n_steps = 5;
  return config;
}

const Vec2 kStart(0.5, 1.0);
const Vec2 kGoal(3.5, 1.0);

// The path leaves through the opening: its highest (or lowest) point is inside it.
double MaxY(const std::vector<Vec2>& path) {
  double m = -1.0;
  for (const Vec2& p : path) m = std::max(m, p.y());
  return m;
}
double MinY(const std::vector<Vec2>& path) {
  double m = 1e9;
  for (const Vec2& p : path) m = std::min(m, p.y());
  return m;
}

TEST(ReplannerTest, DefaultConfigIsValid) { EXPECT_TRUE(ReplannerConfig().Validate().empty()); }

TEST(ReplannerTest, BadConfigListsEveryProblemWithItsPrefix) {
  ReplannerConfig config;
  config.replan_every_n_steps = -1;
  config.goal_tolerance_m = std::numeric_limits<double>::quiet_NaN();
  config.start_escape_radius_m = -0.5;
  config.inflation.robot_radius_m = -0.1;
  config.astar.max_expansions = 0;
  config.rrt.step_m = 0.0;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 6u);
  std::string all;
  for (const std::string& e : errors) all += e + "\n";
  for (const char* expected :
       {"replan_every_n_steps = -1", "goal_tolerance_m = nan", "start_escape_radius_m = -0.5",
        "inflation/robot_radius_m = -0.1", "astar/max_expansions = 0", "rrt/step_m = 0"}) {
    EXPECT_NE(all.find(expected), std::string::npos) << expected << " missing in:\n" << all;
  }
  EXPECT_THROW(Replanner{config}, std::invalid_argument);
}

TEST(ReplannerTest, PlannerNamesRoundTripAndUnknownNamesAreRefused) {
  for (PlannerType t : {PlannerType::kAStar, PlannerType::kRrt}) {
    EXPECT_EQ(ParsePlannerType(ToString(t)), t);
  }
  EXPECT_FALSE(ParsePlannerType("dijkstra"));
  EXPECT_FALSE(ParsePlannerType("AStar"));
  EXPECT_FALSE(ParsePlannerType(""));
  EXPECT_STREQ(ToString(ReplanReason::kPathBlocked), "path blocked");
}

TEST(ReplannerTest, WithoutAMapNothingIsPlanned) {
  Replanner replanner(TestConfig());
  const ReplanOutcome outcome = replanner.Step(kStart, kGoal);
  EXPECT_EQ(outcome.reason, ReplanReason::kNone);
  EXPECT_TRUE(replanner.path().empty());
  EXPECT_EQ(replanner.plans(), 0);
  EXPECT_FALSE(replanner.has_map());
}

TEST(ReplannerTest, PlansOnANewGoalKeepsThePlanAndReplansPeriodically) {
  Replanner replanner(TestConfig());
  replanner.SetMap(RoomInfo(), TopOpening(), {});
  ReplanOutcome outcome = replanner.Step(kStart, kGoal);
  ASSERT_EQ(outcome.reason, ReplanReason::kNewGoal);
  ASSERT_TRUE(outcome.result.ok()) << ToString(outcome.result.status);
  const std::vector<Vec2> path = replanner.path();
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path.front(), kStart);
  EXPECT_EQ(path.back(), kGoal);
  EXPECT_TRUE(DenselyFree(replanner.grid(), path, 0.01));
  EXPECT_GT(MaxY(path), 1.45) << "the path must pass through the top opening";
  EXPECT_NEAR(outcome.result.length_m, PolylineLength(path), 1e-12);

  // Steps 2..5 keep the plan (same version); step 6 is the 5th since the plan: periodic.
  const std::uint64_t version = replanner.path_version();
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(replanner.Step(kStart, kGoal).reason, ReplanReason::kNone) << k;
  }
  EXPECT_EQ(replanner.path_version(), version);
  EXPECT_EQ(replanner.Step(kStart, kGoal).reason, ReplanReason::kPeriodic);
  EXPECT_EQ(replanner.plans(), 2);
  EXPECT_EQ(replanner.failures(), 0);
}

TEST(ReplannerTest, AGoalMovedWithinTheToleranceIsTheSameGoal) {
  ReplannerConfig config = TestConfig();
  config.goal_tolerance_m = 0.05;
  config.replan_every_n_steps = 0;
  Replanner replanner(config);
  replanner.SetMap(RoomInfo(), TopOpening(), {});
  ASSERT_EQ(replanner.Step(kStart, kGoal).reason, ReplanReason::kNewGoal);
  EXPECT_EQ(replanner.Step(kStart, kGoal + Vec2(0.03, 0.0)).reason, ReplanReason::kNone);
  const ReplanOutcome moved = replanner.Step(kStart, kGoal + Vec2(0.0, 0.3));
  EXPECT_EQ(moved.reason, ReplanReason::kNewGoal);
  EXPECT_EQ(replanner.path().back(), kGoal + Vec2(0.0, 0.3));
  // replan_every_n_steps = 0: never periodic.
  for (int k = 0; k < 50; ++k)
    EXPECT_EQ(replanner.Step(kStart, kGoal + Vec2(0.0, 0.3)).reason, ReplanReason::kNone);
}

TEST(ReplannerTest, ANewMapThatBlocksTheRemainingPathTriggersAReplan) {
  ReplannerConfig config = TestConfig();
  config.replan_every_n_steps = 0;
  Replanner replanner(config);
  replanner.SetMap(RoomInfo(), TopOpening(), {});
  ASSERT_TRUE(replanner.Step(kStart, kGoal).result.ok());
  ASSERT_GT(MaxY(replanner.path()), 1.45);

  // An obstacle far from the path: the map changed but the path is still clear.
  replanner.SetMap(RoomInfo(), Probability([](int x, int y) {
                     return ((x == 19 || x == 20) && y < 13) || (x >= 37 && y <= 2);
                   }),
                   {});
  EXPECT_EQ(replanner.Step(kStart, kGoal).reason, ReplanReason::kNone);

  // The opening moves to the bottom: the remaining path is blocked.
  replanner.SetMap(RoomInfo(), BottomOpening(), {});
  const ReplanOutcome outcome = replanner.Step(kStart, kGoal);
  EXPECT_EQ(outcome.reason, ReplanReason::kPathBlocked);
  ASSERT_TRUE(outcome.result.ok());
  EXPECT_LT(MinY(replanner.path()), 0.55) << "the new path must use the bottom opening";
  EXPECT_TRUE(DenselyFree(replanner.grid(), replanner.path(), 0.01));

  // Once the robot is past the wall, blocking the part behind it does not matter.
  const Vec2 past_wall(3.0, 1.0);
  replanner.SetMap(RoomInfo(), TopOpening(), {});
  EXPECT_EQ(replanner.Step(past_wall, kGoal).reason, ReplanReason::kNone);
}

TEST(ReplannerTest, AGoalInsideAnObstacleFailsIsCountedClearsThePathAndIsRetried) {
  Replanner replanner(TestConfig());
  replanner.SetMap(RoomInfo(), TopOpening(), {});
  ASSERT_TRUE(replanner.Step(kStart, kGoal).result.ok());
  ASSERT_FALSE(replanner.path().empty());
  const Vec2 in_wall(2.0, 0.5);
  const ReplanOutcome outcome = replanner.Step(kStart, in_wall);
  EXPECT_EQ(outcome.reason, ReplanReason::kNewGoal);
  EXPECT_EQ(outcome.result.status, PlanStatus::kGoalBlocked);
  EXPECT_TRUE(replanner.path().empty()) << "a failed plan must stop the robot";
  EXPECT_EQ(replanner.failures(), 1);
  EXPECT_EQ(replanner.failures_by_status().at(PlanStatus::kGoalBlocked), 1);
  EXPECT_EQ(replanner.last_status(), PlanStatus::kGoalBlocked);
  for (int k = 0; k < 5; ++k) replanner.Step(kStart, in_wall);
  EXPECT_EQ(replanner.failures(), 2) << "retried once after replan_every_n_steps";
  EXPECT_TRUE(replanner.path().empty());

  const ReplanOutcome outside = replanner.Step(kStart, Vec2(10.0, 1.0));
  EXPECT_EQ(outside.result.status, PlanStatus::kGoalOutside);
  EXPECT_EQ(replanner.failures_by_status().at(PlanStatus::kGoalOutside), 1);
}

TEST(ReplannerTest, NoGoalClearsThePath) {
  Replanner replanner(TestConfig());
  replanner.SetMap(RoomInfo(), TopOpening(), {});
  ASSERT_TRUE(replanner.Step(kStart, kGoal).result.ok());
  const std::uint64_t version = replanner.path_version();
  EXPECT_EQ(replanner.Step(kStart, std::nullopt).reason, ReplanReason::kNone);
  EXPECT_TRUE(replanner.path().empty());
  EXPECT_FALSE(replanner.goal());
  EXPECT_GT(replanner.path_version(), version);
  // The same goal again is a new goal.
  EXPECT_EQ(replanner.Step(kStart, kGoal).reason, ReplanReason::kNewGoal);
}

TEST(ReplannerTest, AStartInTheInflationMarginEscapesToTheNearestFreeCell) {
  Replanner replanner(TestConfig());
  replanner.SetMap(RoomInfo(), TopOpening(), {});
  // Cell 17 (x in [1.7, 1.8]) is within robot radius + margin = 0.2 m of the wall cell 19.
  const Vec2 in_margin(1.78, 0.52);
  ASSERT_TRUE(replanner.grid().IsBlocked(replanner.grid().info.WorldToCell(in_margin)));
  const ReplanOutcome outcome = replanner.Step(in_margin, kGoal);
  ASSERT_TRUE(outcome.result.ok()) << ToString(outcome.result.status);
  const std::vector<Vec2>& path = replanner.path();
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path[0], in_margin);
  EXPECT_NEAR(path[1].x(), 1.65, 1e-9) << "nearest free cell centre";
  EXPECT_NEAR(path[1].y(), 0.55, 1e-9);
  EXPECT_TRUE(DenselyFree(replanner.grid(), {path.begin() + 1, path.end()}, 0.01));

  ReplannerConfig no_escape = TestConfig();
  no_escape.start_escape_radius_m = 0.0;
  Replanner strict(no_escape);
  strict.SetMap(RoomInfo(), TopOpening(), {});
  EXPECT_EQ(strict.Step(in_margin, kGoal).result.status, PlanStatus::kStartBlocked);
}

TEST(ReplannerTest, NonFiniteInputIsRefusedWithoutChangingState) {
  Replanner replanner(TestConfig());
  replanner.SetMap(RoomInfo(), TopOpening(), {});
  ASSERT_TRUE(replanner.Step(kStart, kGoal).result.ok());
  const std::uint64_t version = replanner.path_version();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(replanner.Step(Vec2(nan, 0.0), kGoal).reason, ReplanReason::kNone);
  EXPECT_EQ(replanner.Step(kStart, Vec2(1.0, nan)).reason, ReplanReason::kNone);
  EXPECT_EQ(replanner.path_version(), version);
  EXPECT_EQ(replanner.goal(), kGoal);
}

TEST(ReplannerTest, MismatchedMapSizesAreABrokenContract) {
  Replanner replanner(TestConfig());
  EXPECT_THROW(replanner.SetMap(RoomInfo(), std::vector<float>(10, 0.0f), {}),
               std::invalid_argument);
}

TEST(ReplannerTest, RrtPlansAFreePathAndIsReproducible) {
  Replanner a(TestConfig(PlannerType::kRrt));
  Replanner b(TestConfig(PlannerType::kRrt));
  a.SetMap(RoomInfo(), TopOpening(), {});
  b.SetMap(RoomInfo(), TopOpening(), {});
  const ReplanOutcome outcome = a.Step(kStart, kGoal);
  ASSERT_TRUE(outcome.result.ok()) << ToString(outcome.result.status);
  b.Step(kStart, kGoal);
  EXPECT_EQ(a.path(), b.path());
  EXPECT_EQ(a.path().front(), kStart);
  EXPECT_EQ(a.path().back(), kGoal);
  EXPECT_GT(MaxY(a.path()), 1.45);
}

// RRT with 3 samples cannot get through the room's opening: it ends at its iteration limit. With
// the fallback (the default) A* plans the query instead, through the opening, and it is counted;
// without it the query fails with RRT's status.
TEST(ReplannerTest, AnRrtIterationLimitFallsBackToAStar) {
  for (bool fallback : {true, false}) {
    ReplannerConfig config = TestConfig(PlannerType::kRrt);
    config.rrt.max_iterations = 3;
    config.rrt_astar_fallback = fallback;
    Replanner r(config);
    r.SetMap(RoomInfo(), TopOpening(), {});
    const ReplanOutcome outcome = r.Step(kStart, kGoal);
    if (fallback) {
      ASSERT_TRUE(outcome.result.ok()) << ToString(outcome.result.status);
      EXPECT_EQ(r.astar_fallbacks(), 1);
      EXPECT_EQ(r.path().front(), kStart);
      EXPECT_EQ(r.path().back(), kGoal);
      EXPECT_GT(MaxY(r.path()), 1.25);
      EXPECT_EQ(r.failures(), 0);
    } else {
      EXPECT_EQ(outcome.result.status, PlanStatus::kIterationLimit);
      EXPECT_EQ(r.astar_fallbacks(), 0);
      EXPECT_TRUE(r.path().empty());
      EXPECT_EQ(r.failures(), 1);
    }
  }
  // A* itself never falls back, and RRT that finds its path is not counted.
  Replanner astar(TestConfig(PlannerType::kAStar));
  astar.SetMap(RoomInfo(), TopOpening(), {});
  ASSERT_TRUE(astar.Step(kStart, kGoal).result.ok());
  EXPECT_EQ(astar.astar_fallbacks(), 0);
  Replanner rrt(TestConfig(PlannerType::kRrt));
  rrt.SetMap(RoomInfo(), TopOpening(), {});
  ASSERT_TRUE(rrt.Step(kStart, kGoal).result.ok());
  EXPECT_EQ(rrt.astar_fallbacks(), 0);
}

// A 0.6 m door (y in [0.7, 1.3)): the usual 0.3 m inflation closes it; with narrow_margin_m the
// planner squeezes through on the narrow grid, says so, and keeps the narrow path when a new
// map arrives (it is checked on its own grid), and goes back to the usual grid once it suffices.
TEST(ReplannerTest, NarrowPassageFallbackOpensADoorTheUsualMarginCloses) {
  const std::vector<float> door =
      Probability([](int x, int y) { return (x == 19 || x == 20) && (y < 7 || y >= 13); });
  ReplannerConfig config = TestConfig();
  config.inflation.margin_m = 0.2;
  config.replan_every_n_steps = 0;
  Replanner usual(config);
  usual.SetMap(RoomInfo(), door, {});
  EXPECT_EQ(usual.Step(kStart, kGoal).result.status, PlanStatus::kNoPath);
  EXPECT_FALSE(usual.path_narrow());
  EXPECT_TRUE(usual.narrow_grid().blocked.empty());

  config.inflation.narrow_margin_m = 0.1;
  Replanner replanner(config);
  replanner.SetMap(RoomInfo(), door, {});
  const ReplanOutcome outcome = replanner.Step(kStart, kGoal);
  ASSERT_TRUE(outcome.result.ok()) << ToString(outcome.result.status);
  EXPECT_TRUE(replanner.path_narrow());
  EXPECT_EQ(replanner.narrow_plans(), 1);
  EXPECT_EQ(replanner.path().front(), kStart);
  EXPECT_EQ(replanner.path().back(), kGoal);
  EXPECT_TRUE(DenselyFree(replanner.narrow_grid(), replanner.path(), 0.01));
  EXPECT_FALSE(DenselyFree(replanner.grid(), replanner.path(), 0.01))
      << "the path must use the door the usual grid closes";
  replanner.SetMap(RoomInfo(), door, {});
  EXPECT_EQ(replanner.Step(kStart, kGoal).reason, ReplanReason::kNone)
      << "a narrow path is not 'blocked' by the usual grid";
  // The door widens to 1 m: the periodic replan takes the usual grid again.
  const std::vector<float> wide =
      Probability([](int x, int y) { return (x == 19 || x == 20) && (y < 5 || y >= 15); });
  ReplannerConfig periodic = config;
  periodic.replan_every_n_steps = 1;
  Replanner again(periodic);
  again.SetMap(RoomInfo(), door, {});
  ASSERT_TRUE(again.Step(kStart, kGoal).result.ok());
  EXPECT_TRUE(again.path_narrow());
  again.SetMap(RoomInfo(), wide, {});
  ASSERT_TRUE(again.Step(kStart, kGoal).result.ok());
  EXPECT_FALSE(again.path_narrow());
  EXPECT_EQ(again.narrow_plans(), 1);
}

// The narrow grid is built lazily, when a plan or a narrow path's check first needs it: after a
// new map it must be that map's, not the one the narrow path was planned on.
TEST(ReplannerTest, TheLazyNarrowGridIsTheLatestMaps) {
  const std::vector<float> door =
      Probability([](int x, int y) { return (x == 19 || x == 20) && (y < 7 || y >= 13); });
  const std::vector<float> closed = Probability([](int x, int) { return x == 19 || x == 20; });
  ReplannerConfig config = TestConfig();
  config.inflation.margin_m = 0.2;
  config.inflation.narrow_margin_m = 0.1;
  config.replan_every_n_steps = 0;
  Replanner replanner(config);
  replanner.SetMap(RoomInfo(), door, {});
  ASSERT_TRUE(replanner.Step(kStart, kGoal).result.ok());
  ASSERT_TRUE(replanner.path_narrow());
  const PlanningGrid expected_door = BuildPlanningGrid(RoomInfo(), door, {}, config.inflation.Narrow());
  EXPECT_EQ(replanner.narrow_grid().blocked, expected_door.blocked);
  replanner.SetMap(RoomInfo(), closed, {});
  EXPECT_EQ(replanner.Step(kStart, kGoal).reason, ReplanReason::kPathBlocked)
      << "the narrow path must be checked on the new map's narrow grid";
  const PlanningGrid expected_closed =
      BuildPlanningGrid(RoomInfo(), closed, {}, config.inflation.Narrow());
  EXPECT_EQ(replanner.narrow_grid().blocked, expected_closed.blocked);
  EXPECT_NE(expected_closed.blocked, expected_door.blocked);
}

TEST(ReplannerTest, NarrowMarginMustBeBelowTheUsualOne) {
  ReplannerConfig config = TestConfig();  // margin 0.1
  config.inflation.narrow_margin_m = 0.1;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("inflation/narrow_margin_m = 0.1"), std::string::npos) << errors[0];
  config.inflation.narrow_margin_m = -0.5;
  EXPECT_EQ(config.Validate().size(), 1u);
  config.inflation.narrow_margin_m = 0.0;
  EXPECT_TRUE(config.Validate().empty());
}

}  // namespace
}  // namespace entropy_explorer::planning
