#include "entropy_explorer/core/exploration/entropy_gain_selector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "entropy_explorer/core/exploration/goal_selector_factory.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

using testing::FillBox;
using testing::kFree;
using testing::kOccupied;
using testing::MapFromRows;
using testing::ThinPlanning;
using testing::UnknownMap;


// H of a converged cell (|L| = 10), by the formula.
double ConvergedEntropy() {
  const double p = 1.0 / (1.0 + std::exp(-10.0));
  return -p * std::log(p) - (1.0 - p) * std::log(1.0 - p);
}

// 6 m x 1.1 m, 0.1 m cells: walls on rows 0 and 10 over the whole width; between them a known
// corridor x = 10..49, unknown x = 5..9 (45 cells; x = 0..4 is known wall) on the left and
// unknown x = 50..59 (90 cells) on the right. Frontier cells: columns 10 and 49. Inside the
// left wall a sealed unknown pocket (x = 0..2, y = 3..6) that no scan can ever reach.
mapping::OccupancyGrid Corridor() {
  mapping::OccupancyGrid map = UnknownMap(60, 11);
  FillBox(&map, 0, 0, 59, 0, kOccupied);
  FillBox(&map, 0, 10, 59, 10, kOccupied);
  FillBox(&map, 0, 1, 4, 9, kOccupied);
  FillBox(&map, 0, 3, 2, 6, 0.0f);
  FillBox(&map, 10, 1, 49, 9, kFree);
  return map;
}

// Gains of the corridor's frontier cells (10, y) and (49, y) for a 21 x 21 footprint, which
// spans all 11 rows. Only cells connected to the robot through cells not known occupied
// count: left, x = 0..20 holds 45 unknown and 11 x 9 known free such cells (the walls and the
// sealed pocket count nothing); right, x = 39..59, 90 unknown and 99 known free.
double LeftGain(double h) { return 45 * std::log(2.0) + 99 * h; }
double RightGain(double h) { return 90 * std::log(2.0) + 99 * h; }

TEST(EntropyGainSelectorTest, GainIsTheFootprintEntropySum) {
  const mapping::OccupancyGrid map = Corridor();
  EntropyGainSelectorConfig config;
  config.footprint_radius_m = 1.0;  // 21 x 21 cells: every row of the 11-row map
  EntropyGainSelector selector(config);
  ASSERT_TRUE(selector.Select(map, ThinPlanning(map), Vec2(2.05, 0.55), {}).ok());
  const double h = ConvergedEntropy();
  // The tolerance is the lookup table's 1e-6 per cell (EntropyOfLogOdds) plus float
  // summation, 1e-5 relative.
  const double left = LeftGain(h);
  const double right = RightGain(h);
  for (int y = 1; y <= 9; ++y) {
    EXPECT_NEAR(selector.gain().at<float>(y, 10), left, 1e-5 * left + 231e-6) << y;
    EXPECT_NEAR(selector.gain().at<float>(y, 49), right, 1e-5 * right + 231e-6) << y;
  }
}

TEST(EntropyGainSelectorTest, PathCostTradesGainAgainstDistance) {
  const mapping::OccupancyGrid map = Corridor();
  const planning::PlanningGrid planning_grid = ThinPlanning(map);
  const Vec2 robot(2.05, 0.55);  // cell (20, 5): 1.0 m to the left frontier, 2.9 m to the right
  const double h = ConvergedEntropy();
  const double left = LeftGain(h);
  const double right = RightGain(h);
  // Right wins while right exp(-l 2.9) > left exp(-l 1.0), i.e. below l* = ln(right/left) / 1.9.
  const double crossover = std::log(right / left) / 1.9;
  for (const double lambda : {0.05, 0.9 * crossover, 1.1 * crossover, 5.0}) {
    EntropyGainSelectorConfig config;
    config.footprint_radius_m = 1.0;
    config.path_cost_per_m = lambda;
    EntropyGainSelector selector(config);
    const SelectionResult r = selector.Select(map, planning_grid, robot, {});
    ASSERT_TRUE(r.ok()) << ToString(r.status);
    const bool expect_right = lambda < crossover;
    // Within a column every row has the same gain; the robot's row has the shortest path.
    EXPECT_EQ(r.goal_cell.matrix(), Cell(expect_right ? 49 : 10, 5).matrix()) << lambda;
    EXPECT_NEAR(r.terms.distance_m, expect_right ? 2.9 : 1.0, 1e-9);
    EXPECT_NEAR(r.terms.distance_m, r.plan.raw_length_m, 1e-9);
    const double gain = expect_right ? right : left;
    EXPECT_NEAR(r.terms.score, gain * std::exp(-lambda * r.terms.distance_m), 1e-4 * gain);
    EXPECT_NEAR(r.terms.gradient, gain / (std::log(2.0) * 21 * 21), 1e-5);
    EXPECT_EQ(r.cluster_size, 9);
    EXPECT_EQ(r.terms.visit, 0.0);
    EXPECT_EQ(r.terms.beacon_term, 0.0);
  }
}

