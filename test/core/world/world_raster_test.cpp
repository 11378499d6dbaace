#include "entropy_explorer/core/world/world_raster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "entropy_explorer/core/world/world_generator.h"
#include "entropy_explorer/core/world/world_loader.h"

namespace entropy_explorer::world {
namespace {

Polygon Rect(double x0, double y0, double x1, double y1) {
  return Polygon{{Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)}};
}

// A 10 x 10 m room split by a wall at x in [4.9, 5.1], optionally with a doorway y in [4, 5.2].
World SplitRoom(bool door) {
  World w;
  w.boundary_max = Vec2(10, 10);
  w.start = Vec2(2, 5);
  if (door) {
    w.obstacles = {Rect(4.9, 0, 5.1, 4.0), Rect(4.9, 5.2, 5.1, 10)};
  } else {
    w.obstacles = {Rect(4.9, 0, 5.1, 10)};
  }
  return w;
}

GridInfo Grid(int w, int h, double res, Vec2 origin = Vec2::Zero()) {
  GridInfo g;
  g.width = w;
  g.height = h;
  g.resolution_m = res;
  g.origin = origin;
  return g;
}

void ExpectMatchesIsFree(const World& w, const GridInfo& g) {
  const auto occ = RasterizeOccupied(w, g);
  int mismatches = 0;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const bool occupied = occ[g.Index(Cell(x, y))] != 0;
      if (occupied == w.IsFree(g.CellCenter(Cell(x, y)))) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(WorldRasterTest, WorldGridInfoFromBoundaryAndMargin) {
  World w;
  w.boundary_min = Vec2(-2, 1);
  w.boundary_max = Vec2(18, 16);
  const GridInfo g = WorldGridInfo(w, 0.1, 1.0);
  EXPECT_EQ(g.width, 220);  // exact multiple: no extra cell from rounding
  EXPECT_EQ(g.height, 170);
  EXPECT_EQ(g.origin, Vec2(-3, 0));
  EXPECT_DOUBLE_EQ(WorldGridCellCount(w, 0.1, 1.0), 220.0 * 170.0);
  const GridInfo coarse = WorldGridInfo(w, 0.3, 0.0);
  EXPECT_EQ(coarse.width, 67);  // ceil(20 / 0.3)
  EXPECT_EQ(coarse.height, 50);
}

TEST(WorldRasterTest, RasterizeMatchesIsFreeOnShippedAndGeneratedWorlds) {
  for (const char* name : {"default", "maze", "round_trip", "beacon_field", "office"}) {
    SCOPED_TRACE(name);
    const auto r = LoadWorldFile(std::string(EE_SOURCE_DIR) + "/config/worlds/" + name + ".yaml");
    ASSERT_TRUE(r.ok());
    ExpectMatchesIsFree(*r.world, WorldGridInfo(*r.world, 0.1, 1.0));
  }
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    WorldGeneratorConfig c;
    c.seed = seed;
    const World w = GenerateWorld(c);
    ExpectMatchesIsFree(w, WorldGridInfo(w, 0.1, 1.0));
  }
}

TEST(WorldRasterTest, RasterizeVerticesOnCellCentres) {
  // Vertices and edges through cell centres take the exact per-cell path.
  World w;
  w.boundary_min = Vec2(-1, -1);
  w.boundary_max = Vec2(2, 2);
  w.obstacles = {Polygon{{Vec2(0.05, 0.05), Vec2(0.95, 0.05), Vec2(0.05, 0.95)}},
                 Rect(1.25, 0.25, 1.55, 0.85)};
  const GridInfo g = Grid(30, 30, 0.1, Vec2(-1, -1));
  ExpectMatchesIsFree(w, g);
  const auto occ = RasterizeOccupied(w, g);
  // Centre (0.05, 0.05) is a vertex of the triangle, (0.95, 0.05) another: both inside.
  EXPECT_EQ(occ[g.Index(Cell(10, 10))], 1);
  EXPECT_EQ(occ[g.Index(Cell(19, 10))], 1);
  EXPECT_EQ(occ[g.Index(Cell(20, 10))], 0);
}

TEST(WorldRasterTest, RasterizeBoundaryAndRaster) {
  const auto r = LoadWorldFile(std::string(EE_SOURCE_DIR) + "/test/data/tiny_world.yaml");
  ASSERT_TRUE(r.ok());
  // 0.5 m cells over [-1, 5] x [-1, 4].
  const GridInfo g = Grid(12, 10, 0.5, Vec2(-1, -1));
  const auto occ = RasterizeOccupied(*r.world, g);
  EXPECT_EQ(occ[g.Index(g.WorldToCell(Vec2(-0.5, 1.5)))], 1);   // outside the boundary
  EXPECT_EQ(occ[g.Index(g.WorldToCell(Vec2(0.25, 0.25)))], 1);  // solid pixel (0, 0)
  EXPECT_EQ(occ[g.Index(g.WorldToCell(Vec2(3.75, 2.75)))], 1);  // solid pixel (3, 2)
  EXPECT_EQ(occ[g.Index(g.WorldToCell(Vec2(1.25, 1.25)))], 0);
  ExpectMatchesIsFree(*r.world, g);
}

TEST(WorldRasterTest, ReachableFreeCellsKnownCount) {
  const World closed = SplitRoom(false);
  const GridInfo g = Grid(100, 100, 0.1);
  const auto reach = ReachableFreeCells(closed, g, 0.25);
  // Left half: centres x in {0.25, ..., 4.65} (>= 0.25 m from x = 0 and from the wall face at
  // 4.9), y in {0.25, ..., 9.75}: 45 x 96 cells. Nothing right of the wall.
  int left = 0, right = 0;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) (x < 50 ? left : right) += reach[g.Index(Cell(x, y))];
  }
  EXPECT_EQ(left, 45 * 96);
  EXPECT_EQ(right, 0);
  EXPECT_EQ(reach[g.Index(Cell(2, 50))], 1);   // x = 0.25
  EXPECT_EQ(reach[g.Index(Cell(1, 50))], 0);   // x = 0.15
  EXPECT_EQ(reach[g.Index(Cell(46, 50))], 1);  // x = 4.65
  EXPECT_EQ(reach[g.Index(Cell(47, 50))], 0);  // x = 4.75

  // With a 1.2 m doorway the right half is reachable too: 45 x 96 more cells plus the door.
  const auto open = ReachableFreeCells(SplitRoom(true), g, 0.25);
  int total = 0;
  for (auto v : open) total += v;
  EXPECT_GT(total, 2 * 45 * 96);
  EXPECT_EQ(open[g.Index(Cell(80, 50))], 1);
  // A robot too wide for the 1.2 m doorway stays on the left.
  const auto wide = ReachableFreeCells(SplitRoom(true), g, 0.65);
  EXPECT_EQ(wide[g.Index(Cell(80, 50))], 0);
}

