#include "entropy_explorer/core/exploration/exploration_state.h"

#include <gtest/gtest.h>

#include <deque>
#include <limits>
#include <stdexcept>

#include "entropy_explorer/core/exploration/goal_selector_factory.h"
#include "entropy_explorer/core/exploration/planning_grid_cache.h"
#include "entropy_explorer/core/planning/reachability.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

using testing::FillBox;
using testing::kFree;
using testing::kOccupied;
using testing::UnknownMap;

/// Returns scripted results in order (kNoCandidates when the script is used up) and records
/// the calls it gets.
class ScriptedSelector : public GoalSelector {
 public:
  struct Log {
    int selects = 0;
    std::vector<Vec2> blacklisted;
  };

  ScriptedSelector(std::deque<SelectionResult> script, Log* log)
      : script_(std::move(script)), log_(log) {}

  SelectionResult Select(const mapping::OccupancyGrid&, const planning::PlanningGrid&,
                         const Vec2&, const std::vector<Vec2>&) override {
    ++log_->selects;
    ++cycle_;
    if (script_.empty()) {
      SelectionResult none;
      none.status = SelectionStatus::kNoCandidates;
      none.stop_reason = StopReason::kNoCandidates;
      return none;
    }
    SelectionResult r = script_.front();
    script_.pop_front();
    return r;
  }
  void Blacklist(const Vec2& goal) override { log_->blacklisted.push_back(goal); }
  int cycle() const override { return cycle_; }
  const char* name() const override { return "scripted"; }

 private:
  std::deque<SelectionResult> script_;
  Log* log_;
  int cycle_ = 0;
};

SelectionResult Goal(double x, double y) {
  SelectionResult r;
  r.status = SelectionStatus::kOk;
  r.goal = Vec2(x, y);
  r.terms.score = x + y;
  return r;
}

SelectionResult Status(SelectionStatus status) {
  SelectionResult r;
  r.status = status;
  if (status == SelectionStatus::kNoCandidates) r.stop_reason = StopReason::kNoCandidates;
  return r;
}

// 4 m x 4 m, known free for x < 3.5 m, unknown beyond (a reachable frontier is left, so
// nothing outside the scripted selector decides that exploration is over). Goals at x < 3.3 m
// have no unknown cell within 0.2 m.
mapping::OccupancyGrid KnownMap() {
  mapping::OccupancyGrid map = UnknownMap(40, 40);
  FillBox(&map, 0, 0, 34, 39, kFree);
  return map;
}

class ExplorationStateTest : public ::testing::Test {
 protected:
  ExplorationState Make(std::deque<SelectionResult> script,
                        const ExplorationConfig& config = ExplorationConfig()) {
    return ExplorationState(std::make_unique<ScriptedSelector>(std::move(script), &log_),
                            config);
  }
  ScriptedSelector::Log log_;
  mapping::OccupancyGrid map_ = KnownMap();
  Vec2 far_ = Vec2(0.5, 0.5);
};

TEST_F(ExplorationStateTest, SelectsFirstThenHoldsUntilReached) {
  ExplorationState state = Make({Goal(3.0, 2.0), Goal(1.0, 3.0)});
  ExplorationStep s = state.Step(1.0, map_, far_, {});
  EXPECT_TRUE(s.selection_ran);
  EXPECT_EQ(s.reason, ReselectReason::kNoGoal);
  EXPECT_TRUE(s.goal_changed);
  ASSERT_TRUE(s.has_goal);
  EXPECT_EQ(s.goal, Vec2(3.0, 2.0));
  EXPECT_EQ(s.terms.score, 5.0);
  EXPECT_EQ(s.phase, ExplorationPhase::kExploring);
  for (int k = 1; k < 50; ++k) {
    s = state.Step(1.0 + 0.25 * k, map_, far_, {});
    ASSERT_FALSE(s.selection_ran) << k;
    ASSERT_FALSE(s.goal_changed);
    EXPECT_EQ(s.goal, Vec2(3.0, 2.0));
  }
  s = state.Step(14.0, map_, Vec2(3.0, 1.75), {});  // within 0.3 m
  EXPECT_TRUE(s.selection_ran);
  EXPECT_EQ(s.reason, ReselectReason::kReached);
  EXPECT_EQ(s.goal, Vec2(1.0, 3.0));
  EXPECT_EQ(state.goals_selected(), 2);
  EXPECT_EQ(log_.selects, 2);
  EXPECT_TRUE(log_.blacklisted.empty());
}

