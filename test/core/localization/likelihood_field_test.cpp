#include "entropy_explorer/core/localization/likelihood_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace entropy_explorer::localization {
namespace {

mapping::OccupancyGrid MakeGrid(int w, int h) {
  GridInfo info;
  info.width = w;
  info.height = h;
  info.resolution_m = 0.1;
  info.origin = Vec2(-1.0, -2.0);
  return mapping::OccupancyGrid(info);
}

// Writes `value` to `cell` and records the index as touched (as IntegrateScan would).
void Set(mapping::OccupancyGrid* grid, const Cell& cell, float value, std::vector<int>* touched) {
  grid->SetLogOdds(cell, value);
  touched->push_back(grid->info().Index(cell));
}

double BruteForceDistance(const mapping::OccupancyGrid& grid, const Cell& c, double threshold,
                          double cap) {
  double best = cap;
  const GridInfo& info = grid.info();
  for (int i = 0; i < info.NumCells(); ++i) {
    if (grid.log_odds()[i] < threshold) continue;
    best = std::min(best, (info.CellCenter(info.CellOfIndex(i)) - info.CellCenter(c)).norm());
  }
  return best;
}

TEST(LikelihoodFieldConfigTest, DefaultsValidateAndEveryBadValueIsNamed) {
  EXPECT_TRUE(LikelihoodFieldConfig().Validate().empty());
  LikelihoodFieldConfig c;
  c.sigma_hit_m = 0.0;
  c.z_rand = 0.0;
  c.beams = 0;
  c.beam_weight = 1.5;
  c.occupied_log_odds = 0.5;  // below known_log_odds
  c.max_distance_m = -1.0;
  c.obstacle_hits = -1;
  c.frontier_radius_m = -0.1;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 8u);
  for (const char* field : {"sigma_hit_m", "z_rand", "beams", "beam_weight", "occupied_log_odds",
                            "max_distance_m", "obstacle_hits", "frontier_radius_m"}) {
    bool found = false;
    for (const std::string& m : e) found |= m.find(field) != std::string::npos;
    EXPECT_TRUE(found) << field;
  }
  EXPECT_THROW(LikelihoodField{c}, std::invalid_argument);
}

TEST(LikelihoodFieldTest, DistancesMatchABruteForceNearestObstacleSearch) {
  mapping::OccupancyGrid grid = MakeGrid(40, 30);
  std::mt19937_64 rng(3);
  std::vector<int> touched;
  for (int k = 0; k < 25; ++k) {
    Set(&grid, Cell(rng() % 40, rng() % 30), 5.0f, &touched);
  }
  LikelihoodFieldConfig config;
  LikelihoodField field(config);
  field.Update(grid, nullptr);
  EXPECT_EQ(field.obstacle_cells(), [&] {
    int n = 0;
    for (float v : grid.log_odds()) n += v >= config.occupied_log_odds;
    return n;
  }());
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) {
      EXPECT_NEAR(field.Distance(Cell(x, y)),
                  BruteForceDistance(grid, Cell(x, y), config.occupied_log_odds,
                                     config.max_distance_m),
                  1e-5)
          << x << ", " << y;
    }
  }
}

TEST(LikelihoodFieldTest, IncrementalUpdatesEqualAFullRebuildAfterRandomEdits) {
  mapping::OccupancyGrid grid = MakeGrid(60, 50);
  LikelihoodFieldConfig config;
  LikelihoodField incremental(config);
  incremental.Update(grid, nullptr);
  std::mt19937_64 rng(11);
  for (int round = 0; round < 40; ++round) {
    std::vector<int> touched;
    // A burst of edits in one region (as a scan makes), some clearing earlier obstacles.
    const int cx = rng() % 60, cy = rng() % 50;
    for (int k = 0; k < 15; ++k) {
      const Cell c(std::clamp<int>(cx + static_cast<int>(rng() % 11) - 5, 0, 59),
                   std::clamp<int>(cy + static_cast<int>(rng() % 11) - 5, 0, 49));
      const float values[] = {5.0f, 2.5f, 1.5f, -3.0f, 0.0f};
      Set(&grid, c, values[rng() % 5], &touched);
    }
    incremental.Update(grid, &touched);
    LikelihoodField full(config);
    full.Update(grid, nullptr);
    ASSERT_EQ(incremental.obstacle_cells(), full.obstacle_cells());
    for (int y = 0; y < 50; ++y) {
      for (int x = 0; x < 60; ++x) {
        ASSERT_EQ(incremental.Distance(Cell(x, y)), full.Distance(Cell(x, y)))
            << "round " << round << " cell " << x << ", " << y;
        const Vec2 p = grid.info().CellCenter(Cell(x, y));
        ASSERT_EQ(incremental.LogLikelihoodAtPoint(p), full.LogLikelihoodAtPoint(p));
      }
    }
  }
}