TEST(WorldRasterTest, ReachableCellsAreFreeAndClear) {
  // Invariant on a cluttered world: every reachable cell is free and, by the exact segment
  // distance, within one cell of the required clearance (the distance transform's error bound
  // for walls at least one cell thick).
  WorldGeneratorConfig c;
  c.seed = 11;
  const World w = GenerateWorld(c);
  const GridInfo g = WorldGridInfo(w, 0.1, 1.0);
  const auto reach = ReachableFreeCells(w, g, 0.4);
  int count = 0;
  for (int i = 0; i < g.NumCells(); ++i) {
    if (!reach[i]) continue;
    ++count;
    const Vec2 p = g.CellCenter(g.CellOfIndex(i));
    ASSERT_TRUE(w.IsFree(p));
    ASSERT_GE(w.DistanceToWalls(p), 0.4 - 0.1) << p.transpose();
  }
  EXPECT_GT(count, 0);
}

TEST(WorldRasterTest, ReachableEmptyWhenStartBlocked) {
  World w = SplitRoom(false);
  w.start = Vec2(0.05, 5);  // free but closer than the radius to the wall
  const auto reach = ReachableFreeCells(w, Grid(100, 100, 0.1), 0.25);
  for (auto v : reach) ASSERT_EQ(v, 0);
  w.start = Vec2(50, 50);  // outside the grid
  const auto outside = ReachableFreeCells(w, Grid(100, 100, 0.1), 0.25);
  for (auto v : outside) ASSERT_EQ(v, 0);
}

TEST(WorldRasterTest, RasterWallSegmentsOutlineSolidCells) {
  const auto r = LoadWorldFile(std::string(EE_SOURCE_DIR) + "/test/data/tiny_world.yaml");
  ASSERT_TRUE(r.ok());
  const World& w = *r.world;
  const auto segments = w.WallSegments();
  ASSERT_GE(segments.size(), 4u);
  // Three isolated solid 1 m cells: 12 unit edges after the 4 boundary edges.
  double length = 0.0;
  for (size_t i = 4; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    length += (s.b - s.a).norm();
    // Each piece lies on a cell edge with a solid cell on exactly one side.
    const Vec2 mid = 0.5 * (s.a + s.b);
    const Vec2 dir = (s.b - s.a).normalized();
    const Vec2 normal(-dir.y(), dir.x());
    const bool side_a = w.raster->IsSolid(w.raster->info.WorldToCell(mid + 0.25 * normal));
    const bool side_b = w.raster->IsSolid(w.raster->info.WorldToCell(mid - 0.25 * normal));
    EXPECT_NE(side_a, side_b) << s.a.transpose() << " - " << s.b.transpose();
    EXPECT_TRUE(std::abs(s.a.x() - s.b.x()) < 1e-12 || std::abs(s.a.y() - s.b.y()) < 1e-12);
  }
  EXPECT_DOUBLE_EQ(length, 12.0);
  // Nearest wall: the corner (1, 1) of solid cell (0, 0).
  EXPECT_DOUBLE_EQ(w.DistanceToWalls(Vec2(1.5, 1.5)), std::sqrt(0.5));
}

TEST(WorldRasterTest, RasterWallSegmentsMergeRuns) {
  // A 3 x 1 solid bar gives 4 merged segments (2 long, 2 short), not 8 unit edges.
  World w;
  w.boundary_max = Vec2(5, 3);
  OccupancyRaster raster;
  raster.info = Grid(5, 3, 1.0);
  raster.solid.assign(15, 0);
  for (int x = 1; x <= 3; ++x) raster.solid[raster.info.Index(Cell(x, 1))] = 1;
  w.raster = raster;
  const auto segments = w.WallSegments();
  EXPECT_EQ(segments.size(), 4u + 4u);
}

}  // namespace
}  // namespace entropy_explorer::world