TEST_F(ExplorationStateTest, TimeoutBlacklistsTheGoal) {
  ExplorationConfig config;
  config.goal_timeout_s = 10.0;
  ExplorationState state = Make({Goal(3.0, 2.0), Goal(1.0, 3.0)}, config);
  state.Step(1.0, map_, far_, {});
  EXPECT_FALSE(state.Step(10.75, map_, far_, {}).selection_ran);
  const ExplorationStep s = state.Step(11.0, map_, far_, {});
  EXPECT_TRUE(s.selection_ran);
  EXPECT_EQ(s.reason, ReselectReason::kTimeout);
  ASSERT_EQ(log_.blacklisted.size(), 1u);
  EXPECT_EQ(log_.blacklisted[0], Vec2(3.0, 2.0));
  EXPECT_EQ(state.goals_blacklisted(), 1);
  EXPECT_EQ(s.goal, Vec2(1.0, 3.0));
}

// A far goal's timeout comes from its plan: max(goal_timeout_s, raw length / speed).
TEST_F(ExplorationStateTest, FarGoalsGetATimeoutFromTheirPathLength) {
  ExplorationConfig config;
  config.goal_timeout_s = 10.0;
  config.goal_timeout_speed_mps = 0.5;
  SelectionResult planned = Goal(3.0, 2.0);
  planned.plan.status = planning::PlanStatus::kOk;
  planned.plan.raw_length_m = 30.0;  // 60 s at 0.5 m/s
  ExplorationState state = Make({planned, Goal(1.0, 3.0), Goal(2.0, 2.0)}, config);
  state.Step(1.0, map_, far_, {});
  EXPECT_FALSE(state.Step(60.75, map_, far_, {}).selection_ran);
  ExplorationStep s = state.Step(61.0, map_, far_, {});
  EXPECT_EQ(s.reason, ReselectReason::kTimeout);
  EXPECT_EQ(s.goal, Vec2(1.0, 3.0));
  // No plan: the straight line, here 2.55 m (5.1 s), so goal_timeout_s (10 s) rules.
  EXPECT_FALSE(state.Step(70.75, map_, far_, {}).selection_ran);
  s = state.Step(71.0, map_, far_, {});
  EXPECT_EQ(s.reason, ReselectReason::kTimeout);
  // +inf: every goal gets goal_timeout_s.
  config.goal_timeout_speed_mps = std::numeric_limits<double>::infinity();
  log_ = {};
  ExplorationState fixed = Make({planned, Goal(1.0, 3.0)}, config);
  fixed.Step(1.0, map_, far_, {});
  EXPECT_EQ(fixed.Step(11.0, map_, far_, {}).reason, ReselectReason::kTimeout);
}

TEST_F(ExplorationStateTest, ReportedUnreachableGoalIsReplaced) {
  ExplorationState state = Make({Goal(3.0, 2.0), Goal(1.0, 3.0)});
  state.ReportUnreachable();  // no goal yet: ignored
  state.Step(1.0, map_, far_, {});
  state.ReportUnreachable();
  const ExplorationStep s = state.Step(1.25, map_, far_, {});
  EXPECT_EQ(s.reason, ReselectReason::kUnreachable);
  ASSERT_EQ(log_.blacklisted.size(), 1u);
  EXPECT_EQ(s.goal, Vec2(1.0, 3.0));
  EXPECT_FALSE(state.Step(1.5, map_, far_, {}).selection_ran);  // the report was consumed
}

TEST_F(ExplorationStateTest, GoalThatBecameKnownIsReplaced) {
  mapping::OccupancyGrid map = UnknownMap(40, 40);
  FillBox(&map, 0, 0, 19, 39, kFree);
  ExplorationState state = Make({Goal(2.05, 2.05), Goal(1.0, 1.0), Goal(1.5, 1.5)});
  state.Step(1.0, map, far_, {});  // goal in unknown space
  EXPECT_FALSE(state.Step(1.25, map, far_, {}).selection_ran);
  FillBox(&map, 18, 18, 22, 22, kFree);  // observed around the goal (radius 0.2 m)
  ExplorationStep s = state.Step(1.5, map, far_, {});
  EXPECT_EQ(s.reason, ReselectReason::kGoalKnown);
  EXPECT_TRUE(log_.blacklisted.empty());
  // (1.0, 1.0) was known when chosen: the rule does not apply to it, only reaching or timing
  // out does.
  for (int k = 0; k < 20; ++k) {
    ASSERT_FALSE(state.Step(1.75 + 0.25 * k, map, far_, {}).selection_ran);
  }
}

