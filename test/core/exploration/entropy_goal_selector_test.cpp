#include "entropy_explorer/core/exploration/entropy_goal_selector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <limits>
#include <random>
#include <utility>
#include <vector>
#include <stdexcept>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/exploration/planning_grid_cache.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

using testing::FillBox;
using testing::kFree;
using testing::kOccupied;
using testing::UnknownMap;

planning::PlanningGrid Planning(const mapping::OccupancyGrid& map) {
  return PlanningGridFromMap(map, planning::InflationConfig());
}

// 6 m x 4 m corridor, walls on the border; known for x < 4 m (columns 0..39), unknown beyond.
mapping::OccupancyGrid Corridor() {
  mapping::OccupancyGrid map = UnknownMap(60, 40);
  FillBox(&map, 0, 0, 39, 39, kOccupied);
  FillBox(&map, 1, 1, 39, 38, kFree);
  return map;
}

// 8 m x 5 m. Room A (x < 5 m) is known, with a 1 m door at x = 5 m, y in [2, 3] m, into
// unknown space. Inside room A a closed pocket (walls x in [2.0, 3.3], y in [3.0, 4.3]) has an
// unknown interior: close to the robot and high in gradient, but not reachable.
mapping::OccupancyGrid RoomWithPocket() {
  mapping::OccupancyGrid map = UnknownMap(80, 50);
  FillBox(&map, 0, 0, 50, 49, kOccupied);
  FillBox(&map, 1, 1, 49, 48, kFree);
  FillBox(&map, 50, 20, 50, 29, kFree);
  FillBox(&map, 20, 30, 32, 42, kOccupied);
  FillBox(&map, 21, 31, 31, 41, 0.0f);
  return map;
}

bool InPocket(const Vec2& p) { return p.x() > 1.9 && p.x() < 3.4 && p.y() > 2.9 && p.y() < 4.4; }
bool AtDoor(const Vec2& p) { return p.x() > 4.6 && p.x() < 5.5 && p.y() > 1.8 && p.y() < 3.2; }

TEST(EntropyGoalSelectorTest, SingleFrontierGoalLandsOnIt) {
  const mapping::OccupancyGrid map = Corridor();
  EntropyGoalSelector selector;
  const Vec2 robot(1.0, 2.0);
  const SelectionResult r = selector.Select(map, Planning(map), robot, {});
  ASSERT_EQ(r.status, SelectionStatus::kOk) << ToString(r.status);
  EXPECT_EQ(r.stop_reason, StopReason::kNone);
  // G peaks on the two columns either side of the edge at x = 4.0 m; the nearest points of
  // the edge are straight ahead (s = G / d).
  EXPECT_NEAR(r.goal.x(), 4.0, 0.15);
  EXPECT_NEAR(r.goal.y(), 2.0, 0.3);
  EXPECT_NEAR(r.terms.gradient, 1.0, 1e-6);
  EXPECT_NEAR(r.terms.distance_m, (r.goal - robot).norm(), 1e-12);
  EXPECT_EQ(r.plans_tried, 1);
  ASSERT_TRUE(r.plan.ok());
  EXPECT_EQ(r.plan.cells.back().matrix(), r.goal_cell.matrix());
  EXPECT_EQ(r.plan.cells.front().matrix(), map.info().WorldToCell(robot).matrix());
  EXPECT_EQ(selector.cycle(), 1);
}

TEST(EntropyGoalSelectorTest, RoomBehindWallGoalIsTheReachableOpening) {
  const mapping::OccupancyGrid map = RoomWithPocket();
  const planning::PlanningGrid planning_grid = Planning(map);
  const Vec2 robot(1.2, 2.0);

  // Without reachability the pocket is the best-scoring region: the trap is real.
  EntropyGoalSelectorConfig report;
  report.search.reachability_prefilter = false;
  report.search.max_plans_per_cycle = 100;
  EntropyGoalSelector unfiltered(report);
  const EntropyRanking ranking = unfiltered.Rank(map, planning_grid, robot, {});
  ASSERT_EQ(ranking.status, SelectionStatus::kOk);
  EXPECT_TRUE(InPocket(map.info().CellCenter(ranking.candidates.front().cell)));

  EntropyGoalSelector selector;
  const SelectionResult r = selector.Select(map, planning_grid, robot, {});
  ASSERT_EQ(r.status, SelectionStatus::kOk) << ToString(r.status);
  EXPECT_TRUE(AtDoor(r.goal)) << r.goal.transpose();
  EXPECT_EQ(r.plans_tried, 1);
  EXPECT_EQ(r.blacklisted, 0);
}