TEST(LikelihoodFieldTest, TableFollowsTheMixtureAndUnknownCellsScoreTheUnknownValue) {
  mapping::OccupancyGrid grid = MakeGrid(20, 20);
  std::vector<int> touched;
  Set(&grid, Cell(10, 10), 5.0f, &touched);
  for (int x = 11; x <= 14; ++x) Set(&grid, Cell(x, 10), -3.0f, &touched);
  LikelihoodFieldConfig config;
  LikelihoodField field(config);
  field.Update(grid, nullptr);
  const GridInfo& info = grid.info();
  const double s = config.sigma_hit_m;
  for (int x = 10; x <= 14; ++x) {
    const double d = std::min((x - 10) * 0.1, config.max_distance_m);
    const double expected = std::log(config.z_hit * std::exp(-0.5 * d * d / (s * s)) /
                                         (std::sqrt(2.0 * M_PI) * s) +
                                     config.z_rand / config.z_max_m);
    EXPECT_NEAR(field.LogLikelihoodAtPoint(info.CellCenter(Cell(x, 10))), expected, 1e-5);
  }
  const double unknown = field.LogLikelihoodAt(config.unknown_distance_m);
  EXPECT_NEAR(field.LogLikelihoodAtPoint(info.CellCenter(Cell(10, 12))), unknown, 1e-6);
  EXPECT_NEAR(field.LogLikelihoodAtPoint(Vec2(100.0, 100.0)), unknown, 1e-6);
  EXPECT_FALSE(field.KnownAt(info.CellCenter(Cell(10, 12))));
  EXPECT_TRUE(field.KnownAt(info.CellCenter(Cell(12, 10))));
}