TEST_F(ExplorationStateTest, StopsOnTheTimeLimit) {
  ExplorationConfig config;
  config.time_limit_s = 5.0;
  ExplorationState state = Make({Goal(3.0, 2.0)}, config);
  state.Step(1.0, map_, far_, {});
  EXPECT_EQ(state.Step(5.75, map_, far_, {}).phase, ExplorationPhase::kExploring);
  const ExplorationStep s = state.Step(6.0, map_, far_, {});
  EXPECT_EQ(s.phase, ExplorationPhase::kStopped);
  EXPECT_EQ(s.stop_reason, StopReason::kTimeLimit);
  EXPECT_FALSE(s.has_goal);
  state.Stop();  // the first reason stays
  EXPECT_EQ(state.stop_reason(), StopReason::kTimeLimit);
}

TEST_F(ExplorationStateTest, StopsOnTheCoverageTarget) {
  ExplorationConfig config;
  config.coverage_target = 0.9;
  ExplorationState state = Make({Goal(3.0, 2.0)}, config);
  state.Step(1.0, map_, far_, {}, 0.5);
  EXPECT_EQ(state.Step(1.25, map_, far_, {}, std::numeric_limits<double>::quiet_NaN()).phase,
            ExplorationPhase::kExploring);
  EXPECT_EQ(state.Step(1.5, map_, far_, {}, 0.899).phase, ExplorationPhase::kExploring);
  const ExplorationStep s = state.Step(1.75, map_, far_, {}, 0.9);
  EXPECT_EQ(s.stop_reason, StopReason::kCoverageReached);
  EXPECT_STREQ(ToString(s.stop_reason), "coverage_reached");
}

TEST_F(ExplorationStateTest, StopsAfterEmptyCyclesSpacedByTheRetryPeriod) {
  ExplorationConfig config;
  config.empty_cycles_to_stop = 3;
  config.retry_period_s = 1.0;
  // The selector alone decides (KnownMap has reachable frontier, which would otherwise send
  // the empty cycles to the nearest-frontier fallback).
  config.min_reachable_frontier_cells = 0;
  ExplorationState state = Make({Status(SelectionStatus::kNoCandidates),
                                 Status(SelectionStatus::kNoReachableCandidate)},
                                config);
  std::vector<double> selection_times;
  double stop_time = 0.0;
  for (int k = 0; k < 100 && state.phase() != ExplorationPhase::kStopped; ++k) {
    const double t = 1.0 + 0.25 * k;
    const ExplorationStep s = state.Step(t, map_, far_, {});
    if (s.selection_ran) selection_times.push_back(t);
    EXPECT_FALSE(s.has_goal);
    stop_time = t;
  }
  // Empty, not reachable (resets the count), then three empty cycles one second apart.
  EXPECT_EQ(selection_times, std::vector<double>({1.0, 2.0, 3.0, 4.0, 5.0}));
  EXPECT_EQ(stop_time, 5.0);
  EXPECT_EQ(state.stop_reason(), StopReason::kNoCandidates);
}

TEST_F(ExplorationStateTest, PauseResumeAndStopByUser) {
  ExplorationState state = Make({Goal(3.0, 2.0), Goal(1.0, 3.0)});
  state.Step(1.0, map_, far_, {});
  state.Pause();
  ExplorationStep s = state.Step(1.25, map_, Vec2(3.0, 2.0), {});  // reached, but paused
  EXPECT_EQ(s.phase, ExplorationPhase::kPaused);
  EXPECT_FALSE(s.selection_ran);
  EXPECT_TRUE(s.has_goal);
  EXPECT_STREQ(ToString(s.phase), "paused");
  state.Resume();
  s = state.Step(1.5, map_, Vec2(3.0, 2.0), {});
  EXPECT_EQ(s.reason, ReselectReason::kReached);
  state.Stop();
  s = state.Step(1.75, map_, far_, {});
  EXPECT_EQ(s.phase, ExplorationPhase::kStopped);
  EXPECT_EQ(s.stop_reason, StopReason::kStoppedByUser);
  EXPECT_FALSE(s.selection_ran);
  EXPECT_FALSE(s.has_goal);
  state.Resume();
  EXPECT_EQ(state.phase(), ExplorationPhase::kStopped);
  EXPECT_EQ(log_.selects, 2);
}