TEST(EntropyGoalSelectorTest, UnreachableCandidatesAreBlacklistedAndTheNextIsChosen) {
  const mapping::OccupancyGrid map = RoomWithPocket();
  const planning::PlanningGrid planning_grid = Planning(map);
  const Vec2 robot(1.2, 2.0);
  EntropyGoalSelectorConfig config;
  config.search.reachability_prefilter = false;  // the report's way: A* finds out
  config.search.max_plans_per_cycle = 100;
  EntropyGoalSelector selector(config);
  const SelectionResult first = selector.Select(map, planning_grid, robot, {});
  ASSERT_EQ(first.status, SelectionStatus::kOk) << ToString(first.status);
  EXPECT_TRUE(AtDoor(first.goal)) << first.goal.transpose();
  EXPECT_GT(first.blacklisted, 0);
  EXPECT_EQ(first.plans_tried, first.blacklisted + 1);

  // The next cycle skips the blacklisted pocket without planning to it again.
  const SelectionResult second = selector.Select(map, planning_grid, robot, {});
  ASSERT_EQ(second.status, SelectionStatus::kOk);
  EXPECT_EQ(second.blacklisted, 0);
  EXPECT_EQ(second.plans_tried, 1);
  EXPECT_EQ(second.goal_cell.matrix(), first.goal_cell.matrix());

  // With a budget smaller than the number of pocket candidates, the cycle ends without a goal
  // but says why, and the blacklist carries the progress to the next cycle.
  config.search.max_plans_per_cycle = 1;
  EntropyGoalSelector small_budget(config);
  const SelectionResult none = small_budget.Select(map, planning_grid, robot, {});
  EXPECT_EQ(none.status, SelectionStatus::kNoReachableCandidate);
  EXPECT_EQ(none.stop_reason, StopReason::kNone);
  EXPECT_EQ(none.blacklisted, 1);
  SelectionResult later;
  for (int i = 0; i < 60 && !later.ok(); ++i)
    later = small_budget.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(later.ok());
  EXPECT_TRUE(AtDoor(later.goal)) << later.goal.transpose();
}

TEST(EntropyGoalSelectorTest, AllKnownOrAllUnknownMapHasNoCandidates) {
  mapping::OccupancyGrid known = UnknownMap(50, 40);
  FillBox(&known, 0, 0, 49, 39, kOccupied);
  FillBox(&known, 1, 1, 48, 38, kFree);
  FillBox(&known, 20, 10, 25, 30, kOccupied);
  EntropyGoalSelector selector;
  const SelectionResult r = selector.Select(known, Planning(known), Vec2(1.0, 1.0), {});
  EXPECT_EQ(r.status, SelectionStatus::kNoCandidates);
  EXPECT_EQ(r.stop_reason, StopReason::kNoCandidates);
  EXPECT_EQ(r.candidates, 0);
  EXPECT_STREQ(ToString(r.stop_reason), "no_candidates");

  const mapping::OccupancyGrid unknown = UnknownMap(50, 40);
  EXPECT_EQ(selector.Select(unknown, Planning(unknown), Vec2(2.0, 2.0), {}).status,
            SelectionStatus::kNoCandidates);
}

