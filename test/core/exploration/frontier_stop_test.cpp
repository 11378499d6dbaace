// Exploration ends with no_candidates when no frontier is reachable, even though the report's
// entropy gradient never vanishes while some observed cells remain uncertain.
#include <gtest/gtest.h>

#include "entropy_explorer/core/exploration/exploration_state.h"
#include "entropy_explorer/core/exploration/goal_selector_factory.h"

namespace entropy_explorer::exploration {
namespace {

// 6 x 6 m at 0.1 m inside a wall ring, all observed free and well known except a 1 x 1 m patch:
// either observed only once (L = l_free, P = 0.4: uncertain but known, no frontier) or never
// observed (unknown, a reachable frontier).
mapping::OccupancyGrid MapWithPatch(bool patch_unknown) {
  GridInfo info;
  info.width = 60;
  info.height = 60;
  info.resolution_m = 0.1;
  mapping::OccupancyGrid map(info);
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 60; ++x) {
      const bool outer = x == 0 || y == 0 || x == 59 || y == 59;
      const bool patch = x >= 30 && x < 40 && y >= 30 && y < 40;
      float l = -3.0f;
      if (outer) l = 5.0f;
      if (patch) l = patch_unknown ? 0.0f : -0.4f;
      map.SetLogOdds(Cell(x, y), l);
    }
  }
  return map;
}

ExplorationState MakeState() {
  ExplorationConfig config;
  config.retry_period_s = 1.0;
  config.empty_cycles_to_stop = 3;
  config.min_reachable_frontier_cells = 5;
  return ExplorationState(MakeGoalSelector(GoalSelectorType::kEntropy), config);
}

TEST(FrontierStop, OnlyUncertainKnownCellsLeftEndsExplorationWithNoCandidates) {
  ExplorationState state = MakeState();
  const mapping::OccupancyGrid map = MapWithPatch(false);
  for (int k = 0; k < 40 && state.phase() != ExplorationPhase::kStopped; ++k) {
    state.Step(0.1 * k, map, Vec2(1.5, 1.5), {});
  }
  EXPECT_EQ(state.phase(), ExplorationPhase::kStopped);
  EXPECT_EQ(state.stop_reason(), StopReason::kNoCandidates);
  EXPECT_EQ(state.goals_selected(), 0) << "nothing is left that a sensor has not seen";
}

TEST(FrontierStop, ReachableFrontierKeepsExploring) {
  ExplorationState state = MakeState();
  const mapping::OccupancyGrid map = MapWithPatch(true);
  for (int k = 0; k < 40; ++k) state.Step(0.1 * k, map, Vec2(1.5, 1.5), {});
  EXPECT_NE(state.phase(), ExplorationPhase::kStopped);
  EXPECT_GE(state.goals_selected(), 1);
}

TEST(FrontierStop, OffMeansTheSelectorAloneDecides) {
  ExplorationConfig config;
  config.min_reachable_frontier_cells = 0;
  ExplorationState state(MakeGoalSelector(GoalSelectorType::kEntropy), config);
  const mapping::OccupancyGrid map = MapWithPatch(false);
  for (int k = 0; k < 40; ++k) state.Step(0.1 * k, map, Vec2(1.5, 1.5), {});
  EXPECT_NE(state.phase(), ExplorationPhase::kStopped)
      << "the report's selector keeps scoring the uncertain patch's gradient";
  EXPECT_GE(state.goals_selected(), 1);
  ExplorationConfig bad;
  bad.min_reachable_frontier_cells = -1;
  EXPECT_FALSE(bad.Validate().empty());
}

}  // namespace
}  // namespace entropy_explorer::exploration
