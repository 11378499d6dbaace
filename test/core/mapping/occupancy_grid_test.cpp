#include "entropy_explorer/core/mapping/occupancy_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "entropy_explorer/core/common/random.h"

namespace entropy_explorer::mapping {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// 10 m x 10 m at 0.1 m, origin (0, 0): cell (i, j) spans [0.1 i, 0.1 (i + 1)).
GridInfo TenMetreGrid() { return GridInfo{100, 100, 0.1, Vec2(0.0, 0.0)}; }

// A single-beam scan from the centre of cell (50, 50); ranges chosen as whole cells so that
// endpoints fall on cell centres, far from cell edges.
struct OneBeam {
  float range;
  double angle = 0.0;
  ScanView View() const {
    ScanView v;
    v.origin = Vec2(5.05, 5.05);
    v.angle_min_rad = angle;
    v.angle_increment_rad = 0.1;
    v.ranges = &range;
    v.count = 1;
    v.range_min_m = 0.1;
    v.range_max_m = 2.0;
    return v;
  }
};

float L(const OccupancyGrid& g, int x, int y) { return g.LogOdds(Cell(x, y)); }

TEST(OccupancyGridConfigTest, DefaultsAreValid) {
  EXPECT_TRUE(OccupancyGridConfig{}.Validate().empty());
}

TEST(OccupancyGridConfigTest, ReportsEveryBadFieldByName) {
  OccupancyGridConfig c;
  c.l_free = 0.4;
  c.l_occ = std::nan("");
  c.l_min = 1.0;
  c.l_max = 80.0;
  const ValidationErrors errors = c.Validate();
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_NE(errors[0].find("l_free"), std::string::npos);
  EXPECT_NE(errors[0].find("0.4"), std::string::npos);
  EXPECT_NE(errors[1].find("l_occ"), std::string::npos);
  EXPECT_NE(errors[2].find("l_min"), std::string::npos);
  EXPECT_NE(errors[3].find("l_max"), std::string::npos);
  EXPECT_NE(errors[3].find("80"), std::string::npos);
}

TEST(OccupancyGridTest, ConstructorRejectsBadConfigAndGeometry) {
  OccupancyGridConfig bad;
  bad.l_occ = -1.0;
  try {
    OccupancyGrid g(TenMetreGrid(), bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("l_occ"), std::string::npos);
  }
  EXPECT_THROW(OccupancyGrid(GridInfo{0, 10, 0.1, Vec2::Zero()}), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(GridInfo{10, 10, -0.1, Vec2::Zero()}), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(GridInfo{10, 10, 0.1, Vec2(kNaN, 0.0)}), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(GridInfo{100000, 100000, 0.1, Vec2::Zero()}),
               std::invalid_argument);
}

TEST(OccupancyGridTest, GridForBoundsAddsMarginAndAlignsOrigin) {
  const GridInfo g = OccupancyGrid::GridForBounds(Vec2(0, 0), Vec2(20, 15));
  EXPECT_EQ(g.width, 220);
  EXPECT_EQ(g.height, 170);
  EXPECT_NEAR(g.origin.x(), -1.0, 1e-12);
  EXPECT_NEAR(g.origin.y(), -1.0, 1e-12);
  EXPECT_EQ(g.resolution_m, 0.1);

  // Unaligned bounds: the origin snaps down to a multiple of the resolution, the grid still
  // covers bounds + margin.
  const GridInfo u = OccupancyGrid::GridForBounds(Vec2(0.03, -0.27), Vec2(2.01, 1.0), 0.5, 0.05);
  EXPECT_NEAR(u.origin.x() / 0.05, std::round(u.origin.x() / 0.05), 1e-9);
  EXPECT_NEAR(u.origin.y() / 0.05, std::round(u.origin.y() / 0.05), 1e-9);
  EXPECT_LE(u.origin.x(), 0.03 - 0.5);
  EXPECT_LE(u.origin.y(), -0.27 - 0.5);
  EXPECT_GE(u.origin.x() + u.width * 0.05, 2.01 + 0.5);
  EXPECT_GE(u.origin.y() + u.height * 0.05, 1.0 + 0.5);
  EXPECT_GT(u.origin.x(), 0.03 - 0.5 - 0.05);

  EXPECT_EQ(OccupancyGrid::GridForBounds(Vec2(1, 0), Vec2(0, 1)).width, 0);
  EXPECT_EQ(OccupancyGrid::GridForBounds(Vec2(0, 0), Vec2(1, 1), -1.0).width, 0);
  EXPECT_EQ(OccupancyGrid::GridForBounds(Vec2(0, 0), Vec2(1, 1), 1.0, 0.0).width, 0);
  EXPECT_EQ(OccupancyGrid::GridForBounds(Vec2(0, 0), Vec2(kInf, 1)).width, 0);
  EXPECT_EQ(OccupancyGrid::GridForBounds(Vec2(0, 0), Vec2(1e4, 1e4)).width, 0);  // budget
}

TEST(OccupancyGridTest, FreshGridIsUnknown) {
  OccupancyGrid g(TenMetreGrid());
  EXPECT_EQ(g.Probability(Cell(3, 4)), 0.5);
  EXPECT_NEAR(g.Entropy(Cell(3, 4)), kLn2, 1e-15);
  EXPECT_NEAR(g.NormalizedEntropy(), 1.0, 1e-12);
  std::vector<int8_t> occ, ent;
  g.ToOccupancy(&occ);
  g.EntropyLayer(&ent);
  ASSERT_EQ(occ.size(), 10000u);
  ASSERT_EQ(ent.size(), 10000u);
  for (size_t i = 0; i < occ.size(); ++i) {
    ASSERT_EQ(occ[i], -1);
    ASSERT_EQ(ent[i], 100);
  }
  // Outside the grid: unknown.
  EXPECT_EQ(g.LogOdds(Cell(-1, 0)), 0.0f);
  EXPECT_EQ(g.Probability(Cell(100, 0)), 0.5);
}

TEST(OccupancyGridTest, ProbabilityAndEntropyKnownValuesAndSymmetry) {
  OccupancyGrid g(TenMetreGrid());
  const float ln3 = static_cast<float>(std::log(3.0));
  g.SetLogOdds(Cell(1, 1), ln3);
  g.SetLogOdds(Cell(2, 1), -ln3);
  const double p = g.Probability(Cell(1, 1));
  EXPECT_NEAR(p, 0.75, 1e-7);  // float ln 3
  EXPECT_NEAR(g.Probability(Cell(2, 1)), 1.0 - p, 1e-15);
  const double h = -0.75 * std::log(0.75) - 0.25 * std::log(0.25);
  EXPECT_NEAR(g.Entropy(Cell(1, 1)), h, 1e-7);
  EXPECT_NEAR(g.Entropy(Cell(2, 1)), g.Entropy(Cell(1, 1)), 1e-15);
  // Saturated values stay finite and ordered.
  g.SetLogOdds(Cell(3, 1), 1000.0f);  // clamped to l_max
  EXPECT_EQ(L(g, 3, 1), 10.0f);
  EXPECT_GT(g.Entropy(Cell(3, 1)), 0.0);
  EXPECT_LT(g.Entropy(Cell(3, 1)), 1e-3);
  EXPECT_LT(g.Probability(Cell(3, 1)), 1.0);
}

TEST(OccupancyGridTest, LayersMatchTheFormulasOnRandomValues) {
  OccupancyGrid g(TenMetreGrid());
  std::mt19937_64 rng(DeriveSeed(7, "layers"));
  for (int i = 0; i < 10000; ++i) {
    // Mix of small values (where round(100 P) changes fastest) and the full range.
    const double u = NormalSampler::Uniform(rng);
    const double l = (i % 2 == 0) ? (u - 0.5) * 1.0 : (u - 0.5) * 20.0;
    g.SetLogOdds(g.info().CellOfIndex(i), static_cast<float>(l));
  }
  std::vector<int8_t> occ, ent;
  g.ToOccupancy(&occ);
  g.EntropyLayer(&ent);
  double entropy_sum = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const Cell c = g.info().CellOfIndex(i);
    const double p = g.Probability(c);
    const double h = g.Entropy(c);
    entropy_sum += h;
    ASSERT_EQ(occ[i], static_cast<int8_t>(std::lround(100.0 * p))) << "L = " << L(g, c.x(), c.y());
    ASSERT_EQ(ent[i], static_cast<int8_t>(std::lround(100.0 * h / kLn2)))
        << "L = " << L(g, c.x(), c.y());
    ASSERT_GE(p, 0.0);
    ASSERT_LE(p, 1.0);
  }
  // The running sum interpolates H linearly in bins of 1/128 in L: error <= max|H''| h^2 / 8
  // = 0.25 / 128^2 / 8 = 1.9e-6 nats per cell, plus 2^-32 fixed-point rounding.
  EXPECT_NEAR(g.NormalizedEntropy(), entropy_sum / kLn2 / 10000.0, 2e-6 / kLn2);
}

