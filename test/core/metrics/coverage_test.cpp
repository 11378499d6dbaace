#include "entropy_explorer/core/metrics/coverage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "entropy_explorer/core/world/world_raster.h"
#include "test_room.h"

namespace entropy_explorer::metrics {
namespace {

// A 4 x 3 m empty room. On the 0.5 m grid with 0.5 m margin (10 x 8 cells from (-0.5, -0.5))
// the free cell centres are x = 0.25 ... 3.75 (8 columns), y = 0.25 ... 2.75 (6 rows); the
// outermost ones are 0.25 m from the wall (0.5 m to the wall cell's centre minus half a cell).
world::World Room() { return EmptyRoom(); }

GridInfo RoomGrid() { return world::WorldGridInfo(Room(), 0.5, 0.5); }

TEST(Coverage, ReachableCellsMatchTheRoomInterior) {
  CoverageEvaluator small(Room(), 0.1);
  const GridInfo info = RoomGrid();
  ASSERT_EQ(info.width, 10);
  ASSERT_EQ(info.height, 8);
  EXPECT_DOUBLE_EQ(small.Coverage(info, std::vector<std::int8_t>(info.NumCells(), -1)), 0.0);
  EXPECT_EQ(small.reachable_cells(), 8 * 6);
  // A 0.3 m robot no longer fits the outer ring of cells (0.25 m from the wall).
  CoverageEvaluator wide(Room(), 0.3);
  wide.Coverage(info, std::vector<std::int8_t>(info.NumCells(), -1));
  EXPECT_EQ(wide.reachable_cells(), 6 * 4);
}

TEST(Coverage, ShareOfObservedReachableCells) {
  CoverageEvaluator coverage(Room(), 0.1);
  const GridInfo info = RoomGrid();
  std::vector<std::int8_t> data(info.NumCells(), -1);
  // Observe every cell left of x = 2 (free or occupied alike, and the unreachable wall cells
  // too, which must not count): 4 of the 8 interior columns.
  for (int y = 0; y < info.height; ++y) {
    for (int x = 0; x < info.width; ++x) {
      if (info.CellCenter(Cell(x, y)).x() < 2.0) {
        data[info.Index(Cell(x, y))] = (x + y) % 2 ? 0 : 100;
      }
    }
  }
  EXPECT_DOUBLE_EQ(coverage.Coverage(info, data), 0.5);
  std::fill(data.begin(), data.end(), 0);
  EXPECT_DOUBLE_EQ(coverage.Coverage(info, data), 1.0);
  EXPECT_EQ(coverage.raster_builds(), 1);
}

TEST(Coverage, RebuildsOnlyWhenTheGeometryChanges) {
  CoverageEvaluator coverage(Room(), 0.1);
  GridInfo info = RoomGrid();
  coverage.Coverage(info, std::vector<std::int8_t>(info.NumCells(), 0));
  coverage.Coverage(info, std::vector<std::int8_t>(info.NumCells(), -1));
  EXPECT_EQ(coverage.raster_builds(), 1);
  info.width += 2;  // the map grew
  EXPECT_DOUBLE_EQ(coverage.Coverage(info, std::vector<std::int8_t>(info.NumCells(), 0)), 1.0);
  EXPECT_EQ(coverage.raster_builds(), 2);
}

TEST(Coverage, BadInputsAreNaN) {
  CoverageEvaluator coverage(Room(), 0.1);
  const GridInfo info = RoomGrid();
  EXPECT_TRUE(std::isnan(coverage.Coverage(info, std::vector<std::int8_t>(5, 0))));
  EXPECT_TRUE(std::isnan(coverage.Coverage(GridInfo(), {})));
  GridInfo bad = info;
  bad.resolution_m = std::nan("");
  EXPECT_TRUE(std::isnan(coverage.Coverage(bad, std::vector<std::int8_t>(bad.NumCells(), 0))));
  // A grid away from the start has no reachable cell.
  GridInfo away = info;
  away.origin = Vec2(100.0, 100.0);
  EXPECT_TRUE(std::isnan(coverage.Coverage(away, std::vector<std::int8_t>(away.NumCells(), 0))));
}

TEST(Coverage, RejectsBadRobotRadius) {
  EXPECT_THROW(CoverageEvaluator(Room(), -0.1), std::invalid_argument);
  EXPECT_THROW(CoverageEvaluator(Room(), std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::metrics