TEST(LikelihoodFieldTest, BatchScoresEqualTheBruteForceReferenceForAnyHeading) {
  mapping::OccupancyGrid grid = MakeGrid(80, 80);
  std::mt19937_64 rng(5);
  std::vector<int> touched;
  for (int i = 0; i < 80; ++i) {
    Set(&grid, Cell(i, 5), 6.0f, &touched);   // a wall
    Set(&grid, Cell(70, i), 6.0f, &touched);  // another
  }
  for (int k = 0; k < 2000; ++k) Set(&grid, Cell(rng() % 80, rng() % 80), -2.0f, &touched);
  LikelihoodFieldConfig config;
  config.min_obstacle_cells = 0;
  LikelihoodField field(config);
  field.Update(grid, nullptr);
  BeamEndpoints beams;
  for (int j = 0; j < 30; ++j) {
    const double a = j * 2.0 * M_PI / 30.0;
    const double r = 0.5 + 0.1 * (rng() % 40);
    beams.x.push_back(r * std::cos(a));
    beams.y.push_back(r * std::sin(a));
  }
  const int n = 50;
  std::vector<double> x(n), y(n), fast(n), slow(n);
  for (int i = 0; i < n; ++i) {
    // Off the cell boundaries, where the two floor() computations may round differently.
    x[i] = 1.0123 + 0.05 * (rng() % 100);
    y[i] = -0.9871 + 0.05 * (rng() % 100);
  }
  for (double yaw : {0.0, 0.7, -2.5}) {
    field.LogLikelihoods(x.data(), y.data(), n, yaw, nullptr, beams, fast.data());
    field.LogLikelihoodsBruteForce(x.data(), y.data(), n, yaw, beams, slow.data());
    for (int i = 0; i < n; ++i) EXPECT_NEAR(fast[i], slow[i], 1e-4) << "yaw " << yaw;
    std::vector<double> yaws(n, yaw), per_pose(n);
    field.LogLikelihoods(x.data(), y.data(), n, 0.0, yaws.data(), beams, per_pose.data());
    for (int i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(per_pose[i], fast[i]);
  }
}

TEST(LikelihoodFieldTest, ActiveOnlyOnceTheMapHasEnoughObstacleCells) {
  mapping::OccupancyGrid grid = MakeGrid(30, 30);
  LikelihoodFieldConfig config;
  config.min_obstacle_cells = 10;
  LikelihoodField field(config);
  std::vector<int> touched;
  for (int x = 0; x < 9; ++x) Set(&grid, Cell(x, 3), 5.0f, &touched);
  Set(&grid, Cell(9, 3), 1.5f, &touched);  // known, but too weak to be an obstacle
  field.Update(grid, nullptr);
  EXPECT_FALSE(field.Active());
  touched.clear();
  Set(&grid, Cell(9, 3), 2.5f, &touched);
  field.Update(grid, &touched);
  EXPECT_TRUE(field.Active());
}

// RayCrossesObstacle: a wall across the grid at x = 1.0 m (cells 20, 0.1 m cells from x = -1).
// A ray through it crosses; one that stops before it, or ends within the margin behind its
// near face, does not; nothing crosses before the first Update.
TEST(LikelihoodFieldTest, RayCrossesObstacleOnlyThroughAWallBeforeTheMargin) {
  mapping::OccupancyGrid grid = MakeGrid(40, 40);
  LikelihoodFieldConfig config;
  config.min_obstacle_cells = 1;
  LikelihoodField field(config);
  EXPECT_FALSE(field.RayCrossesObstacle(Vec2(0.0, 0.0), Vec2(2.0, 0.0), 0.3));
  std::vector<int> touched;
  for (int y = 0; y < 40; ++y) Set(&grid, Cell(20, y), 5.0f, &touched);  // x in [1.0, 1.1)
  field.Update(grid, nullptr);
  EXPECT_TRUE(field.RayCrossesObstacle(Vec2(0.0, 0.0), Vec2(2.0, 0.0), 0.3));
  EXPECT_TRUE(field.RayCrossesObstacle(Vec2(0.0, 0.0), Vec2(2.0, 1.0), 0.3));  // slanted
  EXPECT_TRUE(field.RayCrossesObstacle(Vec2(2.0, 0.0), Vec2(0.0, 0.0), 0.3));  // either way
  EXPECT_FALSE(field.RayCrossesObstacle(Vec2(0.0, 0.0), Vec2(0.9, 0.0), 0.3));  // stops before
  EXPECT_FALSE(field.RayCrossesObstacle(Vec2(0.0, 0.0), Vec2(1.25, 0.0), 0.3));  // within margin
  EXPECT_TRUE(field.RayCrossesObstacle(Vec2(0.0, 0.0), Vec2(1.25, 0.0), 0.1));
  EXPECT_FALSE(field.RayCrossesObstacle(Vec2(0.0, 0.0), Vec2(0.0, 1.5), 0.0));  // parallel
  EXPECT_FALSE(field.RayCrossesObstacle(Vec2(0.0, 0.0), Vec2(0.0, 0.0), 0.0));  // no length
  // Off the grid the ray crosses nothing, and it still finds the wall where it is on the grid.
  EXPECT_FALSE(field.RayCrossesObstacle(Vec2(-5.0, -5.0), Vec2(-5.0, 5.0), 0.0));
  EXPECT_TRUE(field.RayCrossesObstacle(Vec2(-3.0, 0.0), Vec2(5.0, 0.0), 0.3));
}

// LineOfSightKnownFree: a grid of 0.1 m cells from (-1, -2), known free (L = -2) in
// x in [-1, 2), y in [-2, 1), with a wall at x in [1.0, 1.1); everything else untouched.
TEST(LikelihoodFieldTest, LineOfSightKnownFreeOnlyOverKnownFreeCells) {
  mapping::OccupancyGrid grid = MakeGrid(40, 40);
  LikelihoodFieldConfig config;
  config.min_obstacle_cells = 1;
  config.fill_ray_gaps = false;
  LikelihoodField field(config);
  EXPECT_FALSE(field.LineOfSightKnownFree(Vec2(0.0, 0.0), Vec2(0.5, 0.0), 0.0)) << "no Update";
  std::vector<int> touched;
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 30; ++x) Set(&grid, Cell(x, y), x == 20 ? 5.0f : -2.0f, &touched);
  }
  field.Update(grid, nullptr);
  EXPECT_TRUE(field.LineOfSightKnownFree(Vec2(0.0, 0.0), Vec2(0.8, 0.0), 0.0));
  EXPECT_TRUE(field.LineOfSightKnownFree(Vec2(0.8, 0.5), Vec2(-0.8, -1.5), 0.0));  // slanted
  EXPECT_FALSE(field.LineOfSightKnownFree(Vec2(0.0, 0.0), Vec2(1.5, 0.0), 0.0)) << "the wall";
  EXPECT_FALSE(field.LineOfSightKnownFree(Vec2(1.5, 0.0), Vec2(0.0, 0.0), 0.0)) << "either way";
  // The margin ends the line before the wall; a longer line still reaches it.
  EXPECT_TRUE(field.LineOfSightKnownFree(Vec2(0.0, 0.0), Vec2(1.5, 0.0), 0.6));
  EXPECT_FALSE(field.LineOfSightKnownFree(Vec2(0.0, 0.0), Vec2(1.5, 0.0), 0.3));
  // Untouched cells (y >= 1) and cells off the grid are not known free.
  EXPECT_FALSE(field.LineOfSightKnownFree(Vec2(0.0, 0.0), Vec2(0.0, 1.5), 0.0));
  EXPECT_FALSE(field.LineOfSightKnownFree(Vec2(-0.5, 0.0), Vec2(-1.5, 0.0), 0.0));
  // Not longer than the margin: nothing left to be blocked.
  EXPECT_TRUE(field.LineOfSightKnownFree(Vec2(0.0, 0.0), Vec2(0.0, 1.5), 2.0));
  EXPECT_TRUE(field.LineOfSightKnownFree(Vec2(0.0, 0.0), Vec2(0.0, 0.0), 0.0));
}

