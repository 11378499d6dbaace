#include "entropy_explorer/core/exploration/cell_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "entropy_explorer/core/planning/reachability.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

using testing::GridFromRows;

TEST(NearestFreeCellTest, KnownAnswersAndTies) {
  const planning::PlanningGrid grid = GridFromRows({".....",  //
                                                    ".###.",  //
                                                    ".###.",  //
                                                    ".###.",  //
                                                    "....."});
  EXPECT_EQ(NearestFreeCell(grid, Cell(0, 0), 0)->matrix(), Cell(0, 0).matrix());
  // From (2, 1): (2, 0) is 1 away.
  EXPECT_EQ(NearestFreeCell(grid, Cell(2, 1), 1)->matrix(), Cell(2, 0).matrix());
  // From the centre (2, 2) the four cells 2 away tie: the lowest index, (2, 0), wins.
  EXPECT_EQ(NearestFreeCell(grid, Cell(2, 2), 2)->matrix(), Cell(2, 0).matrix());
  EXPECT_FALSE(NearestFreeCell(grid, Cell(2, 2), 1).has_value());
}

TEST(NearestReachableCellTest, KnownAnswers) {
  GridInfo info;
  info.width = 5;
  info.height = 5;
  info.resolution_m = 1.0;
  std::vector<std::uint8_t> reachable(25, 0);
  reachable[info.Index(Cell(4, 2))] = 1;
  reachable[info.Index(Cell(2, 4))] = 1;
  // Both two away from (2, 2): the lower index wins.
  EXPECT_EQ(NearestReachableCell(info, reachable, Cell(2, 2), 2)->matrix(), Cell(4, 2).matrix());
  EXPECT_FALSE(NearestReachableCell(info, reachable, Cell(2, 2), 1).has_value());
  EXPECT_EQ(NearestReachableCell(info, reachable, Cell(3, 4), 1)->matrix(), Cell(2, 4).matrix());
  EXPECT_FALSE(NearestReachableCell(info, {}, Cell(2, 2), 5).has_value());  // wrong size
}

TEST(CellsAroundTest, ClipsAndRejects) {
  GridInfo info;
  info.width = 10;
  info.height = 8;
  info.resolution_m = 0.5;
  const CellRange all = CellsAround(info, Vec2(2.0, 2.0), 100.0);
  EXPECT_EQ(all.x0, 0);
  EXPECT_EQ(all.y0, 0);
  EXPECT_EQ(all.x1, 9);
  EXPECT_EQ(all.y1, 7);
  const CellRange one = CellsAround(info, Vec2(1.25, 1.25), 0.0);  // cell (2, 2), plus one
  EXPECT_EQ(one.x0, 1);
  EXPECT_EQ(one.x1, 4);
  EXPECT_GT(CellsAround(info, Vec2(-10.0, 2.0), 1.0).x0,
            CellsAround(info, Vec2(-10.0, 2.0), 1.0).x1);
  const CellRange nan = CellsAround(info, Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0), 1.0);
  EXPECT_GT(nan.x0, nan.x1);
  const CellRange huge = CellsAround(info, Vec2(1e300, 1.0), 1.0);
  EXPECT_GT(huge.x0, huge.x1);
}

}  // namespace
}  // namespace entropy_explorer::exploration