TEST(EntropyGoalSelectorTest, VisitMemoryDecaysByTheFactorPerCycle) {
  const mapping::OccupancyGrid map = Corridor();
  const planning::PlanningGrid planning_grid = Planning(map);
  EntropyGoalSelector selector;
  const Vec2 a(1.0, 2.0);
  const Vec2 b(3.0, 2.0);  // 2 m away: outside the 1 m visit disc
  selector.Select(map, planning_grid, a, {});
  const Cell ca = map.info().WorldToCell(a);
  EXPECT_EQ(selector.visits().at<float>(ca.y(), ca.x()), 1.0f);
  const int n = 10;
  for (int i = 0; i < n; ++i) selector.Select(map, planning_grid, b, {});
  // Float products of n factors: relative rounding ~n * 6e-8.
  EXPECT_NEAR(selector.visits().at<float>(ca.y(), ca.x()), std::pow(0.995, n), 1e-6);
  const Cell cb = map.info().WorldToCell(b);
  EXPECT_EQ(selector.visits().at<float>(cb.y(), cb.x()), 1.0f);
  // The disc: a cell whose centre is 1.05 m from b was not marked, one at 0.95 m was.
  // Cell centres are offset by (0.05, 0.05) from b: 9 cells right is 0.951 m, 10 is 1.051 m.
  EXPECT_EQ(selector.visits().at<float>(cb.y(), cb.x() + 9), 1.0f);
  EXPECT_LT(selector.visits().at<float>(cb.y(), cb.x() + 10), 1.0f);
}

TEST(EntropyGoalSelectorTest, VisitMemoryFollowsGridGrowth) {
  mapping::OccupancyGrid map = Corridor();
  EntropyGoalSelector selector;
  const Vec2 a(1.0, 2.0);
  selector.Select(map, Planning(map), a, {});
  ASSERT_TRUE(map.GrowToContain(Vec2(-2.0, -1.0), Vec2(6.0, 4.0)));
  ASSERT_NE(map.info().origin.x(), 0.0);
  selector.Select(map, Planning(map), Vec2(3.0, 2.0), {});
  const Cell ca = map.info().WorldToCell(a);
  EXPECT_EQ(selector.visit_info().origin, map.info().origin);
  EXPECT_NEAR(selector.visits().at<float>(ca.y(), ca.x()), 0.995, 1e-7);
}

TEST(EntropyGoalSelectorTest, VisitedFrontierIsPenalised) {
  // A 2 m wide corridor unknown at both ends: left edge at x = 1 m, right edge at x = 5 m.
  mapping::OccupancyGrid map = UnknownMap(60, 20);
  FillBox(&map, 10, 0, 49, 19, kOccupied);
  FillBox(&map, 10, 1, 49, 18, kFree);
  const planning::PlanningGrid planning_grid = Planning(map);
  const Vec2 robot(2.8, 1.0);  // nearer the left edge
  EntropyGoalSelector fresh;
  EXPECT_LT(fresh.Select(map, planning_grid, robot, {}).goal.x(), 1.5);

  EntropyGoalSelector selector;
  // Visits the left edge: every cell of its two peak columns is within 1 m of (1.3, 1.0).
  selector.Select(map, planning_grid, Vec2(1.3, 1.0), {});
  const SelectionResult r = selector.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r.goal.x(), 4.5);  // left score x (1 - 0.8 V) with V ~ 1: the right edge wins
  EXPECT_EQ(r.terms.visit, 0.0);
}