TEST(OccupancyGridTest, HitRayFreesTraversedCellsAndMarksEndpoint) {
  OccupancyGrid g(TenMetreGrid());
  OneBeam beam{1.0f};
  std::vector<int> touched;
  const ScanIntegrationStats s = g.IntegrateScan(beam.View(), &touched);
  EXPECT_EQ(s.status, ScanStatus::kOk);
  EXPECT_EQ(s.rays_hit, 1);
  EXPECT_EQ(s.cells_updated, 11);
  for (int x = 50; x < 60; ++x) EXPECT_EQ(L(g, x, 50), -0.4f) << x;
  EXPECT_EQ(L(g, 60, 50), 0.85f);
  EXPECT_EQ(L(g, 61, 50), 0.0f);
  EXPECT_EQ(L(g, 49, 50), 0.0f);
  EXPECT_EQ(L(g, 55, 51), 0.0f);
  EXPECT_EQ(touched.size(), 11u);
}

TEST(OccupancyGridTest, NoReturnRaysAreFreeUpToRangeMax) {
  for (float r : {kInf, 2.0f, 7.5f}) {  // +Inf, == range_max, > range_max
    OccupancyGrid g(TenMetreGrid());
    OneBeam beam{r, M_PI / 2};  // +y
    const ScanIntegrationStats s = g.IntegrateScan(beam.View());
    EXPECT_EQ(s.rays_no_return, 1) << r;
    for (int y = 50; y <= 70; ++y) EXPECT_EQ(L(g, 50, y), -0.4f) << "r " << r << " y " << y;
    EXPECT_EQ(L(g, 50, 71), 0.0f) << r;
  }
}

