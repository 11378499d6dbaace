#include "entropy_explorer/core/control/clearance_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace entropy_explorer::control {
namespace {

// 20 x 20 cells of 0.1 m from the origin; column 10 is a wall whose left face is at x = 1.0 m.
GridInfo Grid() {
  GridInfo info;
  info.width = 20;
  info.height = 20;
  info.resolution_m = 0.1;
  return info;
}

std::vector<std::uint8_t> WallAtColumn10(const GridInfo& info) {
  std::vector<std::uint8_t> obstacle(info.NumCells(), 0);
  for (int y = 0; y < info.height; ++y) obstacle[info.Index(Cell(10, y))] = 1;
  return obstacle;
}

TEST(ClearanceMapTest, WithoutMapOrObstaclesEveryClearanceIsInfinite) {
  ClearanceMap map;
  EXPECT_FALSE(map.has_map());
  EXPECT_TRUE(std::isinf(map.Clearance(Vec2(0.5, 0.5))));
  EXPECT_EQ(map.Gradient(Vec2(0.5, 0.5)), Vec2::Zero());
  const GridInfo info = Grid();
  ASSERT_TRUE(map.SetObstacles(info, std::vector<std::uint8_t>(info.NumCells(), 0)));
  EXPECT_TRUE(map.has_map());
  EXPECT_EQ(map.obstacle_cells(), 0);
  EXPECT_TRUE(std::isinf(map.Clearance(Vec2(0.5, 0.5))));
}

TEST(ClearanceMapTest, DistanceToAStraightWallIsExactBetweenCellCentres) {
  ClearanceMap map;
  const GridInfo info = Grid();
  ASSERT_TRUE(map.SetObstacles(info, WallAtColumn10(info)));
  EXPECT_EQ(map.obstacle_cells(), 20);
  // The wall's face is at x = 1.0: the clearance is 1.0 - x at any height, also off-centre.
  for (double x : {0.05, 0.3, 0.55, 0.61, 0.87, 0.95}) {
    for (double y : {0.05, 0.77, 1.5}) {
      EXPECT_NEAR(map.Clearance(Vec2(x, y)), 1.0 - x, 1e-6) << x << ", " << y;
    }
  }
  // Mirror side: the right face is at x = 1.1.
  EXPECT_NEAR(map.Clearance(Vec2(1.45, 1.0)), 0.35, 1e-6);
  EXPECT_NEAR(map.Clearance(Vec2(1.05, 1.0)), 0.0, 1e-6);
  // Away from the wall, in -x on the left side.
  const Vec2 g = map.Gradient(Vec2(0.5, 1.0));
  EXPECT_NEAR(g.x(), -1.0, 1e-6);
  EXPECT_NEAR(g.y(), 0.0, 1e-6);
}

TEST(ClearanceMapTest, ACornerIsMeasuredEuclidean) {
  ClearanceMap map;
  const GridInfo info = Grid();
  std::vector<std::uint8_t> obstacle(info.NumCells(), 0);
  obstacle[info.Index(Cell(10, 10))] = 1;  // one cell [1.0, 1.1]^2
  ASSERT_TRUE(map.SetObstacles(info, obstacle));
  // Cell centre (0.65, 0.65) to centre (1.05, 1.05): 0.4 sqrt(2), minus half a cell.
  EXPECT_NEAR(map.Clearance(Vec2(0.65, 0.65)), 0.4 * std::sqrt(2.0) - 0.05, 1e-5);
}

TEST(ClearanceMapTest, OutsideTheGridTheClearanceShrinksByTheDistanceOutside) {
  ClearanceMap map;
  const GridInfo info = Grid();
  ASSERT_TRUE(map.SetObstacles(info, WallAtColumn10(info)));
  // The last centre in y is 1.95; 0.3 m above it the in-grid value 0.5 is reduced by 0.3.
  EXPECT_NEAR(map.Clearance(Vec2(0.5, 2.25)), 0.2, 1e-6);
  EXPECT_NEAR(map.Clearance(Vec2(0.5, 10.0)), 0.0, 1e-12);
}

TEST(ClearanceMapTest, OnlyKnownCellsAboveTheThresholdAreObstacles) {
  ClearanceMap map;
  const GridInfo info = Grid();
  std::vector<float> probability(info.NumCells(), 0.1f);
  std::vector<std::uint8_t> known(info.NumCells(), 1);
  for (int y = 0; y < info.height; ++y) probability[info.Index(Cell(10, y))] = 0.9f;
  // Unknown (but P high), NaN, and exactly at the threshold: none is an obstacle.
  probability[info.Index(Cell(3, 3))] = 0.9f;
  known[info.Index(Cell(3, 3))] = 0;
  probability[info.Index(Cell(4, 15))] = std::numeric_limits<float>::quiet_NaN();
  probability[info.Index(Cell(5, 5))] = 0.5f;
  ASSERT_TRUE(map.SetProbabilities(info, probability, known, 0.5));
  EXPECT_EQ(map.obstacle_cells(), 20);
  EXPECT_NEAR(map.Clearance(Vec2(0.35, 0.35)), 0.65, 1e-6);
}

TEST(ClearanceMapTest, AMismatchedMapIsRefusedAndTheOldOneKept) {
  ClearanceMap map;
  const GridInfo info = Grid();
  ASSERT_TRUE(map.SetObstacles(info, WallAtColumn10(info)));
  EXPECT_FALSE(map.SetObstacles(info, std::vector<std::uint8_t>(7, 1)));
  EXPECT_FALSE(map.SetProbabilities(info, std::vector<float>(7, 1.0f), {}, 0.5));
  EXPECT_FALSE(map.SetProbabilities(info, std::vector<float>(info.NumCells(), 1.0f),
                                    std::vector<std::uint8_t>(3, 1), 0.5));
  GridInfo bad = info;
  bad.resolution_m = 0.0;
  EXPECT_FALSE(map.SetObstacles(bad, WallAtColumn10(info)));
  EXPECT_NEAR(map.Clearance(Vec2(0.5, 0.5)), 0.5, 1e-6);
}

}  // namespace
}  // namespace entropy_explorer::control