// A goal the map puts in the inflation band moves to the nearest cell reachable from the robot
// (brute force over the planning grid here) instead of failing.
TEST_F(ExplorationStateTest, GoalInTheInflationBandMovesToTheNearestReachableFreeCell) {
  ExplorationState state = Make({Goal(2.05, 2.05), Goal(1.0, 3.0)});
  ASSERT_TRUE(state.Step(1.0, map_, far_, {}).goal_changed);
  mapping::OccupancyGrid walled = map_;
  FillBox(&walled, 21, 15, 21, 25, kOccupied);  // a wall 0.1 m beside the goal
  ExplorationStep s = state.Step(1.25, walled, far_, {});
  EXPECT_FALSE(s.selection_ran);
  EXPECT_TRUE(s.goal_changed);
  EXPECT_TRUE(s.goal_moved);
  EXPECT_EQ(state.goals_moved(), 1);
  EXPECT_TRUE(log_.blacklisted.empty());
  EXPECT_EQ(state.goals_blacklisted(), 0);

  const planning::PlanningGrid grid = PlanningGridFromMap(walled, ExplorationConfig().inflation);
  const GridInfo& info = grid.info;
  const Cell moved = info.WorldToCell(s.goal);
  EXPECT_FALSE(grid.IsBlocked(moved));
  std::vector<std::uint8_t> reachable;
  ReachableCells(grid, info.WorldToCell(far_), &reachable);
  EXPECT_EQ(reachable[info.Index(moved)], 1);
  const Cell original = info.WorldToCell(Vec2(2.05, 2.05));
  const double moved_d = (moved - original).cast<double>().matrix().norm();
  EXPECT_LE(moved_d * info.resolution_m, ExplorationConfig().goal_move_radius_m);
  for (int i = 0; i < info.NumCells(); ++i) {
    if (!reachable[i]) continue;
    const double d = (info.CellOfIndex(i) - original).cast<double>().matrix().norm();
    ASSERT_GE(d, moved_d) << "a reachable cell nearer than the moved goal: " << i;
  }
  EXPECT_EQ(s.goal.x(), info.CellCenter(moved).x());
  // Held afterwards: the moved goal is free, nothing runs.
  EXPECT_FALSE(state.Step(1.5, walled, far_, {}).goal_changed);

  // The planner's "goal blocked" report for a goal the map now blocks also moves it.
  ExplorationState reported = Make({Goal(2.05, 2.05), Goal(1.0, 3.0)});
  ExplorationConfig off;
  off.goal_move_radius_m = 0.0;
  ExplorationState fails = Make({Goal(2.05, 2.05), Goal(1.0, 3.0)}, off);
  reported.Step(1.0, map_, far_, {});
  fails.Step(1.0, map_, far_, {});
  log_.blacklisted.clear();
  reported.ReportUnreachable();
  s = reported.Step(1.25, walled, far_, {});
  EXPECT_TRUE(s.goal_moved);
  EXPECT_FALSE(s.selection_ran);
  EXPECT_TRUE(log_.blacklisted.empty());
  // Off: the blocked goal stays until the planner reports it, then it is blacklisted.
  EXPECT_FALSE(fails.Step(1.25, walled, far_, {}).goal_changed);
  fails.ReportUnreachable();
  s = fails.Step(1.5, walled, far_, {});
  EXPECT_EQ(s.reason, ReselectReason::kUnreachable);
  EXPECT_EQ(log_.blacklisted.size(), 1u);
  EXPECT_EQ(fails.goals_moved(), 0);
}