TEST(EntropyGoalSelectorTest, ScoreTermsMatchAHandComputation) {
  EntropyGoalSelector selector;
  // d = |(3,4) - (0,0)| = 5; Omega = 1/|(3,5)-(3,4)| + 1/|(6,8)-(3,4)| = 1 + 1/5 = 1.2;
  // s = 1.0 (0.6 / 5) (1 - 0.8 * 0.5) + 0.05 * 1.2 = 0.072 + 0.06 = 0.132.
  const GoalScore t =
      selector.Score(0.6, 0.5, Vec2(3.0, 4.0), Vec2(0.0, 0.0), {Vec2(3.0, 5.0), Vec2(6.0, 8.0)});
  EXPECT_DOUBLE_EQ(t.distance_m, 5.0);
  EXPECT_DOUBLE_EQ(t.beacon_term, 1.2);
  EXPECT_NEAR(t.score, 0.132, 1e-15);
  EXPECT_EQ(t.gradient, 0.6);
  EXPECT_EQ(t.visit, 0.5);
  // A beacon on the cell counts at the floor distance 0.1 m.
  EXPECT_DOUBLE_EQ(selector.Score(0.0, 0.0, Vec2(1, 1), Vec2(0, 0), {Vec2(1, 1)}).beacon_term,
                   10.0);

  // The ranked candidates carry exactly these terms, from the layers and the visit grid.
  const mapping::OccupancyGrid map = Corridor();
  const Vec2 robot(1.0, 2.0);
  const std::vector<Vec2> beacons = {Vec2(2.0, 3.0), Vec2(5.0, 1.0)};
  selector.UpdateVisits(map.info(), Vec2(3.3, 2.0));
  const EntropyRanking ranking = selector.Rank(map, Planning(map), robot, beacons);
  ASSERT_EQ(ranking.status, SelectionStatus::kOk);
  int checked = 0;
  for (const EntropyCandidate& c : ranking.candidates) {
    const Vec2 p = map.info().CellCenter(c.cell);
    const double g = selector.layers().gradient.at<float>(c.cell.y(), c.cell.x());
    const double v = selector.visits().at<float>(c.cell.y(), c.cell.x());
    const double d = std::hypot(p.x() - 1.0, p.y() - 2.0);
    const double omega =
        1.0 / std::hypot(p.x() - 2.0, p.y() - 3.0) + 1.0 / std::hypot(p.x() - 5.0, p.y() - 1.0);
    const double s = 1.0 * (g / d) * (1.0 - 0.8 * v) + 0.05 * omega;
    ASSERT_EQ(c.terms.gradient, g);
    ASSERT_EQ(c.terms.visit, v);
    ASSERT_NEAR(c.terms.distance_m, d, 1e-12);
    ASSERT_NEAR(c.terms.beacon_term, omega, 1e-12);
    ASSERT_NEAR(c.terms.score, s, 1e-12);
    ASSERT_FLOAT_EQ(selector.scores().at<float>(c.cell.y(), c.cell.x()), static_cast<float>(s));
    if (v > 0.0 && v < 1.0) ADD_FAILURE() << "visit values are 0 or 1 after one update";
    checked += v > 0.0 ? 1 : 0;
  }
  EXPECT_GT(checked, 0);  // some candidates are inside the visited disc
  for (size_t i = 1; i < ranking.candidates.size(); ++i) {
    ASSERT_GE(ranking.candidates[i - 1].terms.score, ranking.candidates[i].terms.score);
  }
}

TEST(EntropyGoalSelectorTest, BeaconTermRaisesTheScoreNearBeacons) {
  mapping::OccupancyGrid map = UnknownMap(60, 40);
  FillBox(&map, 10, 0, 49, 39, kOccupied);
  FillBox(&map, 10, 1, 49, 38, kFree);
  const planning::PlanningGrid planning_grid = Planning(map);
  const Vec2 robot(2.8, 2.0);
  EntropyGoalSelector plain;
  const SelectionResult without = plain.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(without.ok());
  EXPECT_LT(without.goal.x(), 1.5);
  EXPECT_EQ(without.terms.beacon_term, 0.0);

  const Vec2 beacon(5.0, 2.0);
  EntropyGoalSelector with_beacon;
  const SelectionResult with = with_beacon.Select(map, planning_grid, robot, {beacon});
  ASSERT_TRUE(with.ok());
  EXPECT_GT(with.goal.x(), 4.5);
  EXPECT_LT((with.goal - beacon).norm(), 0.5);
  EXPECT_GT(with.terms.beacon_term, 2.0);
  // The same cell scores higher with the beacon than without it, by w_beacon * Omega.
  const double g = with.terms.gradient;
  const GoalScore a = plain.Score(g, 0.0, with.goal, robot, {});
  const GoalScore b = plain.Score(g, 0.0, with.goal, robot, {beacon});
  EXPECT_NEAR(b.score - a.score, 0.05 * b.beacon_term, 1e-12);
}