// KnownFreeAt (the recovery's near candidates) and KnownFreeCells (its map-wide ones) must be
// the same predicate: every cell centre agrees, at clearances below and beyond max_distance_m.
TEST(LikelihoodFieldTest, KnownFreeAtAgreesWithKnownFreeCells) {
  mapping::OccupancyGrid grid = MakeGrid(40, 30);
  std::mt19937_64 rng(5);
  std::vector<int> touched;
  for (int k = 0; k < 600; ++k) Set(&grid, Cell(rng() % 40, rng() % 30), -2.0f, &touched);
  for (int k = 0; k < 40; ++k) Set(&grid, Cell(rng() % 40, rng() % 30), 5.0f, &touched);
  LikelihoodField field{LikelihoodFieldConfig()};
  EXPECT_FALSE(field.KnownFreeAt(Vec2(0.0, 0.0), 0.0)) << "before any update";
  field.Update(grid, nullptr);
  const GridInfo& info = grid.info();
  for (const double clearance : {0.0, 0.1, 0.3, 100.0}) {
    std::vector<char> listed(info.NumCells(), 0);
    const std::vector<int> cells = field.KnownFreeCells(clearance);
    for (int i : cells) listed[i] = 1;
    int agree = 0;
    for (int i = 0; i < info.NumCells(); ++i) {
      const Vec2 centre = info.CellCenter(info.CellOfIndex(i));
      agree += field.KnownFreeAt(centre, clearance) == (listed[i] != 0) ? 1 : 0;
    }
    EXPECT_EQ(agree, info.NumCells()) << "clearance " << clearance;
    if (clearance == 0.1) {
      EXPECT_GT(cells.size(), 100u);
    }
  }
  EXPECT_FALSE(field.KnownFreeAt(info.origin - Vec2(1.0, 1.0), 0.0)) << "outside the grid";
}

// Endpoint counts on `grid`'s GridInfo, every count 0.
mapping::HitCounts CountsAt(const mapping::OccupancyGrid& grid) {
  mapping::HitCounts hits;
  hits.Reset(grid.info());
  return hits;
}