TEST(EntropyGainSelectorTest, CommitBonusKeepsThePreviousFrontier) {
  const mapping::OccupancyGrid map = Corridor();
  const planning::PlanningGrid planning_grid = ThinPlanning(map);
  const Vec2 robot(3.05, 0.55);
  const double h = ConvergedEntropy();
  const double left = LeftGain(h);
  const double right = RightGain(h);
  EntropyGainSelectorConfig config;
  config.footprint_radius_m = 1.0;
  config.path_cost_per_m = 0.0;  // gain alone: the right frontier wins, by right / left ~ 1.9
  config.commit_radius_m = 1.0;
  config.commit_bonus = 1.2 * right / left;
  config.search.blacklist_duration_cycles = 1;
  config.search.blacklist_radius_m = 1.0;
  // The right frontier is blacklisted for the first cycle, so the first goal is on the left;
  // in the second cycle the bonus holds the goal there against the larger right gain.
  EntropyGainSelector committed(config);
  committed.Blacklist(Vec2(4.95, 0.55));
  const SelectionResult first = committed.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(first.goal_cell.x(), 10);
  const SelectionResult second = committed.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second.goal_cell.x(), 10);
  EXPECT_NEAR(second.terms.score, config.commit_bonus * left, 1e-4 * config.commit_bonus * left);
  // Without the bonus the second goal is on the right.
  config.commit_bonus = 1.0;
  EntropyGainSelector uncommitted(config);
  uncommitted.Blacklist(Vec2(4.95, 0.55));
  ASSERT_EQ(uncommitted.Select(map, planning_grid, robot, {}).goal_cell.x(), 10);
  const SelectionResult free_choice = uncommitted.Select(map, planning_grid, robot, {});
  EXPECT_EQ(free_choice.goal_cell.x(), 49);
  EXPECT_NEAR(free_choice.terms.score, right, 1e-4 * right);
}

TEST(EntropyGainSelectorTest, UnreachableAndSmallFrontiersAreIgnored) {
  // A room (x = 1..18, y = 1..8) with a 6-cell gap in its right wall (x = 19, y = 2..7) and a
  // 3-cell gap in its top wall (x = 9..11, y = 9). Inside it a walled enclosure (x = 3..9,
  // y = 2..7) holds a free ring around an unknown core (x = 5..7, y = 4..5): 14 frontier
  // cells the robot cannot reach.
  mapping::OccupancyGrid map = UnknownMap(26, 14);
  FillBox(&map, 0, 0, 19, 9, kOccupied);
  FillBox(&map, 1, 1, 18, 8, kFree);
  FillBox(&map, 19, 2, 19, 7, kFree);
  FillBox(&map, 9, 9, 11, 9, kFree);
  FillBox(&map, 3, 2, 9, 7, kOccupied);
  FillBox(&map, 4, 3, 8, 6, kFree);
  FillBox(&map, 5, 4, 7, 5, 0.0f);
  EntropyGainSelectorConfig config;
  config.footprint_radius_m = 0.3;
  config.path_cost_per_m = 0.0;  // gain alone: the enclosure's core would win if reachable
  config.min_cluster_size = 4;
  config.min_distance_m = 0.0;  // the gap is 0.4 m from the robot
  EntropyGainSelector selector(config);
  const SelectionResult r = selector.Select(map, ThinPlanning(map), Vec2(1.55, 0.55), {});
  ASSERT_TRUE(r.ok()) << ToString(r.status);
  EXPECT_EQ(r.goal_cell.x(), 19);
  EXPECT_EQ(r.cluster_size, 6);
  std::vector<std::uint8_t> mask;
  FrontierMask(map, &mask);
  int ring = 0;
  for (int y = 3; y <= 6; ++y) {
    for (int x = 4; x <= 8; ++x) ring += mask[map.info().Index(Cell(x, y))];
  }
  EXPECT_EQ(ring, 14);         // they are frontier cells, just not reachable
  EXPECT_EQ(r.candidates, 4);  // (19, 3..6): (19, 2) and (19, 7) are in the walls' inflation
}

