#include "entropy_explorer/core/planning/astar_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/planning/movingai.h"
#include "entropy_explorer/core/planning/path_smoothing.h"
#include "support/astar_reference.h"
#include "test_grids.h"

namespace entropy_explorer::planning {
namespace {

using testing::DenselyFree;
using testing::GridFromRows;
using testing::MovingAiPath;
using testing::RandomGrid;

AStarConfig Unsmoothed() {
  AStarConfig config;
  config.smooth = false;
  return config;
}

// Every `stride`-th scenario of a Moving AI map: the A* length must equal the published optimum
// to the files' rounding (about 6 significant figures: relative 1e-5), and the path must be a
// valid 8-connected path without corner cutting whose length is the reported one.
void CheckMovingAi(const std::string& map, int stride) {
  const PlanningGrid grid = LoadMovingAiMap(MovingAiPath(map));
  const std::vector<MovingAiScenario> scenarios = LoadMovingAiScenarios(MovingAiPath(map + ".scen"));
  ASSERT_FALSE(scenarios.empty());
  AStarPlanner planner(Unsmoothed());
  int checked = 0;
  for (std::size_t i = 0; i < scenarios.size(); i += stride) {
    const MovingAiScenario& s = scenarios[i];
    const PlanResult r = planner.Plan(grid, s.start, s.goal);
    ASSERT_EQ(r.status, PlanStatus::kOk) << map << " row " << i << ": " << ToString(r.status);
    EXPECT_NEAR(r.raw_length_m, s.optimal_length, 1e-5 * std::max(1.0, s.optimal_length))
        << map << " row " << i;
    EXPECT_NEAR(r.cost, r.raw_length_m, 1e-9);
    ASSERT_EQ(r.cells.front().matrix(), s.start.matrix());
    ASSERT_EQ(r.cells.back().matrix(), s.goal.matrix());
    for (std::size_t k = 1; k < r.cells.size(); ++k) {
      const Cell a = r.cells[k - 1];
      const Cell b = r.cells[k];
      const Cell d = (b - a).abs();
      ASSERT_TRUE(d.maxCoeff() == 1) << "not 8-connected";
      ASSERT_FALSE(grid.IsBlocked(b));
      if (d.x() == 1 && d.y() == 1) {
        ASSERT_FALSE(grid.IsBlocked(Cell(b.x(), a.y())) || grid.IsBlocked(Cell(a.x(), b.y())))
            << "corner cut at step " << k;
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(AStarMovingAiTest, ArenaEveryScenario) { CheckMovingAi("arena.map", 1); }
TEST(AStarMovingAiTest, EightRoomEveryTenth) { CheckMovingAi("8room_000.map", 10); }
TEST(AStarMovingAiTest, Random512EveryTenth) { CheckMovingAi("random512-10-0.map", 10); }

TEST(AStarPlannerTest, MatchesReferenceOnRandomGrids) {
  int ok = 0;
  int no_path = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    PlanningGrid grid = RandomGrid(60, 45, 0.3, seed, 0.25);
    if (seed % 2 == 0) {
      // Extra costs on a third of the cells, to compare the penalised search too.
      grid.extra_cost.assign(grid.blocked.size(), 0.0f);
      for (std::size_t i = 0; i < grid.extra_cost.size(); i += 3) grid.extra_cost[i] = 0.4f;
    }
    AStarPlanner planner(Unsmoothed());
    AStarReference reference;
    std::mt19937_64 rng(DeriveSeed(seed, "queries"));
    for (int q = 0; q < 60; ++q) {
      const Cell start(static_cast<int>(rng() % 60), static_cast<int>(rng() % 45));
      const Cell goal(static_cast<int>(rng() % 60), static_cast<int>(rng() % 45));
      const PlanResult fast = planner.Plan(grid, start, goal);
      const PlanResult slow = reference.Plan(grid, start, goal);
      ASSERT_EQ(fast.status, slow.status) << "seed " << seed << " query " << q;
      if (fast.ok()) {
        ++ok;
        EXPECT_NEAR(fast.cost, slow.cost, 1e-9);
        EXPECT_NEAR(fast.raw_length_m, PolylineLength(fast.path_m), 1e-9);
      } else if (fast.status == PlanStatus::kNoPath) {
        ++no_path;
      }
    }
  }
  // The random grids must exercise both outcomes or the comparison says little.
  EXPECT_GT(ok, 50);
  EXPECT_GT(no_path, 5);
}

TEST(AStarPlannerTest, NoCornerCutting) {
  // The only way from (0,0) to (1,1) would squeeze diagonally between two blocked cells.
  const PlanningGrid grid = GridFromRows({
      ".#",
      "#.",
  });
  AStarPlanner planner;
  EXPECT_EQ(planner.Plan(grid, Cell(0, 0), Cell(1, 1)).status, PlanStatus::kNoPath);
  // One side open: the path goes around the corner, length 2 instead of sqrt(2).
  const PlanningGrid open_grid = GridFromRows({
      "..",
      "#.",
  });
  const PlanResult r = AStarPlanner(Unsmoothed()).Plan(open_grid, Cell(0, 0), Cell(1, 1));
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.raw_length_m, 2.0, 1e-12);
  EXPECT_EQ(r.cells.size(), 3u);
}

TEST(AStarPlannerTest, KnownLengthAndResolutionScaling) {
  const PlanningGrid grid = GridFromRows({
      "..........",
      "..........",
      "..........",
  }, 0.1);
  AStarPlanner planner(Unsmoothed());
  const PlanResult r = planner.Plan(grid, Cell(0, 0), Cell(9, 2));
  ASSERT_TRUE(r.ok());
  // 7 straight + 2 diagonal moves, times the resolution.
  EXPECT_NEAR(r.raw_length_m, 0.1 * (7 + 2 * std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(r.path_m.front().x(), 0.05, 1e-12);
  EXPECT_NEAR(r.path_m.back().y(), 0.25, 1e-12);
  // Smoothing turns it into one straight segment between the two centres.
  const PlanResult smooth = AStarPlanner().Plan(grid, Cell(0, 0), Cell(9, 2));
  ASSERT_TRUE(smooth.ok());
  EXPECT_EQ(smooth.path_m.size(), 2u);
  EXPECT_NEAR(smooth.length_m, 0.1 * std::sqrt(81.0 + 4.0), 1e-12);
  EXPECT_NEAR(smooth.raw_length_m, r.raw_length_m, 1e-12);
}

// An occupancy map (P = 0.9 obstacles, 0.1 free) at 0.1 m with obstacle cells where `wall`
// says so, planned on with `config`.
PlanningGrid MappedGrid(int w, int h, bool (*wall)(int x, int y), const InflationConfig& config) {
  GridInfo info;
  info.width = w;
  info.height = h;
  info.resolution_m = 0.1;
  std::vector<float> p(static_cast<std::size_t>(w) * h, 0.1f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (wall(x, y)) p[info.Index(Cell(x, y))] = 0.9f;
    }
  }
  return BuildPlanningGrid(info, p, {}, config);
}

InflationConfig SoftBand() {  // blocked within 0.2 m, soft (0.5 m per cell) to 0.4 m
  InflationConfig c;
  c.margin_m = 0.1;
  c.soft_margin_m = 0.2;
  c.soft_cost_m = 0.5;
  return c;
}

// A 0.6 m door: closed by the 0.3 m hard inflation, passable with 0.2 m blocked and the rest a
// soft band, the path through its middle cells.
TEST(AStarPlannerTest, SoftBandOpensADoorTheHardMarginCloses) {
  auto wall = [](int x, int y) { return x == 20 && (y < 7 || y > 12); };  // door y = 7..12
  const PlanResult hard = AStarPlanner().Plan(MappedGrid(40, 20, wall, InflationConfig()),
                                              Cell(5, 10), Cell(35, 10));
  EXPECT_EQ(hard.status, PlanStatus::kNoPath);
  const PlanningGrid grid = MappedGrid(40, 20, wall, SoftBand());
  const PlanResult soft = AStarPlanner().Plan(grid, Cell(5, 10), Cell(35, 10));
  ASSERT_TRUE(soft.ok()) << ToString(soft.status);
  EXPECT_TRUE(DenselyFree(grid, soft.path_m, 0.01));
  for (const Cell& c : soft.cells) {
    if (c.x() == 20) {
      EXPECT_TRUE(c.y() == 9 || c.y() == 10) << "through the door at y " << c.y();
    }
  }
}

// Round a block: the raw path keeps out of the soft band where it can, and smoothing does not
// cut the corner through it (a plain line-of-sight shortcut would).
TEST(AStarPlannerTest, SmoothingDoesNotCutTheSoftBand) {
  auto block = [](int x, int y) { return x >= 15 && x <= 25 && y <= 25; };
  const PlanningGrid grid = MappedGrid(40, 40, block, SoftBand());
  const PlanResult r = AStarPlanner().Plan(grid, Cell(5, 5), Cell(35, 5));
  ASSERT_TRUE(r.ok()) << ToString(r.status);
  for (const Cell& c : r.cells) EXPECT_FALSE(grid.IsSoft(c)) << c.x() << "," << c.y();
  ASSERT_GE(r.path_m.size(), 3u);
  // Samples off the cell corners: a diagonal grid move passes exactly through one, touching the
  // two side cells, which the raw path may do.
  for (std::size_t i = 0; i + 1 < r.path_m.size(); ++i) {
    const Vec2 d = r.path_m[i + 1] - r.path_m[i];
    for (int k = 0; k < 200; ++k) {
      const Cell c = grid.info.WorldToCell(r.path_m[i] + d * ((k + 0.37) / 200.0));
      EXPECT_FALSE(grid.IsSoft(c)) << "segment " << i << " enters the band at " << c.x() << ","
                                   << c.y();
    }
  }
  PlanningGrid plain = grid;
  plain.soft.clear();
  bool cuts = false;
  const std::vector<int> kept = ShortcutIndices(plain, r.cells);
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
    const Cell a = r.cells[kept[i]], b = r.cells[kept[i + 1]];
    for (int k = 0; k < 200 && !cuts; ++k) {
      const Vec2 pa = grid.info.CellCenter(a), pb = grid.info.CellCenter(b);
      cuts = grid.IsSoft(grid.info.WorldToCell(pa + (pb - pa) * ((k + 0.37) / 200.0)));
    }
  }
  EXPECT_TRUE(cuts) << "the plain shortcut should have cut the band (else this test shows nothing)";
}

TEST(AStarPlannerTest, StartEqualsGoal) {
  const PlanningGrid grid = GridFromRows({"...", "..."});
  const PlanResult r = AStarPlanner().Plan(grid, Cell(1, 1), Cell(1, 1));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.path_m.size(), 1u);
  EXPECT_DOUBLE_EQ(r.length_m, 0.0);
}

TEST(AStarPlannerTest, TypedFailures) {
  const PlanningGrid grid = GridFromRows({
      "...#....",
      "...#....",
      "...#..#.",
  });
  AStarPlanner planner;
  EXPECT_EQ(planner.Plan(grid, Cell(-1, 0), Cell(1, 1)).status, PlanStatus::kStartOutside);
  EXPECT_EQ(planner.Plan(grid, Cell(0, 0), Cell(8, 1)).status, PlanStatus::kGoalOutside);
  EXPECT_EQ(planner.Plan(grid, Cell(0, 0), Cell(0, 3)).status, PlanStatus::kGoalOutside);
  EXPECT_EQ(planner.Plan(grid, Cell(3, 0), Cell(1, 1)).status, PlanStatus::kStartBlocked);
  EXPECT_EQ(planner.Plan(grid, Cell(0, 0), Cell(6, 2)).status, PlanStatus::kGoalBlocked);
  const PlanResult no_path = planner.Plan(grid, Cell(0, 0), Cell(7, 0));
  EXPECT_EQ(no_path.status, PlanStatus::kNoPath);
  EXPECT_TRUE(no_path.path_m.empty());
  EXPECT_TRUE(no_path.cells.empty());
  EXPECT_EQ(no_path.expansions, 9);  // the whole 3 x 3 left component was searched
  EXPECT_STREQ(ToString(PlanStatus::kNoPath), "no path");
  EXPECT_STREQ(ToString(PlanStatus::kIterationLimit), "iteration limit");
  EXPECT_STREQ(ToString(PlanStatus::kStartBlocked), "start blocked");

  AStarConfig tight;
  tight.max_expansions = 3;
  const PlanningGrid open_grid = GridFromRows({"..........", ".........."});
  AStarPlanner limited(tight);
  const PlanResult r = limited.Plan(open_grid, Cell(0, 0), Cell(9, 1));
  EXPECT_EQ(r.status, PlanStatus::kIterationLimit);
  EXPECT_EQ(r.expansions, 3);
  EXPECT_EQ(AStarReference(3).Plan(open_grid, Cell(0, 0), Cell(9, 1)).status,
            PlanStatus::kIterationLimit);
  // Same limit is enough when the goal is the third node expanded.
  EXPECT_TRUE(limited.Plan(open_grid, Cell(0, 0), Cell(2, 0)).ok());
}

TEST(AStarPlannerTest, PlanWorldConvertsAndRejectsOutsidePoints) {
  PlanningGrid grid = GridFromRows({".....", ".....", "....."}, 0.5);
  grid.info.origin = Vec2(10.0, -1.0);
  AStarPlanner planner;
  const PlanResult r = planner.PlanWorld(grid, Vec2(10.1, -0.9), Vec2(12.4, 0.4));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.cells.front().matrix(), Cell(0, 0).matrix());
  EXPECT_EQ(r.cells.back().matrix(), Cell(4, 2).matrix());
  EXPECT_TRUE(r.path_m.back().isApprox(Vec2(12.25, 0.25)));
  EXPECT_EQ(planner.PlanWorld(grid, Vec2(9.9, 0.0), Vec2(11, 0)).status,
            PlanStatus::kStartOutside);
  EXPECT_EQ(planner.PlanWorld(grid, Vec2(11, 0), Vec2(11, 0.5)).status, PlanStatus::kGoalOutside);
  EXPECT_EQ(planner.PlanWorld(grid, Vec2(NAN, 0.0), Vec2(11, 0)).status,
            PlanStatus::kStartOutside);
}

TEST(AStarPlannerTest, SmoothedPathsStayCollisionFree) {
  int shortened = 0;
  for (std::uint64_t seed = 10; seed < 16; ++seed) {
    const PlanningGrid grid = RandomGrid(80, 60, 0.25, seed, 0.2);
    AStarPlanner planner;
    std::mt19937_64 rng(DeriveSeed(seed, "queries"));
    for (int q = 0; q < 40; ++q) {
      const Cell start(static_cast<int>(rng() % 80), static_cast<int>(rng() % 60));
      const Cell goal(static_cast<int>(rng() % 80), static_cast<int>(rng() % 60));
      const PlanResult r = planner.Plan(grid, start, goal);
      if (!r.ok()) continue;
      // Independent check: samples every 1/200 cell on every segment are in free cells.
      ASSERT_TRUE(DenselyFree(grid, r.path_m, 0.2 / 200.0)) << "seed " << seed << " q " << q;
      for (std::size_t k = 1; k < r.path_m.size(); ++k) {
        ASSERT_TRUE(SegmentClear(grid, r.path_m[k - 1], r.path_m[k]));
      }
      EXPECT_LE(r.length_m, r.raw_length_m + 1e-9);
      if (r.length_m < r.raw_length_m - 1e-6) ++shortened;
    }
  }
  EXPECT_GT(shortened, 20);
}

TEST(AStarPlannerTest, UnknownPenaltyChangesTheRoute) {
  const std::vector<std::string> rows = {
      "..........",
      ".########.",
      "..........",
  };
  PlanningGrid grid = GridFromRows(rows);
  AStarPlanner planner(Unsmoothed());
  // Two routes of equal geometry: around the left end or the right end of the bar. Start and
  // goal closer to the left end, so without a penalty the left is shorter.
  const Cell start(2, 0);
  const Cell goal(2, 2);
  const PlanResult plain = planner.Plan(grid, start, goal);
  ASSERT_TRUE(plain.ok());
  EXPECT_LE(plain.cells[plain.cells.size() / 2].x(), 1);
  grid.extra_cost.assign(grid.blocked.size(), 0.0f);
  grid.extra_cost[grid.info.Index(Cell(0, 1))] = 50.0f;  // left end unknown and penalised
  const PlanResult penalised = planner.Plan(grid, start, goal);
  ASSERT_TRUE(penalised.ok());
  EXPECT_EQ(penalised.cells[penalised.cells.size() / 2].x(), 9);  // went right
  EXPECT_GT(penalised.raw_length_m, plain.raw_length_m);
  EXPECT_NEAR(penalised.cost, penalised.raw_length_m, 1e-9);  // no penalised cell entered
  AStarReference reference;
  EXPECT_NEAR(reference.Plan(grid, start, goal).cost, penalised.cost, 1e-9);
}

TEST(AStarPlannerTest, DeterministicAndFollowsGridChanges) {
  PlanningGrid grid = RandomGrid(50, 50, 0.2, 77);
  grid.blocked[grid.info.Index(Cell(0, 0))] = 0;
  grid.blocked[grid.info.Index(Cell(49, 49))] = 0;
  AStarPlanner planner;
  const PlanResult a = planner.Plan(grid, Cell(0, 0), Cell(49, 49));
  const PlanResult b = planner.Plan(grid, Cell(0, 0), Cell(49, 49));
  const PlanResult c = AStarPlanner().Plan(grid, Cell(0, 0), Cell(49, 49));
  ASSERT_TRUE(a.ok());
  ASSERT_EQ(a.cells.size(), b.cells.size());
  ASSERT_EQ(a.cells.size(), c.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_TRUE((a.cells[i] == b.cells[i]).all());
    EXPECT_TRUE((a.cells[i] == c.cells[i]).all());
  }
  EXPECT_EQ(a.expansions, b.expansions);
  // Block a cell of the path: the same planner object must see the change.
  const Cell middle = a.cells[a.cells.size() / 2];
  grid.blocked[grid.info.Index(middle)] = 1;
  const PlanResult after = planner.Plan(grid, Cell(0, 0), Cell(49, 49));
  const PlanResult oracle = AStarReference().Plan(grid, Cell(0, 0), Cell(49, 49));
  ASSERT_EQ(after.status, oracle.status);
  if (after.ok()) {
    EXPECT_NEAR(after.cost, oracle.cost, 1e-9);
    for (const Cell& cell : after.cells) EXPECT_FALSE((cell == middle).all());
  }
}

TEST(AStarPlannerTest, BadConfigAndBadGrid) {
  AStarConfig config;
  config.max_expansions = 0;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("max_expansions = 0"), std::string::npos);
  EXPECT_THROW(AStarPlanner{config}, std::invalid_argument);
  EXPECT_TRUE(AStarConfig().Validate().empty());

  PlanningGrid grid = GridFromRows({"...", "..."});
  grid.blocked.pop_back();
  AStarPlanner planner;
  try {
    planner.Plan(grid, Cell(0, 0), Cell(1, 1));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("blocked has 5 entries"), std::string::npos);
  }
  grid = GridFromRows({"...", "..."});
  grid.extra_cost.assign(6, 0.0f);
  grid.extra_cost[2] = -1.0f;
  EXPECT_THROW(planner.Plan(grid, Cell(0, 0), Cell(1, 1)), std::invalid_argument);
  EXPECT_THROW(AStarReference().Plan(grid, Cell(0, 0), Cell(1, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::planning
