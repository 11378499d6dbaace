#include "entropy_explorer/core/exploration/planning_grid_cache.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "entropy_explorer/core/common/random.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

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