TEST(EntropyGainSelectorTest, NothingLeftMeansNoCandidates) {
  mapping::OccupancyGrid map = UnknownMap(20, 20);
  FillBox(&map, 0, 0, 19, 19, kFree);
  EntropyGainSelector selector;
  const SelectionResult known = selector.Select(map, ThinPlanning(map), Vec2(1.0, 1.0), {});
  EXPECT_EQ(known.status, SelectionStatus::kNoCandidates);
  EXPECT_EQ(known.stop_reason, StopReason::kNoCandidates);
  const mapping::OccupancyGrid unknown = UnknownMap(20, 20);  // no known free cell
  EXPECT_EQ(selector.Select(unknown, ThinPlanning(unknown), Vec2(1.0, 1.0), {}).status,
            SelectionStatus::kNoCandidates);
  EXPECT_EQ(selector.cycle(), 2);
}

TEST(EntropyGainSelectorTest, RobotOutsideOrBlockedAndGridMismatch) {
  const mapping::OccupancyGrid map = Corridor();
  EntropyGainSelector selector;
  EXPECT_EQ(selector.Select(map, ThinPlanning(map), Vec2(-3.0, 0.5), {}).status,
            SelectionStatus::kRobotOutsideMap);
  EXPECT_EQ(selector.Select(map, ThinPlanning(map), Vec2(std::nan(""), 0.5), {}).status,
            SelectionStatus::kRobotOutsideMap);
  mapping::OccupancyGrid solid = UnknownMap(20, 20);
  FillBox(&solid, 0, 0, 19, 19, kOccupied);
  EXPECT_EQ(selector.Select(solid, ThinPlanning(solid), Vec2(1.0, 1.0), {}).status,
            SelectionStatus::kRobotBlocked);
  const mapping::OccupancyGrid other = UnknownMap(10, 10);
  EXPECT_THROW(selector.Select(map, ThinPlanning(other), Vec2(2.0, 0.5), {}), std::invalid_argument);
}

TEST(EntropyGainSelectorTest, DeterministicAcrossInstances) {
  const mapping::OccupancyGrid map = Corridor();
  const planning::PlanningGrid planning_grid = ThinPlanning(map);
  EntropyGainSelector a;
  EntropyGainSelector b;
  for (double x : {1.55, 2.55, 3.55}) {
    const SelectionResult ra = a.Select(map, planning_grid, Vec2(x, 0.55), {});
    const SelectionResult rb = b.Select(map, planning_grid, Vec2(x, 0.55), {});
    EXPECT_EQ(ra.goal_cell.matrix(), rb.goal_cell.matrix());
    EXPECT_EQ(ra.terms.score, rb.terms.score);
  }
}

TEST(EntropyGainSelectorTest, FactoryMakesIt) {
  EXPECT_EQ(ParseGoalSelectorType("entropy_gain"), GoalSelectorType::kEntropyGain);
  EXPECT_STREQ(ToString(GoalSelectorType::kEntropyGain), "entropy_gain");
  const std::unique_ptr<GoalSelector> selector = MakeGoalSelector(GoalSelectorType::kEntropyGain);
  ASSERT_TRUE(selector);
  EXPECT_STREQ(selector->name(), "entropy_gain");
  EntropyGainSelectorConfig bad;
  bad.path_cost_per_m = -1.0;
  EXPECT_THROW(MakeGoalSelector(GoalSelectorType::kEntropyGain, {}, {}, bad),
               std::invalid_argument);
  EXPECT_NO_THROW(MakeGoalSelector(GoalSelectorType::kEntropy, {}, {}, bad));
}

TEST(EntropyGainSelectorTest, BadConfigsAreNamed) {
  EntropyGainSelectorConfig config;
  EXPECT_TRUE(config.Validate().empty());
  config.footprint_radius_m = 0.0;
  config.path_cost_per_m = std::numeric_limits<double>::quiet_NaN();
  config.min_distance_m = -1.0;
  config.min_cluster_size = 0;
  config.commit_radius_m = std::numeric_limits<double>::infinity();
  config.commit_bonus = 0.5;
  config.search.max_plans_per_cycle = 0;
  const ValidationErrors errors = config.Validate();
  const std::vector<std::string> fields = {
      "footprint_radius_m",        "path_cost_per_m", "min_distance_m",
      "min_cluster_size",          "commit_radius_m", "commit_bonus",
      "search.max_plans_per_cycle"};
  testing::ExpectOneErrorPerField(errors, fields);
  try {
    EntropyGainSelector selector(config);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("commit_bonus"), std::string::npos);
  }
}

}  // namespace
}  // namespace entropy_explorer::exploration
