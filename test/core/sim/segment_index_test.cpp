#include "entropy_explorer/core/sim/segment_index.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "test_worlds.h"

namespace entropy_explorer::sim {
namespace {

using testing::BoxWorld;
using testing::RandomPolygonWorld;
using testing::Rect;

constexpr double kInf = std::numeric_limits<double>::infinity();

Vec2 Dir(double angle) { return Vec2(std::cos(angle), std::sin(angle)); }

TEST(SegmentIndexTest, RayFromInsideBoxHitsAxisAlignedWalls) {
  const SegmentIndex index(BoxWorld(10.0, 5.0).WallSegments());
  const Vec2 o(2.0, 1.0);
  EXPECT_DOUBLE_EQ(*index.CastRay(o, Vec2(1, 0), 100.0), 8.0);
  EXPECT_DOUBLE_EQ(*index.CastRay(o, Vec2(-1, 0), 100.0), 2.0);
  EXPECT_DOUBLE_EQ(*index.CastRay(o, Vec2(0, 1), 100.0), 4.0);
  EXPECT_DOUBLE_EQ(*index.CastRay(o, Vec2(0, -1), 100.0), 1.0);
}

TEST(SegmentIndexTest, DiagonalRayHitsAtKnownRange) {
  const SegmentIndex index(BoxWorld(10.0, 5.0).WallSegments());
  // From (2,1) at 45 deg the ray meets y = 5 at x = 6: range 4 sqrt(2).
  EXPECT_NEAR(*index.CastRay(Vec2(2, 1), Dir(M_PI / 4), 100.0), 4.0 * std::sqrt(2.0), 1e-12);
  // At -135 deg it meets the corner region: y = 0 at x = 1, range sqrt(2).
  EXPECT_NEAR(*index.CastRay(Vec2(2, 1), Dir(-3 * M_PI / 4), 100.0), std::sqrt(2.0), 1e-12);
  // A shallow angle: tan(a) = 0.25 reaches x = 10 at y = 3.
  const double a = std::atan(0.25);
  EXPECT_NEAR(*index.CastRay(Vec2(2, 1), Dir(a), 100.0), std::hypot(8.0, 2.0), 1e-12);
}

TEST(SegmentIndexTest, RayGrazingACornerHitsItAndJustMissingDoesNot) {
  world::World w = BoxWorld(10.0, 10.0);
  w.obstacles.push_back(Rect(4, 4, 5, 5));
  const SegmentIndex index(w.WallSegments());
  // Along the top edge's line y = 5 (collinear with one edge, touching the other's end point).
  EXPECT_DOUBLE_EQ(*index.CastRay(Vec2(1, 5), Vec2(1, 0), 100.0), 3.0);
  // Just above the top edge the ray passes over the obstacle to the boundary.
  EXPECT_DOUBLE_EQ(*index.CastRay(Vec2(1, 5 + 1e-9), Vec2(1, 0), 100.0), 9.0);
  // A diagonal through the corner (5,5) from (6,4): shifted 1e-9 m towards the obstacle it
  // touches near the corner, shifted away it passes to the boundary.
  const Vec2 d = Dir(3 * M_PI / 4);
  const Vec2 n(std::sqrt(0.5), std::sqrt(0.5));  // normal pointing away from the obstacle
  EXPECT_NEAR(*index.CastRay(Vec2(6, 4) - 1e-9 * n, d, 100.0), std::sqrt(2.0), 1e-8);
  const double miss = *index.CastRay(Vec2(6, 4) + 1e-9 * n, d, 100.0);
  EXPECT_NEAR(miss, 6.0 * std::sqrt(2.0), 1e-8);  // the boundary corner (0, 10)
}

TEST(SegmentIndexTest, RayParallelToAWallIgnoresIt) {
  world::World w = BoxWorld(10.0, 10.0);
  w.obstacles.push_back(Rect(3, 2, 7, 3));
  const SegmentIndex index(w.WallSegments());
  // y = 1.5 runs parallel under the obstacle's bottom edge y = 2.
  EXPECT_DOUBLE_EQ(*index.CastRay(Vec2(1, 1.5), Vec2(1, 0), 100.0), 9.0);
  // y = 2.5 runs into it.
  EXPECT_DOUBLE_EQ(*index.CastRay(Vec2(1, 2.5), Vec2(1, 0), 100.0), 2.0);
}

TEST(SegmentIndexTest, NoHitGivesNulloptAndBruteForceInfinity) {
  const world::World w = BoxWorld(10.0, 10.0);
  const SegmentIndex index(w.WallSegments());
  EXPECT_FALSE(index.CastRay(Vec2(5, 5), Vec2(1, 0), 4.0).has_value());      // wall at 5 > 4
  EXPECT_TRUE(index.CastRay(Vec2(5, 5), Vec2(1, 0), 5.0).has_value());       // exactly at range
  EXPECT_FALSE(index.CastRay(Vec2(-3, 5), Vec2(-1, 0), 100.0).has_value());  // outside, away
  EXPECT_EQ(BruteForceCastRay(w.WallSegments(), Vec2(5, 5), Vec2(1, 0), 4.0), kInf);
  EXPECT_EQ(BruteForceCastRay(w.WallSegments(), Vec2(-3, 5), Vec2(-1, 0), 100.0), kInf);
  const SegmentIndex empty({});
  EXPECT_FALSE(empty.CastRay(Vec2(0, 0), Vec2(1, 0), 100.0).has_value());
  EXPECT_FALSE(empty.Blocked(Vec2(0, 0), Vec2(1, 0)));
  EXPECT_EQ(empty.SweepDisc(Vec2(0, 0), Vec2(1, 0), 0.1), 1.0);
}

TEST(SegmentIndexTest, RayFromOutsideTheGridEntersIt) {
  const SegmentIndex index(BoxWorld(10.0, 10.0).WallSegments());
  EXPECT_DOUBLE_EQ(*index.CastRay(Vec2(-5, 2.5), Vec2(1, 0), 100.0), 5.0);
  EXPECT_NEAR(*index.CastRay(Vec2(-5, -5), Dir(M_PI / 4), 100.0), 5.0 * std::sqrt(2.0), 1e-12);
}

TEST(SegmentIndexTest, RasterWorldOutlineIsHit) {
  world::World w;
  world::OccupancyRaster r;
  r.info.width = 10;
  r.info.height = 10;
  r.info.resolution_m = 0.5;
  r.info.origin = Vec2(0, 0);
  r.solid.assign(100, 0);
  for (int x = 0; x < 10; ++x) r.solid[r.info.Index(Cell(x, 0))] = 1;  // bottom row
  for (int y = 2; y <= 7; ++y) r.solid[r.info.Index(Cell(6, y))] = 1;  // a wall at x in [3, 3.5]
  w.raster = r;
  w.boundary_min = Vec2(0, 0);
  w.boundary_max = Vec2(5, 5);
  const SegmentIndex index(w.WallSegments(), 0.3);
  const Vec2 o = r.info.CellCenter(Cell(2, 4));                  // (1.25, 2.25)
  EXPECT_DOUBLE_EQ(*index.CastRay(o, Vec2(1, 0), 10.0), 1.75);   // left face of column 6
  EXPECT_DOUBLE_EQ(*index.CastRay(o, Vec2(0, -1), 10.0), 1.75);  // top face of row 0
  EXPECT_DOUBLE_EQ(*index.CastRay(o, Vec2(-1, 0), 10.0), 1.25);  // boundary x = 0
  // Above the wall (y > 4) the ray reaches the boundary x = 5.
  EXPECT_DOUBLE_EQ(*index.CastRay(Vec2(1.25, 4.25), Vec2(1, 0), 10.0), 3.75);
}

TEST(SegmentIndexTest, RandomWorldMatchesBruteForceExactly) {
  const world::World w = RandomPolygonWorld(42, 110);
  const std::vector<Segment> segments = w.WallSegments();
  ASSERT_GE(segments.size(), 500u);
  std::mt19937_64 rng(7);
  for (const double cell : {0.1, 0.5, 2.0}) {
    const SegmentIndex index(segments, cell);
    int hits = 0;
    for (int i = 0; i < 4000; ++i) {
      const Vec2 o(-2.0 + 24.0 * NormalSampler::Uniform(rng),
                   -2.0 + 24.0 * NormalSampler::Uniform(rng));
      const Vec2 d = Dir(2.0 * M_PI * NormalSampler::Uniform(rng));
      const double range = i % 2 == 0 ? 5.0 : 40.0;
      const double brute = BruteForceCastRay(segments, o, d, range);
      const std::optional<double> fast = index.CastRay(o, d, range);
      ASSERT_EQ(fast.has_value(), std::isfinite(brute)) << "ray " << i << " cell " << cell;
      if (fast) {
        ++hits;
        ASSERT_NEAR(*fast, brute, 1e-9) << "ray " << i << " cell " << cell;
      }
    }
    EXPECT_GT(hits, 2000);  // the comparison covers hits, not only misses
  }
}

TEST(SegmentIndexTest, SparseWorldMatchesBruteForceExactly) {
  // Large empty areas: the traversal jumps over empty squares of cells most of the time.
  const world::World w = RandomPolygonWorld(8, 12, 40.0);
  const std::vector<Segment> segments = w.WallSegments();
  std::mt19937_64 rng(8);
  for (const double cell : {0.25, 1.0}) {
    const SegmentIndex index(segments, cell);
    for (int i = 0; i < 4000; ++i) {
      const Vec2 o(40.0 * NormalSampler::Uniform(rng), 40.0 * NormalSampler::Uniform(rng));
      const Vec2 d = Dir(2.0 * M_PI * NormalSampler::Uniform(rng));
      const double range = i % 2 == 0 ? 8.0 : 80.0;
      const double brute = BruteForceCastRay(segments, o, d, range);
      const std::optional<double> fast = index.CastRay(o, d, range);
      ASSERT_EQ(fast.has_value(), std::isfinite(brute)) << "ray " << i << " cell " << cell;
      if (fast) {
        ASSERT_NEAR(*fast, brute, 1e-9) << "ray " << i << " cell " << cell;
      }
    }
  }
}

TEST(SegmentIndexTest, BlockedKnownAnswers) {
  world::World w = BoxWorld(10.0, 10.0);
  w.obstacles.push_back(Rect(4, 4, 6, 6));
  const SegmentIndex index(w.WallSegments());
  EXPECT_TRUE(index.Blocked(Vec2(2, 5), Vec2(8, 5)));   // through the obstacle
  EXPECT_FALSE(index.Blocked(Vec2(2, 2), Vec2(8, 2)));  // below it
  EXPECT_FALSE(index.Blocked(Vec2(2, 5), Vec2(4, 5)));  // ends on its face: open segment
  EXPECT_TRUE(index.Blocked(Vec2(3, 3), Vec2(7, 7)));   // through two corners
  EXPECT_TRUE(index.Blocked(Vec2(2, 6), Vec2(8, 6)));   // along the top face (collinear)
  EXPECT_FALSE(index.Blocked(Vec2(2, 2), Vec2(2, 2)));  // zero length
  EXPECT_TRUE(index.Blocked(Vec2(5, 1), Vec2(5, 12)));  // obstacle and the boundary
  EXPECT_FALSE(index.Blocked(Vec2(1, 1), Vec2(9, 1)));
}

TEST(SegmentIndexTest, BlockedAgreesWithSegmentIntersectionOnRandomPairs) {
  const world::World w = RandomPolygonWorld(3, 110);
  const std::vector<Segment> segments = w.WallSegments();
  const SegmentIndex index(segments);
  std::mt19937_64 rng(11);
  int blocked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 a(0.5 + 19.0 * NormalSampler::Uniform(rng),
                 0.5 + 19.0 * NormalSampler::Uniform(rng));
    const Vec2 b =
        a + 6.0 * NormalSampler::Uniform(rng) * Dir(2.0 * M_PI * NormalSampler::Uniform(rng));
    bool expected = false;
    for (const Segment& s : segments)
      expected = expected || world::SegmentsIntersect(a, b, s.a, s.b);
    ASSERT_EQ(index.Blocked(a, b), expected) << "pair " << i;
    blocked += expected;
  }
  EXPECT_GT(blocked, 200);
  EXPECT_LT(blocked, 1800);
}

TEST(SegmentIndexTest, SweepDiscStopsAtRadiusFromWall) {
  const SegmentIndex index(BoxWorld(10.0, 10.0).WallSegments());
  const Vec2 from(5, 5), to(9.95, 5);
  const double t = index.SweepDisc(from, to, 0.1);
  const Vec2 stop = from + t * (to - from);
  EXPECT_NEAR(stop.x(), 9.9 - 1e-6, 1e-9);
  EXPECT_DOUBLE_EQ(stop.y(), 5.0);
  // The free part of the same line is not cut.
  EXPECT_EQ(index.SweepDisc(from, Vec2(9.85, 5), 0.1), 1.0);
  EXPECT_EQ(index.SweepDisc(from, from, 0.1), 1.0);
}

TEST(SegmentIndexTest, SweepDiscAgainstACornerUsesTheEndPointCircle) {
  world::World w = BoxWorld(10.0, 10.0);
  w.obstacles.push_back(Rect(4, 4, 5, 5));
  const SegmentIndex index(w.WallSegments());
  // Centre moving along y = 5.05: first contact with corner (4,5) at x = 4 - sqrt(0.1^2 - 0.05^2).
  const Vec2 from(2, 5.05), to(6, 5.05);
  const double t = index.SweepDisc(from, to, 0.1);
  const double x_contact = 4.0 - std::sqrt(0.01 - 0.0025);
  EXPECT_NEAR((from + t * (to - from)).x(), x_contact - 1e-6, 1e-9);
  // Moving along y = 5.1 + 1e-3 passes above it and on to the free end.
  EXPECT_EQ(index.SweepDisc(Vec2(2, 5.101), Vec2(6, 5.101), 0.1), 1.0);
}

TEST(SegmentIndexTest, SweepDiscInContactOnlyMovesAway) {
  const SegmentIndex index(BoxWorld(10.0, 10.0).WallSegments());
  const Vec2 touching(9.95, 5);                                   // 0.05 from the wall, radius 0.1
  EXPECT_EQ(index.SweepDisc(touching, Vec2(9.99, 5), 0.1), 0.0);  // further in
  EXPECT_EQ(index.SweepDisc(touching, Vec2(9.95, 6), 0.1), 0.0);  // sliding along
  EXPECT_EQ(index.SweepDisc(touching, Vec2(9.0, 5), 0.1), 1.0);   // backing out
}

TEST(SegmentIndexTest, SweepDiscOnRandomSweepsNeverEndsInsideAWall) {
  const world::World w = RandomPolygonWorld(5, 110);
  const std::vector<Segment> segments = w.WallSegments();
  const SegmentIndex index(segments);
  const double r = 0.1;
  std::mt19937_64 rng(13);
  const auto clearance = [&](const Vec2& p) {
    double best = kInf;
    for (const Segment& s : segments) best = std::min(best, world::PointSegmentDistance(p, s));
    return best;
  };
  int cut = 0;
  for (int i = 0; i < 1500; ++i) {
    const Vec2 from = testing::RandomFreePoint(w, rng, r + 1e-3);
    const Vec2 to =
        from + 3.0 * NormalSampler::Uniform(rng) * Dir(2.0 * M_PI * NormalSampler::Uniform(rng));
    const double t = index.SweepDisc(from, to, r);
    ASSERT_GE(t, 0.0);
    ASSERT_LE(t, 1.0);
    // Every point up to the stop is clear (sampled), and a cut sweep stops within the back-off
    // (1e-6 m, plus rounding) of contact.
    for (int k = 0; k <= 50; ++k) {
      ASSERT_GT(clearance(from + (t * k / 50.0) * (to - from)), r) << "sweep " << i;
    }
    if (t < 1.0) {
      ++cut;
      ASSERT_LT(clearance(from + t * (to - from)), r + 1e-6 + 1e-9) << "sweep " << i;
    }
  }
  EXPECT_GT(cut, 100);
}

TEST(SegmentIndexTest, InvalidConstructionThrows) {
  EXPECT_THROW(SegmentIndex({}, 0.0), std::invalid_argument);
  EXPECT_THROW(SegmentIndex({}, -1.0), std::invalid_argument);
  EXPECT_THROW(SegmentIndex({}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(SegmentIndex({Segment{Vec2(0, 0), Vec2(std::nan(""), 1)}}), std::invalid_argument);
}

TEST(SegmentIndexTest, HugeExtentGrowsTheCellSize) {
  const SegmentIndex index({Segment{Vec2(0, 0), Vec2(1e5, 1e5)}}, 0.5);
  EXPECT_GT(index.cell_size_m(), 0.5);
  EXPECT_NEAR(*index.CastRay(Vec2(1e4, 0), Vec2(0, 1), 2e4), 1e4, 1e-6);
}

}  // namespace
}  // namespace entropy_explorer::sim