TEST(OccupancyGridTest, InvalidRangesAreSkipped) {
  for (float r : {kNaN, -kInf, 0.05f, -1.0f}) {  // NaN, too close, below range_min
    OccupancyGrid g(TenMetreGrid());
    OneBeam beam{r};
    std::vector<int> touched;
    const ScanIntegrationStats s = g.IntegrateScan(beam.View(), &touched);
    EXPECT_EQ(s.status, ScanStatus::kOk);
    EXPECT_EQ(s.rays_skipped, 1) << r;
    EXPECT_TRUE(touched.empty());
    EXPECT_NEAR(g.NormalizedEntropy(), 1.0, 1e-12);
  }
  // range_min itself is a valid return.
  OccupancyGrid g(TenMetreGrid());
  OneBeam beam{0.1f};
  EXPECT_EQ(g.IntegrateScan(beam.View()).rays_hit, 1);
  EXPECT_EQ(L(g, 50, 50), -0.4f);
  EXPECT_EQ(L(g, 51, 50), 0.85f);
}

TEST(OccupancyGridTest, RayWithinOneCellOnlyMarksThatCellOccupied) {
  OccupancyGrid g(TenMetreGrid());
  OneBeam beam{0.02f};
  ScanView v = beam.View();
  v.range_min_m = 0.0;
  g.IntegrateScan(v);
  EXPECT_EQ(L(g, 50, 50), 0.85f);
  EXPECT_EQ(L(g, 51, 50), 0.0f);
}