TEST_F(ExplorationStateTest, GoalWithNoReachableCellNearbyIsBlacklisted) {
  ExplorationConfig config;
  config.goal_move_radius_m = 0.3;
  ExplorationState state = Make({Goal(2.05, 2.05), Goal(1.0, 3.0)}, config);
  state.Step(1.0, map_, far_, {});
  mapping::OccupancyGrid boxed = map_;
  FillBox(&boxed, 16, 16, 24, 24, kOccupied);  // the goal inside a 0.9 m box
  const ExplorationStep s = state.Step(1.25, boxed, far_, {});
  EXPECT_TRUE(s.selection_ran);
  EXPECT_EQ(s.reason, ReselectReason::kUnreachable);
  EXPECT_FALSE(s.goal_moved);
  ASSERT_EQ(log_.blacklisted.size(), 1u);
  EXPECT_EQ(log_.blacklisted[0], Vec2(2.05, 2.05));
  EXPECT_EQ(s.goal, Vec2(1.0, 3.0));
}

TEST(ExplorationStateStringsTest, Names) {
  EXPECT_STREQ(ToString(ExplorationPhase::kExploring), "exploring");
  EXPECT_STREQ(ToString(ExplorationPhase::kStopped), "stopped");
  EXPECT_STREQ(ToString(ReselectReason::kNone), "");
  EXPECT_STREQ(ToString(ReselectReason::kNoGoal), "no_goal");
  EXPECT_STREQ(ToString(ReselectReason::kReached), "reached");
  EXPECT_STREQ(ToString(ReselectReason::kGoalKnown), "goal_known");
  EXPECT_STREQ(ToString(ReselectReason::kUnreachable), "unreachable");
  EXPECT_STREQ(ToString(ReselectReason::kTimeout), "timeout");
}

TEST(ExplorationStateConfigTest, BadConfigsAndNullSelectorAreNamed) {
  ExplorationConfig config;
  EXPECT_TRUE(config.Validate().empty());
  config.reached_tolerance_m = 0.0;
  config.goal_timeout_s = -1.0;
  config.goal_timeout_speed_mps = 0.0;
  config.goal_known_radius_m = std::numeric_limits<double>::quiet_NaN();
  config.coverage_target = 1.5;
  config.time_limit_s = -2.0;
  config.empty_cycles_to_stop = 0;
  config.retry_period_s = std::numeric_limits<double>::infinity();
  config.goal_move_radius_m = -0.5;
  config.fallback.min_cluster_size = 0;
  config.inflation.robot_radius_m = -1.0;
  const ValidationErrors errors = config.Validate();
  const std::vector<std::string> fields = {
      "reached_tolerance_m", "goal_timeout_s", "goal_timeout_speed_mps", "goal_known_radius_m",
      "coverage_target",
      "time_limit_s", "empty_cycles_to_stop", "retry_period_s", "goal_move_radius_m = -0.5",
      "fallback.min_cluster_size = 0", "inflation: "};
  ASSERT_EQ(errors.size(), fields.size());
  for (size_t i = 0; i < fields.size(); ++i) {
    EXPECT_EQ(errors[i].rfind(fields[i], 0), 0u) << errors[i];
  }
  EXPECT_THROW(ExplorationState(MakeGoalSelector(GoalSelectorType::kEntropy), config),
               std::invalid_argument);
  try {
    ExplorationState state(nullptr, ExplorationConfig());
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("selector"), std::string::npos);
  }
}

TEST(ExplorationStateIntegrationTest, EntropySelectorInTheLoop) {
  // The corridor of the selector tests: known up to x = 4 m, unknown beyond.
  mapping::OccupancyGrid map = UnknownMap(60, 40);
  FillBox(&map, 0, 0, 39, 39, kOccupied);
  FillBox(&map, 1, 1, 39, 38, kFree);
  for (GoalSelectorType type : {GoalSelectorType::kEntropy, GoalSelectorType::kFrontier}) {
    ExplorationState state(MakeGoalSelector(type), ExplorationConfig());
    const ExplorationStep s = state.Step(1.0, map, Vec2(1.0, 2.0), {});
    ASSERT_TRUE(s.selection_ran) << ToString(type);
    ASSERT_TRUE(s.has_goal) << ToString(s.selection.status);
    EXPECT_NEAR(s.goal.x(), 4.0, 0.15) << ToString(type);
    EXPECT_TRUE(s.selection.plan.ok());
    EXPECT_EQ(state.selector().cycle(), 1);
  }
}

}  // namespace
}  // namespace entropy_explorer::exploration