// One endpoint in `cell`, from a one-ray scan ending on the cell's centre.
void AddHit(mapping::HitCounts* hits, const Cell& cell, std::vector<int>* touched) {
  const float range = 0.5f;
  mapping::ScanView v;
  v.origin = hits->info().CellCenter(cell) - Vec2(0.5, 0.0);
  v.ranges = &range;
  v.count = 1;
  v.range_min_m = 0.1;
  v.range_max_m = 5.0;
  ASSERT_EQ(hits->AddEndpoints(v, touched), 1);
}

TEST(LikelihoodFieldTest, WithObstacleHitsAnObstacleIsACountedCellTheRaysDoNotCallFree) {
  mapping::OccupancyGrid grid = MakeGrid(30, 20);
  mapping::HitCounts hits = CountsAt(grid);
  std::vector<int> touched;
  // (5, 5): 2 hits, unknown log-odds -> obstacle. (8, 5): 2 hits but known free -> none.
  // (11, 5): 1 hit, log-odds above occupied_log_odds -> known, no obstacle. (14, 5): 3 hits,
  // weakly free (above -known_log_odds) -> obstacle.
  for (int k = 0; k < 2; ++k) {
    AddHit(&hits, Cell(5, 5), &touched);
    AddHit(&hits, Cell(8, 5), &touched);
  }
  AddHit(&hits, Cell(11, 5), &touched);
  for (int k = 0; k < 3; ++k) AddHit(&hits, Cell(14, 5), &touched);
  Set(&grid, Cell(8, 5), -3.0f, &touched);
  Set(&grid, Cell(11, 5), 5.0f, &touched);
  Set(&grid, Cell(14, 5), -0.5f, &touched);
  LikelihoodFieldConfig config;
  config.obstacle_hits = 2;
  config.min_obstacle_cells = 0;
  LikelihoodField field(config);
  field.Update(grid, nullptr, &hits);
  EXPECT_EQ(field.obstacle_cells(), 2);
  EXPECT_EQ(field.Distance(Cell(5, 5)), 0.0f);
  EXPECT_EQ(field.Distance(Cell(14, 5)), 0.0f);
  EXPECT_GT(field.Distance(Cell(8, 5)), 0.0f);
  EXPECT_GT(field.Distance(Cell(11, 5)), 0.0f);
  EXPECT_TRUE(field.KnownAt(grid.info().CellCenter(Cell(11, 5))));
  EXPECT_TRUE(field.KnownAt(grid.info().CellCenter(Cell(5, 5))));
  // The log-odds rule on the same grid sees only (11, 5).
  LikelihoodFieldConfig by_log_odds = config;
  by_log_odds.obstacle_hits = 0;
  LikelihoodField classic(by_log_odds);
  classic.Update(grid, nullptr);
  EXPECT_EQ(classic.obstacle_cells(), 1);
  EXPECT_EQ(classic.Distance(Cell(11, 5)), 0.0f);
}

TEST(LikelihoodFieldTest, WithObstacleHitsUpdateRefusesMissingOrMisalignedCounts) {
  mapping::OccupancyGrid grid = MakeGrid(30, 20);
  LikelihoodFieldConfig config;
  config.obstacle_hits = 2;
  LikelihoodField field(config);
  EXPECT_THROW(field.Update(grid, nullptr), std::invalid_argument);
  mapping::HitCounts other;
  other.Reset(MakeGrid(31, 20).info());
  EXPECT_THROW(field.Update(grid, nullptr, &other), std::invalid_argument);
  const mapping::HitCounts hits = CountsAt(grid);
  EXPECT_NO_THROW(field.Update(grid, nullptr, &hits));
  LikelihoodFieldConfig bad = config;
  bad.obstacle_hits = -1;
  EXPECT_THROW(LikelihoodField{bad}, std::invalid_argument);
  bad.obstacle_hits = 70000;
  EXPECT_THROW(LikelihoodField{bad}, std::invalid_argument);
}