TEST(OccupancyGridTest, ValuesClampAfterManyUpdatesAndStopBeingTouched) {
  OccupancyGrid g(TenMetreGrid());
  OneBeam beam{1.0f, M_PI};
  std::vector<int> touched;
  for (int i = 0; i < 100; ++i) g.IntegrateScan(beam.View(), &touched);
  for (int x = 41; x <= 50; ++x) EXPECT_EQ(L(g, x, 50), -10.0f) << x;
  EXPECT_EQ(L(g, 40, 50), 10.0f);
  EXPECT_TRUE(touched.empty());  // every cell on the ray is saturated
  EXPECT_NEAR(g.Probability(Cell(40, 50)), 1.0 / (1.0 + std::exp(-10.0)), 1e-12);

  OccupancyGridConfig tight;
  tight.l_min = -1.0;
  tight.l_max = 2.0;
  OccupancyGrid t(TenMetreGrid(), tight);
  for (int i = 0; i < 10; ++i) t.IntegrateScan(beam.View());
  EXPECT_EQ(L(t, 45, 50), -1.0f);
  EXPECT_EQ(L(t, 40, 50), 2.0f);
}

TEST(OccupancyGridTest, EachRayUpdatesACellOnce) {
  // A diagonal ray: Bresenham visits 11 distinct cells; each gets exactly one increment.
  OccupancyGrid g(TenMetreGrid());
  OneBeam beam{static_cast<float>(std::sqrt(2.0)), M_PI / 4};
  const ScanIntegrationStats s = g.IntegrateScan(beam.View());
  EXPECT_EQ(s.cells_updated, 11);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(L(g, 50 + k, 50 + k), -0.4f) << k;
  EXPECT_EQ(L(g, 60, 60), 0.85f);
  // Two identical rays: two increments on each cell.
  OccupancyGrid h(TenMetreGrid());
  const float ranges[2] = {1.0f, 1.0f};
  ScanView v = beam.View();
  v.angle_min_rad = 0.0;
  v.angle_increment_rad = 0.0;
  v.ranges = ranges;
  v.count = 2;
  h.IntegrateScan(v);
  EXPECT_EQ(L(h, 55, 50), -0.4f + -0.4f);
  EXPECT_EQ(L(h, 60, 50), 0.85f + 0.85f);
}

TEST(OccupancyGridTest, OddAngleLayouts) {
  // Negative increment from +pi: rays at pi, pi/2, 0.
  const float ranges[3] = {1.0f, 2.0f, 3.0f};
  const OneBeam beam{0.0f};
  ScanView v = beam.View();
  v.ranges = ranges;
  v.count = 3;
  v.range_max_m = 5.0;
  v.angle_min_rad = M_PI;
  v.angle_increment_rad = -M_PI / 2;
  OccupancyGrid g(TenMetreGrid());
  EXPECT_EQ(g.IntegrateScan(v).rays_hit, 3);
  EXPECT_EQ(L(g, 40, 50), 0.85f);  // pi, 1 m
  EXPECT_EQ(L(g, 50, 70), 0.85f);  // pi/2, 2 m
  EXPECT_EQ(L(g, 80, 50), 0.85f);  // 0, 3 m
  EXPECT_EQ(L(g, 50, 30), 0.0f);   // no ray towards -y

  // angle_min != -pi, angles beyond 2 pi wrap naturally: 0.3 + 2 pi.
  OccupancyGrid w(TenMetreGrid());
  const OneBeam two{2.0f};
  ScanView one = two.View();
  one.range_max_m = 5.0;
  one.angle_min_rad = 0.3 + 2 * M_PI;
  w.IntegrateScan(one);
  const Vec2 end = Vec2(5.05, 5.05) + 2.0 * Vec2(std::cos(0.3), std::sin(0.3));
  EXPECT_EQ(w.LogOdds(w.info().WorldToCell(end)), 0.85f);

  // An empty scan is valid and changes nothing.
  OccupancyGrid e(TenMetreGrid());
  ScanView empty = beam.View();
  empty.count = 0;
  empty.ranges = nullptr;
  EXPECT_EQ(e.IntegrateScan(empty).status, ScanStatus::kOk);
}