TEST(EntropyGoalSelectorTest, FiltersHold) {
  // Walls of intermediate certainty next to unknown space have a gradient but P > 0.7.
  mapping::OccupancyGrid map = Corridor();
  FillBox(&map, 20, 39, 59, 39, 1.0f);  // P = 0.731
  FillBox(&map, 39, 1, 39, 38, -0.4f);  // a barely observed edge column
  EntropyGoalSelectorConfig config;
  config.top_k = 0;
  EntropyGoalSelector selector(config);
  const Vec2 robot(3.5, 2.0);
  const EntropyRanking ranking = selector.Rank(map, Planning(map), robot, {});
  ASSERT_EQ(ranking.status, SelectionStatus::kOk);
  for (const EntropyCandidate& c : ranking.candidates) {
    EXPECT_LE(map.Probability(c.cell), 0.7);
    EXPECT_GE(c.terms.distance_m, 0.5);
    EXPECT_LE(c.terms.distance_m, 12.0);
    EXPECT_GT(c.terms.gradient, 0.0);
  }

  config.top_k = 3;
  EntropyGoalSelector top3(config);
  const EntropyRanking three = top3.Rank(map, Planning(map), robot, {});
  ASSERT_EQ(three.candidates.size(), 3u);
  // They are the three highest-G eligible cells of the unlimited ranking.
  std::vector<double> all_g;
  for (const EntropyCandidate& c : ranking.candidates) all_g.push_back(c.terms.gradient);
  std::sort(all_g.rbegin(), all_g.rend());
  for (const EntropyCandidate& c : three.candidates) EXPECT_GE(c.terms.gradient, all_g[2]);

  config.top_k = 500;
  config.max_distance_m = 1.0;  // the edge is 2+ m away
  config.wider_max_distance_m = 0.0;
  EntropyGoalSelector near_only(config);
  EXPECT_EQ(near_only.Select(Corridor(), Planning(Corridor()), Vec2(1.0, 2.0), {}).status,
            SelectionStatus::kNoCandidates);
  // The wider window (2 m) reaches it.
  config.wider_max_distance_m = 3.5;
  EntropyGoalSelector wider(config);
  const SelectionResult r = wider.Select(Corridor(), Planning(Corridor()), Vec2(1.0, 2.0), {});
  ASSERT_TRUE(r.ok()) << ToString(r.status);
  EXPECT_EQ(r.source, SelectionSource::kWiderWindow);
  EXPECT_LE(r.terms.distance_m, 3.5);
}

// top_k keeps exactly the k best cells by G (ties by lower index) of the unlimited ranking,
// for k below, at and above the number of eligible cells, on a noisy map whose G values
// crowd the histogram bins the selection uses.
TEST(EntropyGoalSelectorTest, TopKIsExactlyTheBestKOfTheUnlimitedRanking) {
  mapping::OccupancyGrid map = UnknownMap(80, 60);
  std::mt19937_64 rng(DeriveSeed(4, "top_k_test"));
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 50; ++x) {
      map.SetLogOdds(Cell(x, y), static_cast<float>(-8.0 * NormalSampler::Uniform(rng)));
    }
  }
  const Vec2 robot(2.5, 3.0);
  EntropyGoalSelectorConfig config;
  config.top_k = 0;
  EntropyGoalSelector unlimited(config);
  const EntropyRanking all = unlimited.Rank(map, Planning(map), robot, {});
  ASSERT_GT(all.candidates.size(), 1000u);
  std::vector<std::pair<double, int>> best;  // (-G, index): ascending = best first
  for (const EntropyCandidate& c : all.candidates) best.push_back({-c.terms.gradient, c.index});
  std::sort(best.begin(), best.end());
  for (int k : {1, 7, 500, 999, static_cast<int>(all.candidates.size()),
                static_cast<int>(all.candidates.size()) + 10}) {
    config.top_k = k;
    EntropyGoalSelector limited(config);
    const EntropyRanking some = limited.Rank(map, Planning(map), robot, {});
    const size_t expected = std::min<size_t>(static_cast<size_t>(k), best.size());
    ASSERT_EQ(some.candidates.size(), expected) << k;
    std::vector<int> got;
    for (const EntropyCandidate& c : some.candidates) got.push_back(c.index);
    std::vector<int> want;
    for (size_t i = 0; i < expected; ++i) want.push_back(best[i].second);
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want) << "top_k " << k;
  }
}

