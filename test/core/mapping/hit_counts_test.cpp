#include "entropy_explorer/core/mapping/hit_counts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::mapping {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

ScanView View(const std::vector<float>& ranges, const Vec2& origin) {
  ScanView v;
  v.origin = origin;
  v.angle_min_rad = -M_PI;
  v.angle_increment_rad = 2.0 * M_PI / static_cast<double>(ranges.size());
  v.ranges = ranges.data();
  v.count = static_cast<int>(ranges.size());
  v.range_min_m = 0.2;
  v.range_max_m = 4.0;
  return v;
}

// Every ray is counted in the cell where OccupancyGrid::IntegrateScan puts its l_occ, and only
// the rays IntegrateScan counts as hits are counted.
TEST(HitCountsTest, CountsTheCellsThatGetTheOccupiedUpdate) {
  const GridInfo info = OccupancyGrid::GridForBounds(Vec2(-3, -3), Vec2(3, 3), 0.0, 0.1);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> range(0.0f, 5.0f);
  std::vector<float> ranges(90);
  for (float& r : ranges) r = range(rng);
  ranges[3] = kNaN;
  ranges[4] = kInf;
  ranges[5] = -kInf;
  ranges[6] = 0.1f;  // below range_min
  ranges[7] = 4.0f;  // at range_max: no return
  const Vec2 origin(0.037, -0.052);
  HitCounts hits;
  hits.Reset(info);
  std::vector<int> changed;
  const int counted = hits.AddEndpoints(View(ranges, origin), &changed);
  int expected = 0;
  for (int i = 0; i < static_cast<int>(ranges.size()); ++i) {
    // One ray alone: the only cell above 0 is its endpoint with l_occ.
    std::vector<float> one(ranges.size(), kNaN);
    one[i] = ranges[i];
    OccupancyGrid grid(info);
    const ScanIntegrationStats st = grid.IntegrateScan(View(one, origin));
    int occupied = -1;
    for (int c = 0; c < info.NumCells(); ++c) {
      if (grid.log_odds()[c] > 0.0f) occupied = c;
    }
    if (st.rays_hit == 1 && st.rays_clipped == 0) {
      ++expected;
      ASSERT_GE(occupied, 0) << "ray " << i;
      EXPECT_GE(hits.counts()[occupied], 1) << "ray " << i;
    } else {
      EXPECT_EQ(occupied, -1) << "ray " << i;
    }
  }
  EXPECT_EQ(counted, expected);
  EXPECT_EQ(static_cast<int>(changed.size()), counted);
  int total = 0;
  for (std::uint16_t c : hits.counts()) total += c;
  EXPECT_EQ(total, counted);
  EXPECT_LT(counted, 90 - 5);  // the bad ranges and the far ones (some leave the grid)
}

TEST(HitCountsTest, FollowKeepsEveryCountAtItsPlaceAsTheGridGrows) {
  OccupancyGrid grid(OccupancyGrid::GridForBounds(Vec2(0, 0), Vec2(4, 4), 0.0, 0.1));
  HitCounts hits;
  hits.Reset(grid.info());
  std::vector<float> ranges(60, 1.3f);
  hits.AddEndpoints(View(ranges, Vec2(2.01, 2.03)));
  hits.AddEndpoints(View(ranges, Vec2(2.01, 2.03)));
  std::vector<Vec2> places;
  for (int i = 0; i < grid.info().NumCells(); ++i) {
    if (hits.counts()[i] > 0) places.push_back(grid.info().CellCenter(grid.info().CellOfIndex(i)));
  }
  ASSERT_GT(places.size(), 20u);
  const std::vector<std::uint16_t> before = hits.counts();
  const GridInfo old = grid.info();
  ASSERT_TRUE(grid.GrowToContain(Vec2(-3.0, -1.0), Vec2(6.0, 4.0), 1.0));
  ASSERT_FALSE(grid.info() == old);
  hits.Follow(grid.info());
  EXPECT_TRUE(hits.info() == grid.info());
  int total = 0, total_before = 0;
  for (std::uint16_t c : hits.counts()) total += c;
  for (std::uint16_t c : before) total_before += c;
  EXPECT_EQ(total, total_before);
  for (const Vec2& p : places) {
    EXPECT_EQ(hits.counts()[grid.info().Index(grid.info().WorldToCell(p))],
              before[old.Index(old.WorldToCell(p))]);
  }
  // Growth counted afterwards lands in the new cells too.
  EXPECT_GT(hits.AddEndpoints(View(ranges, Vec2(-1.5, 0.5))), 0);

  // A grid that is not a grown copy (another resolution) starts over.
  GridInfo other = grid.info();
  other.resolution_m = 0.05;
  hits.Follow(other);
  EXPECT_TRUE(hits.info() == other);
  for (std::uint16_t c : hits.counts()) ASSERT_EQ(c, 0);
}

TEST(HitCountsTest, CountsSaturateAndAnEmptyGridCountsNothing) {
  HitCounts hits;
  std::vector<float> ranges(8, 1.0f);
  EXPECT_EQ(hits.AddEndpoints(View(ranges, Vec2::Zero())), 0) << "no grid yet";
  hits.Reset(OccupancyGrid::GridForBounds(Vec2(-2, -2), Vec2(2, 2), 0.0, 0.1));
  std::vector<float> one(1, 1.0f);
  ScanView v = View(one, Vec2(0.01, 0.01));
  for (int k = 0; k < HitCounts::kMaxCount + 10; ++k) hits.AddEndpoints(v);
  int top = 0;
  for (std::uint16_t c : hits.counts()) top = std::max<int>(top, c);
  EXPECT_EQ(top, HitCounts::kMaxCount);
  v.ranges = nullptr;
  EXPECT_EQ(hits.AddEndpoints(v), 0);
}

}  // namespace
}  // namespace entropy_explorer::mapping