TEST(OccupancyGridTest, RaysLeavingTheGridAreClipped) {
  OccupancyGrid g(TenMetreGrid());
  const OneBeam beam{kInf};
  ScanView v = beam.View();
  v.origin = Vec2(9.55, 5.05);  // cell (95, 50), 0.45 m from the right edge
  v.range_max_m = 3.0;
  float ranges[2] = {kInf, 2.0f};
  v.ranges = ranges;
  v.count = 2;
  v.angle_increment_rad = 0.5;  // second ray at 0.5 rad, hits outside the grid
  const ScanIntegrationStats s = g.IntegrateScan(v);
  EXPECT_EQ(s.rays_clipped, 2);
  for (int x = 95; x < 100; ++x) EXPECT_EQ(L(g, x, 50), -0.4f - (x == 95 ? 0.4f : 0.0f)) << x;
  std::vector<int8_t> occ;
  g.ToOccupancy(&occ);
  for (int8_t o : occ) EXPECT_LE(o, 50);  // no endpoint inside the grid

  // Origin outside the grid: nothing is integrated.
  OccupancyGrid out(TenMetreGrid());
  v.origin = Vec2(10.5, 5.0);
  EXPECT_EQ(out.IntegrateScan(v).status, ScanStatus::kOriginOutsideGrid);
  v.origin = Vec2(-1e300, 5.0);
  EXPECT_EQ(out.IntegrateScan(v).status, ScanStatus::kOriginOutsideGrid);
  EXPECT_NEAR(out.NormalizedEntropy(), 1.0, 1e-12);
}

TEST(OccupancyGridTest, InvalidScansAreRejected) {
  OccupancyGrid g(TenMetreGrid());
  const OneBeam beam{1.0f};
  const ScanView good = beam.View();
  std::vector<ScanView> bad(7, good);
  bad[0].origin.x() = kNaN;
  bad[1].angle_min_rad = kInf;
  bad[2].angle_increment_rad = kNaN;
  bad[3].range_max_m = bad[3].range_min_m;
  bad[4].range_min_m = -0.1;
  bad[5].ranges = nullptr;
  bad[6].count = -3;
  for (size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(g.IntegrateScan(bad[i]).status, ScanStatus::kInvalidScan) << i;
  }
  EXPECT_NEAR(g.NormalizedEntropy(), 1.0, 1e-12);
}

// A scan of ranges->size() rays over `span_rad` from -pi, from a random origin in [3, 7]^2 with
// random ranges in [0.2, 4.2] m (range_max 3.5 m: some rays return nothing).
ScanView RandomScan(std::mt19937_64* rng, double span_rad, std::vector<float>* ranges) {
  for (float& r : *ranges) r = static_cast<float>(0.2 + 4.0 * NormalSampler::Uniform(*rng));
  ScanView v;
  v.origin =
      Vec2(3.0 + 4.0 * NormalSampler::Uniform(*rng), 3.0 + 4.0 * NormalSampler::Uniform(*rng));
  v.angle_min_rad = -M_PI;
  v.angle_increment_rad = span_rad / static_cast<double>(ranges->size());
  v.ranges = ranges->data();
  v.count = static_cast<int>(ranges->size());
  v.range_min_m = 0.1;
  v.range_max_m = 3.5;
  return v;
}

TEST(OccupancyGridTest, TouchedCellsAreExactlyTheChangedCells) {
  OccupancyGrid g(TenMetreGrid());
  std::mt19937_64 rng(DeriveSeed(3, "touched"));
  std::vector<float> ranges(90);
  for (int scan = 0; scan < 30; ++scan) {
    const ScanView v = RandomScan(&rng, 2 * M_PI, &ranges);
    const std::vector<float> before = g.log_odds();
    std::vector<int> touched;
    g.IntegrateScan(v, &touched);
    std::set<int> changed;
    for (size_t i = 0; i < before.size(); ++i) {
      if (before[i] != g.log_odds()[i]) changed.insert(static_cast<int>(i));
    }
    const std::set<int> listed(touched.begin(), touched.end());
    ASSERT_EQ(listed.size(), touched.size()) << "duplicates in touched_cells";
    ASSERT_EQ(listed, changed);
  }
}

// The rows whose stamps differ between two stamp vectors of one height.
std::set<int> RowsWithNewStamps(const std::vector<uint64_t>& before,
                                const std::vector<uint64_t>& after) {
  std::set<int> rows;
  for (size_t y = 0; y < after.size(); ++y) {
    if (before[y] != after[y]) rows.insert(static_cast<int>(y));
  }
  return rows;
}