// Rank starts listing candidates at a guess from the previous cycle; the ranking must not
// depend on it: a selector that ranked another map first (its guess too high or too low for
// the new one) gives the same candidates as a fresh selector.
TEST(EntropyGoalSelectorTest, TopKDoesNotDependOnThePreviousCycle) {
  std::mt19937_64 rng(DeriveSeed(6, "top_k_history_test"));
  auto noisy_map = [&](double scale) {
    mapping::OccupancyGrid map = UnknownMap(80, 60);
    for (int y = 0; y < 60; ++y) {
      for (int x = 0; x < 50; ++x) {
        map.SetLogOdds(Cell(x, y), static_cast<float>(-scale * NormalSampler::Uniform(rng)));
      }
    }
    return map;
  };
  const Vec2 robot(2.5, 3.0);
  // Rough, then smooth (lower G values overall), then rough again.
  const std::vector<mapping::OccupancyGrid> maps = {noisy_map(8.0), noisy_map(0.5),
                                                    noisy_map(8.0)};
  for (int k : {5, 500}) {
    EntropyGoalSelectorConfig config;
    config.top_k = k;
    EntropyGoalSelector reused(config);
    for (size_t i = 0; i < maps.size(); ++i) {
      EntropyGoalSelector fresh(config);
      const EntropyRanking a = reused.Rank(maps[i], Planning(maps[i]), robot, {});
      const EntropyRanking b = fresh.Rank(maps[i], Planning(maps[i]), robot, {});
      ASSERT_EQ(a.candidates.size(), b.candidates.size()) << "k " << k << " map " << i;
      for (size_t j = 0; j < a.candidates.size(); ++j) {
        EXPECT_EQ(a.candidates[j].index, b.candidates[j].index) << "k " << k << " map " << i;
      }
    }
  }
}

TEST(EntropyGoalSelectorTest, ExternalBlacklistExpiresAfterItsDuration) {
  const mapping::OccupancyGrid map = Corridor();
  const planning::PlanningGrid planning_grid = Planning(map);
  EntropyGoalSelectorConfig config;
  config.search.blacklist_duration_cycles = 2;
  EntropyGoalSelector selector(config);
  const Vec2 robot(1.0, 2.0);
  const SelectionResult g1 = selector.Select(map, planning_grid, robot, {});
  ASSERT_TRUE(g1.ok());
  selector.Blacklist(g1.goal);
  for (int i = 0; i < 2; ++i) {
    const SelectionResult other = selector.Select(map, planning_grid, robot, {});
    ASSERT_TRUE(other.ok());
    EXPECT_GT((other.goal - g1.goal).norm(), config.search.blacklist_radius_m);
  }
  const SelectionResult back = selector.Select(map, planning_grid, robot, {});
  EXPECT_EQ(back.goal_cell.matrix(), g1.goal_cell.matrix());
}

TEST(EntropyGoalSelectorTest, DeterministicAcrossInstances) {
  const mapping::OccupancyGrid map = RoomWithPocket();
  const planning::PlanningGrid planning_grid = Planning(map);
  EntropyGoalSelector a;
  EntropyGoalSelector b;
  for (const Vec2& robot : {Vec2(1.2, 2.0), Vec2(3.0, 1.5), Vec2(4.0, 3.0), Vec2(1.2, 2.0)}) {
    const SelectionResult ra = a.Select(map, planning_grid, robot, {Vec2(4.0, 4.0)});
    const SelectionResult rb = b.Select(map, planning_grid, robot, {Vec2(4.0, 4.0)});
    ASSERT_EQ(ra.status, rb.status);
    EXPECT_EQ(ra.goal_cell.matrix(), rb.goal_cell.matrix());
    EXPECT_EQ(ra.terms.score, rb.terms.score);
    EXPECT_EQ(ra.plan.path_m, rb.plan.path_m);
  }
}

