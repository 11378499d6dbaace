#include "entropy_explorer/core/exploration/goal_blacklist.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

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

}  // namespace
}  // namespace entropy_explorer::exploration