TEST(OccupancyGridTest, RowStampsChangeExactlyInRowsWhoseValuesChanged) {
  OccupancyGrid g(TenMetreGrid());
  ASSERT_EQ(g.row_stamps().size(), 100u);
  std::mt19937_64 rng(DeriveSeed(4, "row_stamps"));
  std::vector<float> ranges(90);
  for (int scan = 0; scan < 30; ++scan) {
    // Scans 20..29 cover less than a half circle: most rows stay unchanged.
    const ScanView v = RandomScan(&rng, scan < 20 ? 2 * M_PI : 0.5, &ranges);
    const std::vector<float> values_before = g.log_odds();
    const std::vector<uint64_t> stamps_before = g.row_stamps();
    g.IntegrateScan(v);
    std::set<int> changed_rows;
    for (size_t i = 0; i < values_before.size(); ++i) {
      if (values_before[i] != g.log_odds()[i]) changed_rows.insert(static_cast<int>(i / 100));
    }
    ASSERT_EQ(RowsWithNewStamps(stamps_before, g.row_stamps()), changed_rows) << scan;
  }

  // SetLogOdds: the same value (also after clamping) keeps the stamp, a new one changes only
  // that row's.
  const Cell c(7, 42);
  g.SetLogOdds(c, 3.0f);
  std::vector<uint64_t> stamps = g.row_stamps();
  g.SetLogOdds(c, 3.0f);
  g.SetLogOdds(Cell(8, 43), g.LogOdds(Cell(8, 43)));
  g.SetLogOdds(Cell(-1, 43), 1.0f);  // outside: ignored
  g.SetLogOdds(Cell(8, 43), kNaN);   // ignored
  EXPECT_EQ(g.row_stamps(), stamps);
  g.SetLogOdds(Cell(9, 44), 99.0f);
  stamps = g.row_stamps();
  g.SetLogOdds(Cell(9, 44), 50.0f);  // both clamp to l_max
  EXPECT_EQ(g.row_stamps(), stamps);
  g.SetLogOdds(c, -3.0f);
  EXPECT_EQ(RowsWithNewStamps(stamps, g.row_stamps()), std::set<int>{42});
}

TEST(OccupancyGridTest, EqualRowStampsMeanEqualRowsAcrossGridsAndCopies) {
  OccupancyGrid a(TenMetreGrid());
  const OccupancyGrid b(TenMetreGrid());
  // Separately built grids share no stamp, even when both are all unknown.
  for (size_t y = 0; y < 100; ++y) ASSERT_NE(a.row_stamps()[y], b.row_stamps()[y]) << y;
  a.IntegrateScan(OneBeam{1.0f}.View());
  OccupancyGrid copy = a;
  EXPECT_EQ(copy.row_stamps(), a.row_stamps());
  // The copy and the original changed differently in row 50: neither keeps the shared stamp,
  // and they differ from each other.
  const uint64_t shared = a.row_stamps()[50];
  copy.SetLogOdds(Cell(20, 50), 1.0f);
  a.SetLogOdds(Cell(20, 50), -1.0f);
  EXPECT_NE(copy.row_stamps()[50], shared);
  EXPECT_NE(a.row_stamps()[50], shared);
  EXPECT_NE(copy.row_stamps()[50], a.row_stamps()[50]);
  for (size_t y = 0; y < 100; ++y) {
    if (y == 50) continue;
    EXPECT_EQ(copy.row_stamps()[y], a.row_stamps()[y]) << y;
  }
  // Growing moves rows: every row gets a new stamp.
  const std::vector<uint64_t> before = a.row_stamps();
  ASSERT_TRUE(a.GrowToContain(Vec2(-1.0, -1.0), Vec2(1.0, 1.0)));
  ASSERT_EQ(static_cast<int>(a.row_stamps().size()), a.info().height);
  for (uint64_t stamp : a.row_stamps()) {
    EXPECT_EQ(std::count(before.begin(), before.end(), stamp), 0);
  }
}