TEST(LikelihoodFieldTest, WithObstacleHitsIncrementalUpdatesEqualAFullRebuild) {
  mapping::OccupancyGrid grid = MakeGrid(50, 40);
  mapping::HitCounts hits = CountsAt(grid);
  LikelihoodFieldConfig config;
  config.obstacle_hits = 2;
  config.frontier_radius_m = 0.15;
  config.fill_ray_gaps = true;
  LikelihoodField incremental(config);
  incremental.Update(grid, nullptr, &hits);
  std::mt19937_64 rng(17);
  for (int round = 0; round < 30; ++round) {
    std::vector<int> touched;
    const int cx = rng() % 50, cy = rng() % 40;
    for (int k = 0; k < 12; ++k) {
      const Cell c(std::clamp<int>(cx + static_cast<int>(rng() % 9) - 4, 0, 49),
                   std::clamp<int>(cy + static_cast<int>(rng() % 9) - 4, 0, 39));
      if (rng() % 2 == 0) {
        AddHit(&hits, c, &touched);
      } else {
        const float values[] = {-3.0f, -0.5f, 0.0f, 2.5f};
        Set(&grid, c, values[rng() % 4], &touched);
      }
    }
    incremental.Update(grid, &touched, &hits);
    LikelihoodField full(config);
    full.Update(grid, nullptr, &hits);
    ASSERT_EQ(incremental.obstacle_cells(), full.obstacle_cells()) << "round " << round;
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 50; ++x) {
        const Vec2 p = grid.info().CellCenter(Cell(x, y));
        ASSERT_EQ(incremental.LogLikelihoodAtPoint(p), full.LogLikelihoodAtPoint(p))
            << "round " << round << " cell " << x << ", " << y;
        ASSERT_EQ(incremental.NearFrontier(p), full.NearFrontier(p))
            << "round " << round << " cell " << x << ", " << y;
      }
    }
  }
}

// A corridor mapped up to x = 19: known free cells in rows 1-3 of columns 1-19, walls of
// counted cells in rows 0 and 4 and in column 0; nothing beyond. The frontier is the untouched
// column 20 beside the free cells; the untouched rows behind the walls are none.
TEST(LikelihoodFieldTest, NearFrontierFindsUntouchedCellsNextToKnownFreeOnesWithinTheRadius) {
  mapping::OccupancyGrid grid = MakeGrid(40, 7);
  mapping::HitCounts hits = CountsAt(grid);
  std::vector<int> touched;
  for (int x = 0; x < 20; ++x) {
    for (int y = 0; y <= 4; ++y) {
      if (x > 0 && y >= 1 && y <= 3) {
        Set(&grid, Cell(x, y), -3.0f, &touched);
      } else {
        for (int k = 0; k < 2; ++k) AddHit(&hits, Cell(x, y), &touched);
      }
    }
  }
  LikelihoodFieldConfig config;
  config.obstacle_hits = 2;
  config.min_obstacle_cells = 0;
  config.frontier_radius_m = 0.15;  // a window of 2 cells each way
  LikelihoodField field(config);
  field.Update(grid, nullptr, &hits);
  const GridInfo& info = grid.info();
  auto near = [&](const LikelihoodField& f, int x, int y) {
    return f.NearFrontier(info.CellCenter(Cell(x, y)));
  };
  // On the walls, behind them (rows 5, 6: untouched cells next to counted ones) and in the
  // corridor away from its open end: no frontier within reach.
  for (int x = 0; x <= 17; ++x) {
    for (int y = 0; y <= 6; ++y) EXPECT_FALSE(near(field, x, y)) << x << ", " << y;
  }
  // Within 2 cells of the frontier cells (20, 1..3).
  for (int x = 18; x <= 22; ++x) {
    for (int y = 0; y <= 5; ++y) EXPECT_TRUE(near(field, x, y)) << x << ", " << y;
    EXPECT_FALSE(near(field, x, 6)) << x;
  }
  EXPECT_FALSE(near(field, 23, 2));
  // An endpoint counted in a cell touches it even at log-odds 0: a scan ended there, as at a
  // wall, and nothing is left to extend.
  for (int y = 1; y <= 3; ++y) AddHit(&hits, Cell(20, y), &touched);
  field.Update(grid, &touched, &hits);
  for (int x = 0; x < 40; ++x) EXPECT_FALSE(near(field, x, 2)) << x;
  // Without the counts the wall cells are untouched cells next to free ones: frontier, unless
  // the radius is 0.
  hits.Reset(grid.info());
  field.Update(grid, nullptr, &hits);
  EXPECT_TRUE(near(field, 5, 0));
  config.frontier_radius_m = 0.0;
  LikelihoodField off(config);
  off.Update(grid, nullptr, &hits);
  EXPECT_FALSE(near(off, 5, 0));
  // A bad radius is named.
  config.frontier_radius_m = 1.5;
  EXPECT_THROW(LikelihoodField{config}, std::invalid_argument);
}