TEST(EntropyGoalSelectorTest, RobotOutsideOrBlocked) {
  const mapping::OccupancyGrid map = RoomWithPocket();
  const planning::PlanningGrid planning_grid = Planning(map);
  EntropyGoalSelector selector;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(selector.Select(map, planning_grid, Vec2(-1.0, 2.0), {}).status,
            SelectionStatus::kRobotOutsideMap);
  EXPECT_EQ(selector.Select(map, planning_grid, Vec2(nan, 2.0), {}).status,
            SelectionStatus::kRobotOutsideMap);
  EXPECT_EQ(selector.Select(map, planning_grid, Vec2(1e300, 2.0), {}).status,
            SelectionStatus::kRobotOutsideMap);
  // The centre of a 1.4 m solid block: the nearest free cell is ~1 m away, beyond the 0.5 m
  // start search radius.
  mapping::OccupancyGrid solid = RoomWithPocket();
  FillBox(&solid, 5, 5, 18, 18, kOccupied);
  EXPECT_EQ(selector.Select(solid, Planning(solid), Vec2(1.15, 1.15), {}).status,
            SelectionStatus::kRobotBlocked);
  // Next to a wall (inside the inflation) the start snaps to the nearest free cell.
  const SelectionResult snapped = selector.Select(map, planning_grid, Vec2(0.15, 2.0), {});
  ASSERT_TRUE(snapped.ok()) << ToString(snapped.status);
  EXPECT_FALSE(planning_grid.IsBlocked(snapped.plan.cells.front()));
}

TEST(EntropyGoalSelectorTest, MismatchedPlanningGridIsABrokenContract) {
  const mapping::OccupancyGrid map = Corridor();
  const mapping::OccupancyGrid other = RoomWithPocket();
  EntropyGoalSelector selector;
  EXPECT_THROW(selector.Select(map, Planning(other), Vec2(1.0, 2.0), {}), std::invalid_argument);
}

TEST(EntropyGoalSelectorTest, BadConfigsAreNamed) {
  EntropyGoalSelectorConfig config;
  EXPECT_TRUE(config.Validate().empty());
  config.visit_decay = 1.5;
  config.visit_radius_m = -1.0;
  config.top_k = -1;
  config.g_min = 2.0;
  config.max_occupancy = std::numeric_limits<double>::quiet_NaN();
  config.min_distance_m = 3.0;
  config.max_distance_m = 2.0;
  config.w_info = -1.0;
  config.w_visit = 1.2;
  config.w_beacon = std::numeric_limits<double>::infinity();
  config.beacon_distance_floor_m = 0.0;
  config.layers.gradient_floor = -1.0;
  config.search.max_plans_per_cycle = 0;
  config.search.blacklist_duration_cycles = 0;
  config.search.blacklist_radius_m = -0.5;
  config.search.start_search_radius_m = std::numeric_limits<double>::quiet_NaN();
  const ValidationErrors errors = config.Validate();
  const std::vector<std::string> fields = {"visit_decay",
                                           "visit_radius_m",
                                           "top_k",
                                           "g_min",
                                           "max_occupancy",
                                           "max_distance_m",
                                           "w_info",
                                           "w_visit",
                                           "w_beacon",
                                           "beacon_distance_floor_m",
                                           "layers.gradient_floor",
                                           "search.max_plans_per_cycle",
                                           "search.blacklist_duration_cycles",
                                           "search.blacklist_radius_m",
                                           "search.start_search_radius_m"};
  testing::ExpectOneErrorPerField(errors, fields);
  try {
    EntropyGoalSelector selector(config);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("w_visit"), std::string::npos);
  }
  EntropyGoalSelectorConfig astar;
  astar.search.astar.max_expansions = 0;
  ASSERT_EQ(astar.Validate().size(), 1u);
  EXPECT_EQ(astar.Validate()[0].rfind("search.astar.", 0), 0u) << astar.Validate()[0];
}

}  // namespace
}  // namespace entropy_explorer::exploration