TEST(OccupancyGridTest, CoverageCountsObservedReachableCells) {
  OccupancyGrid g(TenMetreGrid());
  std::vector<uint8_t> reachable(10000, 0);
  for (int x = 50; x < 70; ++x) reachable[g.info().Index(Cell(x, 50))] = 1;  // 20 cells
  EXPECT_EQ(g.Coverage(reachable), 0.0);
  g.IntegrateScan(OneBeam{1.0f}.View());  // observes x = 50..60
  EXPECT_DOUBLE_EQ(g.Coverage(reachable), 11.0 / 20.0);
  EXPECT_TRUE(std::isnan(g.Coverage(std::vector<uint8_t>(99, 1))));
  EXPECT_TRUE(std::isnan(g.Coverage(std::vector<uint8_t>(10000, 0))));
}

TEST(OccupancyGridTest, GrowToContainKeepsValuesAndAlignment) {
  OccupancyGrid g(GridInfo{60, 40, 0.1, Vec2(1.0, 2.0)});
  std::mt19937_64 rng(DeriveSeed(5, "grow"));
  std::vector<float> ranges(60);
  for (float& r : ranges) r = static_cast<float>(0.3 + 2.0 * NormalSampler::Uniform(rng));
  ScanView v;
  v.origin = Vec2(4.0, 4.0);
  v.angle_min_rad = -M_PI;
  v.angle_increment_rad = 2 * M_PI / 60;
  v.ranges = ranges.data();
  v.count = 60;
  v.range_min_m = 0.1;
  v.range_max_m = 2.5;
  g.IntegrateScan(v);
  const OccupancyGrid before = g;

  ASSERT_TRUE(g.GrowToContain(Vec2(-0.55, 1.0), Vec2(12.0, 3.0), 0.3));
  const GridInfo& info = g.info();
  EXPECT_EQ(info.resolution_m, 0.1);
  EXPECT_NEAR(info.origin.x() / 0.1, std::round(info.origin.x() / 0.1), 1e-6);
  EXPECT_NEAR(info.origin.y() / 0.1, std::round(info.origin.y() / 0.1), 1e-6);
  EXPECT_LE(info.origin.x(), -0.55);
  EXPECT_LE(info.origin.y(), 1.0);
  EXPECT_GE(info.origin.x() + info.width * 0.1, 12.0);
  EXPECT_NEAR(info.origin.y() + info.height * 0.1, 6.0, 1e-9);  // did not need to grow up
  for (int i = 0; i < before.info().NumCells(); ++i) {
    const Vec2 centre = before.info().CellCenter(before.info().CellOfIndex(i));
    ASSERT_EQ(g.LogOdds(info.WorldToCell(centre)), before.log_odds()[i]) << i;
  }
  int known = 0;
  for (float l : g.log_odds()) known += l != 0.0f;
  int known_before = 0;
  for (float l : before.log_odds()) known_before += l != 0.0f;
  EXPECT_EQ(known, known_before);
  double h = 0.0;
  for (int i = 0; i < info.NumCells(); ++i) h += g.Entropy(info.CellOfIndex(i));
  EXPECT_NEAR(g.NormalizedEntropy(), h / kLn2 / info.NumCells(), 2e-6 / kLn2);

  // The new area takes scans.
  v.origin = Vec2(10.0, 2.5);
  EXPECT_EQ(g.IntegrateScan(v).status, ScanStatus::kOk);

  // Already inside: unchanged. Bad inputs: refused, unchanged.
  const GridInfo grown = g.info();
  EXPECT_TRUE(g.GrowToContain(Vec2(2.0, 2.0), Vec2(3.0, 3.0)));
  EXPECT_TRUE(g.info() == grown);
  EXPECT_FALSE(g.GrowToContain(Vec2(3.0, 3.0), Vec2(2.0, 2.0)));
  EXPECT_FALSE(g.GrowToContain(Vec2(kNaN, 0.0), Vec2(2.0, 2.0)));
  EXPECT_FALSE(g.GrowToContain(Vec2(0.0, 0.0), Vec2(2.0, 2.0), -1.0));
  EXPECT_FALSE(g.GrowToContain(Vec2(-1e6, -1e6), Vec2(1e6, 1e6)));
  EXPECT_TRUE(g.info() == grown);
}

}  // namespace
}  // namespace entropy_explorer::mapping
