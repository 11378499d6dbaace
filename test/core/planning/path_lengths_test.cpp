#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/planning/astar_planner.h"
#include "support/astar_reference.h"
#include "test_grids.h"

namespace entropy_explorer::planning {
namespace {

using testing::GridFromRows;
using testing::RandomGrid;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Oracle: the textbook Dijkstra of AStarReference (std::priority_queue, ForEachMove, a length
// d + step + extra per move), which shares no search code with AStarPlanner.
std::vector<double> TextbookPathLengths(const PlanningGrid& grid, const Cell& start) {
  std::vector<double> length;
  AStarReference().PathLengths(grid, start, &length);
  return length;
}

// Extra costs with full float mantissas (not multiples of a power of two), so that sums round
// and a different addition order would show up as an unequal bit.
void AddRandomExtraCost(PlanningGrid* grid, std::uint64_t seed) {
  std::mt19937_64 rng(DeriveSeed(seed, "path_lengths_extra"));
  grid->extra_cost.resize(grid->blocked.size());
  for (float& e : grid->extra_cost) {
    const double u = NormalSampler::Uniform(rng);
    e = u < 0.5 ? 0.0f : static_cast<float>(3.7 * (u - 0.5));
  }
}

TEST(PathLengthsTest, KnownAnswersWithoutCornerCutting) {
  PlanningGrid grid = GridFromRows({".....",  //
                                    ".###.",  //
                                    "....."});
  AStarPlanner planner;
  std::vector<double> length;
  planner.PathLengths(grid, Cell(0, 0), &length);
  ASSERT_EQ(length.size(), 15u);
  EXPECT_EQ(length[grid.info.Index(Cell(0, 0))], 0.0);
  EXPECT_DOUBLE_EQ(length[grid.info.Index(Cell(4, 0))], 4.0);
  // (0,1) -> (1,2) would cut the corner of (1,1): the path goes down the left column.
  EXPECT_DOUBLE_EQ(length[grid.info.Index(Cell(2, 2))], 4.0);
  EXPECT_DOUBLE_EQ(length[grid.info.Index(Cell(4, 2))], 6.0);
  EXPECT_EQ(length[grid.info.Index(Cell(2, 1))], kInf);  // blocked

  // An extra cost of 2.5 on (4,0): (4,1) is now cheaper from below (7) than past it (7.5).
  grid.extra_cost.assign(15, 0.0f);
  grid.extra_cost[grid.info.Index(Cell(4, 0))] = 2.5f;
  planner.PathLengths(grid, Cell(0, 0), &length);
  EXPECT_DOUBLE_EQ(length[grid.info.Index(Cell(4, 0))], 6.5);
  EXPECT_DOUBLE_EQ(length[grid.info.Index(Cell(4, 1))], 7.0);
}

TEST(PathLengthsTest, BlockedOrOutsideStartGivesAllInfinite) {
  const PlanningGrid grid = GridFromRows({".....",  //
                                          ".###.",  //
                                          "....."});
  AStarPlanner planner;
  std::vector<double> length = {1.0, 2.0};
  planner.PathLengths(grid, Cell(1, 1), &length);
  EXPECT_EQ(length, std::vector<double>(15, kInf));
  for (const Cell& outside : {Cell(9, 0), Cell(-1, 0), Cell(0, 3), Cell(0, -1)}) {
    length.clear();
    planner.PathLengths(grid, outside, &length);
    EXPECT_EQ(length, std::vector<double>(15, kInf)) << outside.transpose();
  }
  // The planner is unharmed by the early returns.
  planner.PathLengths(grid, Cell(0, 0), &length);
  EXPECT_EQ(length, TextbookPathLengths(grid, Cell(0, 0)));
}

TEST(PathLengthsTest, SealedRegionIsUnreachable) {
  const PlanningGrid grid = GridFromRows({"..#...",  //
                                          "..#.#.",  //
                                          "..#...",  //
                                          "...###",  //
                                          "......"});
  AStarPlanner planner;
  std::vector<double> length;
  planner.PathLengths(grid, Cell(0, 0), &length);
  // (3..5, 0..2) is walled off: the one gap, (2,3) -> (3,2), would cut two blocked corners.
  for (int y = 0; y <= 2; ++y) {
    for (int x = 3; x <= 5; ++x) {
      EXPECT_EQ(length[grid.info.Index(Cell(x, y))], kInf) << x << " " << y;
    }
  }
  EXPECT_TRUE(std::isfinite(length[grid.info.Index(Cell(5, 4))]));
  EXPECT_EQ(length, TextbookPathLengths(grid, Cell(0, 0)));
}

// The claim of the header: equal to the textbook Dijkstra bit for bit (EXPECT_EQ on doubles),
// with and without extra costs, over densities from open to nearly disconnected, several
// starts and resolutions that are not powers of two.
TEST(PathLengthsTest, EqualsTextbookDijkstraBitForBitOnRandomGrids) {
  AStarPlanner planner;
  int grids = 0;
  long finite = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const double density = 0.05 * static_cast<double>(seed % 7);
    const double resolution = seed % 2 == 0 ? 0.05 : 0.1;
    PlanningGrid grid = RandomGrid(37 + static_cast<int>(seed), 29, density, seed, resolution);
    for (bool with_extra : {false, true}) {
      if (with_extra) AddRandomExtraCost(&grid, seed);
      std::mt19937_64 rng(DeriveSeed(seed, with_extra ? "starts_extra" : "starts"));
      for (int trial = 0; trial < 4; ++trial) {
        const Cell start(static_cast<int>(NormalSampler::Uniform(rng) * grid.info.width),
                         static_cast<int>(NormalSampler::Uniform(rng) * grid.info.height));
        std::vector<double> length;
        planner.PathLengths(grid, start, &length);
        const std::vector<double> expected = TextbookPathLengths(grid, start);
        ASSERT_EQ(length.size(), expected.size());
        for (std::size_t i = 0; i < expected.size(); ++i) {
          ASSERT_EQ(length[i], expected[i])
              << "seed " << seed << " extra " << with_extra << " start " << start.transpose()
              << " cell " << grid.info.CellOfIndex(static_cast<int>(i)).transpose();
          if (std::isfinite(expected[i])) ++finite;
        }
        ++grids;
      }
    }
  }
  EXPECT_EQ(grids, 96);
  EXPECT_GT(finite, 20000);  // most trials reach most of the ~1000-cell grids
}

// Plan and PathLengths share the planner's state: interleaving them, also across grid
// changes, gives what fresh planners give.
TEST(PathLengthsTest, InterleavesWithPlanAndGridChanges) {
  AStarConfig config;
  config.smooth = false;
  AStarPlanner shared(config);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    PlanningGrid grid = RandomGrid(30 + static_cast<int>(seed) * 3, 21, 0.25, seed, 0.1);
    if (seed % 2 == 0) AddRandomExtraCost(&grid, seed);
    const Cell start(2, 3);
    const Cell goal(grid.info.width - 3, grid.info.height - 2);
    grid.blocked[grid.info.Index(start)] = 0;
    grid.blocked[grid.info.Index(goal)] = 0;
    std::vector<double> length;
    shared.PathLengths(grid, start, &length);
    const PlanResult plan = shared.Plan(grid, start, goal);
    const PlanResult fresh_plan = AStarPlanner(config).Plan(grid, start, goal);
    ASSERT_EQ(plan.status, fresh_plan.status) << "seed " << seed;
    ASSERT_EQ(plan.cells.size(), fresh_plan.cells.size()) << "seed " << seed;
    for (std::size_t i = 0; i < plan.cells.size(); ++i) {
      EXPECT_TRUE((plan.cells[i] == fresh_plan.cells[i]).all()) << "seed " << seed << " " << i;
    }
    EXPECT_EQ(plan.expansions, fresh_plan.expansions) << "seed " << seed;
    EXPECT_EQ(length, TextbookPathLengths(grid, start)) << "seed " << seed;
    // A* orders by rounded f, not g, so its cost may differ from Dijkstra's in the last bits.
    if (plan.ok()) {
      EXPECT_NEAR(plan.cost, length[grid.info.Index(goal)], 1e-9) << "seed " << seed;
    }
    shared.PathLengths(grid, goal, &length);
    EXPECT_EQ(length, TextbookPathLengths(grid, goal)) << "seed " << seed;
  }
}

// Lengths from A* to every cell (independent of the Dijkstra order; sums may round
// differently along another optimal path, so to 1e-9 m).
TEST(PathLengthsTest, AgreesWithAStarOnRandomGrids) {
  AStarConfig config;
  config.smooth = false;
  AStarPlanner planner(config);
  AStarPlanner dijkstra;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    PlanningGrid grid = RandomGrid(23, 17, 0.3, seed, 0.1);
    const Cell start(4, 5);
    grid.blocked[grid.info.Index(start)] = 0;
    std::vector<double> length;
    dijkstra.PathLengths(grid, start, &length);
    int reachable = 0;
    for (int i = 0; i < grid.info.NumCells(); ++i) {
      const Cell c = grid.info.CellOfIndex(i);
      const PlanResult plan = planner.Plan(grid, start, c);
      ASSERT_EQ(plan.ok(), std::isfinite(length[i])) << "seed " << seed << " " << c.transpose();
      if (!plan.ok()) continue;
      ++reachable;
      EXPECT_NEAR(length[i], plan.raw_length_m, 1e-9) << "seed " << seed << " " << c.transpose();
    }
    EXPECT_GT(reachable, 10);
  }
}

TEST(PathLengthsTest, MalformedGridThrows) {
  PlanningGrid grid = GridFromRows({"...", "..."});
  grid.blocked.pop_back();
  AStarPlanner planner;
  std::vector<double> length;
  EXPECT_THROW(planner.PathLengths(grid, Cell(0, 0), &length), std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::planning