// Known free rows 2 and 5 of a 20 x 9 grid, untouched rows between: rows 3 and 4 have known
// free cells within 2 cells on both sides along the column, so they are gaps between rays and,
// with fill_ray_gaps, known free. Rows 0, 1 and 6-8 see free cells on one side only.
TEST(LikelihoodFieldTest, FillRayGapsMakesUntouchedCellsBetweenKnownFreeOnesKnown) {
  mapping::OccupancyGrid grid = MakeGrid(20, 9);
  mapping::HitCounts hits = CountsAt(grid);
  std::vector<int> touched;
  for (int x = 0; x < 20; ++x) {
    Set(&grid, Cell(x, 2), -3.0f, &touched);
    Set(&grid, Cell(x, 5), -3.0f, &touched);
  }
  LikelihoodFieldConfig config;
  config.obstacle_hits = 2;
  config.min_obstacle_cells = 0;
  LikelihoodField off(config);
  off.Update(grid, nullptr, &hits);
  config.fill_ray_gaps = true;
  LikelihoodField on(config);
  on.Update(grid, nullptr, &hits);
  const GridInfo& info = grid.info();
  auto known = [&info](const LikelihoodField& f, int x, int y) {
    return f.KnownAt(info.CellCenter(Cell(x, y)));
  };
  for (int x = 0; x < 20; ++x) {
    for (int y : {3, 4}) {
      EXPECT_FALSE(known(off, x, y)) << x << ", " << y;
      EXPECT_TRUE(known(on, x, y)) << x << ", " << y;
    }
    for (int y : {0, 1, 6, 7, 8}) EXPECT_FALSE(known(on, x, y)) << x << ", " << y;
  }
  // A gap scores as a known free cell, by its distance (here none is near), not the unknown
  // value.
  const Vec2 gap = info.CellCenter(Cell(9, 4));
  EXPECT_EQ(on.LogLikelihoodAtPoint(gap),
            static_cast<float>(on.LogLikelihoodAt(config.max_distance_m)));
  EXPECT_EQ(off.LogLikelihoodAtPoint(gap), off.unknown_value());
  // An endpoint in a gap cell ends its fill (incrementally too): it is judged by its own
  // evidence, one hit, not yet an obstacle, so unknown.
  touched.clear();
  AddHit(&hits, Cell(5, 4), &touched);
  on.Update(grid, &touched, &hits);
  EXPECT_FALSE(known(on, 5, 4));
  EXPECT_TRUE(known(on, 6, 4));
}

TEST(SelectBeamsTest, EvenlySpacedAndSkipsBeamsWithoutAReturn) {
  std::vector<float> ranges(120, 2.0f);
  ranges[0] = std::numeric_limits<float>::infinity();
  ranges[4] = std::numeric_limits<float>::quiet_NaN();
  ranges[8] = 0.05f;  // below range_min
  ranges[12] = 5.0f;  // at range_max: no return
  mapping::ScanView scan;
  scan.ranges = ranges.data();
  scan.count = 120;
  scan.angle_min_rad = -M_PI;
  scan.angle_increment_rad = 2.0 * M_PI / 120.0;
  scan.range_min_m = 0.1;
  scan.range_max_m = 5.0;
  const BeamEndpoints b = SelectBeams(scan, 30);
  EXPECT_EQ(b.size(), 26);
  // Ray 16 (the fifth picked) at -pi + 16 * 3 degrees.
  const double a = -M_PI + 16 * 2.0 * M_PI / 120.0;
  EXPECT_NEAR(b.x[0], 2.0 * std::cos(a), 1e-9);
  EXPECT_NEAR(b.y[0], 2.0 * std::sin(a), 1e-9);
  EXPECT_EQ(SelectBeams(scan, 500).size(), 116);
}

}  // namespace
}  // namespace entropy_explorer::localization
