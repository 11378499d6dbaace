// The run search of planning/reachability.h against a cell-by-cell breadth-first search on
// random masks: every size class (a single cell, one row, one column, widths around the
// eight-byte steps of the run cutter), densities from empty to full, starts on the edges and
// corners, blocked and outside starts, both connectivities (without corner cutting also against
// a 4-connected search, the component it claims to be).
#include "entropy_explorer/core/planning/reachability.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "test_grids.h"

namespace entropy_explorer::planning {
namespace {

struct Mask {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> blocked;

  BlockedMask View() const { return {blocked.data(), width, height}; }
  bool Free(int x, int y) const {
    return x >= 0 && y >= 0 && x < width && y < height &&
           blocked[static_cast<size_t>(y) * width + x] == 0;
  }
};

Mask RandomMask(int width, int height, double density, std::uint64_t seed) {
  std::mt19937_64 rng(DeriveSeed(seed, "reachability_mask"));
  Mask m{width, height, {}};
  for (int i = 0; i < width * height; ++i) {
    // Blocked bytes are any nonzero value, not only 1.
    m.blocked.push_back(NormalSampler::Uniform(rng) < density ? 1 + (i % 3) * 100 : 0);
  }
  return m;
}

// The oracles' move sets: the 4 orthogonal neighbours; the 8 neighbours, a diagonal only when
// both orthogonal neighbours are free (the planners' rule, grid_moves.h); all 8 neighbours.
enum class Moves { kFour, kEightNoCornerCutting, kEight };

Moves MovesOf(Connectivity c) {
  return c == Connectivity::kEight ? Moves::kEight : Moves::kEightNoCornerCutting;
}

// The oracle: a breadth-first search over cells, one cell at a time.
std::vector<std::uint8_t> BruteForceFill(const Mask& m, const Cell& start, Moves moves) {
  std::vector<std::uint8_t> out(m.blocked.size(), 0);
  if (!m.Free(start.x(), start.y())) return out;
  std::deque<Cell> queue = {start};
  out[static_cast<size_t>(start.y()) * m.width + start.x()] = 1;
  while (!queue.empty()) {
    const Cell p = queue.front();
    queue.pop_front();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = p.x() + dx;
        const int ny = p.y() + dy;
        if ((dx == 0 && dy == 0) || !m.Free(nx, ny)) continue;
        const bool diagonal = dx != 0 && dy != 0;
        if (diagonal && moves == Moves::kFour) continue;
        if (diagonal && moves == Moves::kEightNoCornerCutting &&
            !(m.Free(nx, p.y()) && m.Free(p.x(), ny))) {
          continue;
        }
        std::uint8_t& seen = out[static_cast<size_t>(ny) * m.width + nx];
        if (seen) continue;
        seen = 1;
        queue.push_back(Cell(nx, ny));
      }
    }
  }
  return out;
}

std::vector<std::uint8_t> BruteForceFill(const Mask& m, const Cell& start, Connectivity c) {
  return BruteForceFill(m, start, MovesOf(c));
}

// The oracle's labelling: in row-major order, each free cell not yet labelled starts the next
// label and gives it to everything BruteForceFill reaches from it.
std::vector<int> BruteForceLabels(const Mask& m, Connectivity c) {
  std::vector<int> labels(m.blocked.size(), -1);
  int next = 0;
  for (int i = 0; i < static_cast<int>(m.blocked.size()); ++i) {
    if (labels[i] >= 0 || m.blocked[i] != 0) continue;
    const auto fill = BruteForceFill(m, Cell(i % m.width, i / m.width), c);
    for (size_t k = 0; k < fill.size(); ++k) {
      if (fill[k]) labels[k] = next;
    }
    ++next;
  }
  return labels;
}

struct Size {
  int width;
  int height;
};
constexpr Size kSizes[] = {{1, 1},  {1, 17},  {23, 1},  {7, 5}, {8, 8},
                           {9, 3},  {16, 11}, {31, 33}, {65, 40}};
constexpr double kDensities[] = {0.0, 0.1, 0.3, 0.45, 0.6, 0.8, 1.0};
constexpr Connectivity kConnectivities[] = {Connectivity::kNoCornerCutting, Connectivity::kEight};

std::vector<Cell> Starts(const Mask& m, std::mt19937_64& rng) {
  const int w = m.width;
  const int h = m.height;
  std::vector<Cell> s = {Cell(0, 0), Cell(w - 1, 0), Cell(0, h - 1), Cell(w - 1, h - 1),
                         Cell(w / 2, 0), Cell(0, h / 2), Cell(w - 1, h / 2), Cell(w / 2, h - 1)};
  for (int k = 0; k < 6; ++k) {
    s.push_back(Cell(static_cast<int>(NormalSampler::Uniform(rng) * w),
                     static_cast<int>(NormalSampler::Uniform(rng) * h)));
  }
  return s;
}

TEST(ReachabilityTest, FloodRunsEqualsBruteForceOnRandomMasks) {
  int free_starts = 0;
  int blocked_starts = 0;
  int corner_cut_differs = 0;
  for (const Size& size : kSizes) {
    for (const double density : kDensities) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        Mask m = RandomMask(size.width, size.height, density, seed);
        std::mt19937_64 rng(DeriveSeed(seed, "reachability_starts"));
        for (const Cell& start : Starts(m, rng)) {
          std::vector<std::uint8_t> by_connectivity[2];
          for (const Connectivity c : kConnectivities) {
            std::vector<std::uint8_t> reachable = {7};  // overwritten, whatever it held
            FloodRuns(m.View(), start, c, &reachable, nullptr);
            ASSERT_EQ(reachable, BruteForceFill(m, start, c))
                << size.width << "x" << size.height << " density " << density << " seed " << seed
                << " start " << start.transpose() << " eight " << (c == Connectivity::kEight);
            if (c == Connectivity::kNoCornerCutting) {
              // The header's claim: without corner cutting the component is the 4-connected one.
              ASSERT_EQ(reachable, BruteForceFill(m, start, Moves::kFour))
                  << size.width << "x" << size.height << " density " << density << " seed "
                  << seed << " start " << start.transpose();
            }
            by_connectivity[c == Connectivity::kEight ? 1 : 0] = reachable;
          }
          corner_cut_differs += by_connectivity[0] != by_connectivity[1] ? 1 : 0;
          (m.Free(start.x(), start.y()) ? free_starts : blocked_starts) += 1;
        }
      }
    }
  }
  // Both kinds of start were exercised, and the masks tell the two connectivities apart.
  EXPECT_GT(free_starts, 100);
  EXPECT_GT(blocked_starts, 100);
  EXPECT_GT(corner_cut_differs, 50);
}

TEST(ReachabilityTest, PlanningGridFillsEqualBruteForce) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const double density : {0.2, 0.4, 0.55}) {
      const PlanningGrid grid = testing::RandomGrid(37, 29, density, seed);
      const Mask m{grid.info.width, grid.info.height, grid.blocked};
      std::mt19937_64 rng(DeriveSeed(seed, "reachability_starts"));
      for (const Cell& start : Starts(m, rng)) {
        const auto expected = BruteForceFill(m, start, Connectivity::kNoCornerCutting);
        std::vector<std::uint8_t> reachable;
        ReachableCells(grid, start, &reachable);
        ASSERT_EQ(reachable, expected) << "seed " << seed << " start " << start.transpose();
        FloodReachable(grid, start, &reachable, nullptr);
        ASSERT_EQ(reachable, expected);
        for (int k = 0; k < 20; ++k) {
          const Cell goal(static_cast<int>(NormalSampler::Uniform(rng) * grid.info.width),
                          static_cast<int>(NormalSampler::Uniform(rng) * grid.info.height));
          ASSERT_EQ(Reachable(grid, start, goal), expected[grid.info.Index(goal)] != 0)
              << "seed " << seed << " start " << start.transpose() << " goal "
              << goal.transpose();
        }
      }
    }
  }
}

TEST(ReachabilityTest, KnownAnswersForCornersAndEdges) {
  const PlanningGrid grid = testing::GridFromRows({".#.",  //
                                                   "#..",  //
                                                   "..#"});
  const BlockedMask mask = BlockedMask::Of(grid);
  std::vector<std::uint8_t> r;
  FloodRuns(mask, Cell(0, 0), Connectivity::kNoCornerCutting, &r, nullptr);
  EXPECT_EQ(r, std::vector<std::uint8_t>({1, 0, 0, 0, 0, 0, 0, 0, 0}));
  // Corner cutting joins (0, 0) to (1, 1) and so to every free cell.
  FloodRuns(mask, Cell(0, 0), Connectivity::kEight, &r, nullptr);
  EXPECT_EQ(r, std::vector<std::uint8_t>({1, 0, 1, 0, 1, 1, 1, 1, 0}));
  EXPECT_FALSE(Reachable(grid, Cell(0, 0), Cell(1, 1)));
  EXPECT_TRUE(Reachable(grid, Cell(2, 0), Cell(0, 2)));
  EXPECT_TRUE(Reachable(grid, Cell(2, 0), Cell(2, 0)));
  EXPECT_FALSE(Reachable(grid, Cell(1, 0), Cell(1, 0)));   // blocked
  EXPECT_FALSE(Reachable(grid, Cell(2, 0), Cell(1, 0)));   // blocked goal
  EXPECT_FALSE(Reachable(grid, Cell(2, 0), Cell(3, 0)));   // goal outside
  EXPECT_FALSE(Reachable(grid, Cell(-1, 0), Cell(2, 0)));  // start outside
}

TEST(ReachabilityTest, BlockedOrOutsideStartReachesNothingAndReportsNoRun) {
  const Mask m = RandomMask(12, 9, 0.3, 5);
  Mask full = m;
  for (auto& b : full.blocked) b = 1;
  for (const Cell& start : {Cell(-1, 0), Cell(0, -1), Cell(12, 3), Cell(3, 9), Cell(4, 4)}) {
    for (const Connectivity c : kConnectivities) {
      int calls = 0;
      std::vector<std::uint8_t> r;
      FloodRuns(full.View(), start, c, &r, [&](int, int, int) { return ++calls > 0; });
      EXPECT_EQ(r, std::vector<std::uint8_t>(m.blocked.size(), 0)) << start.transpose();
      EXPECT_EQ(calls, 0);
      if (!m.Free(start.x(), start.y())) {
        FloodRuns(m.View(), start, c, &r, [&](int, int, int) { return ++calls > 0; });
        EXPECT_EQ(r, std::vector<std::uint8_t>(m.blocked.size(), 0)) << start.transpose();
        EXPECT_EQ(calls, 0);
      }
    }
  }
  const Mask empty{0, 0, {}};
  std::vector<std::uint8_t> r = {1, 2};
  FloodRuns(empty.View(), Cell(0, 0), Connectivity::kEight, &r, nullptr);
  EXPECT_TRUE(r.empty());
  EXPECT_TRUE(LabelComponents(empty.View(), Connectivity::kEight).empty());
}

TEST(ReachabilityTest, ReportedRunsAreMaximalDisjointAndCoverTheFill) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Mask m = RandomMask(41, 27, 0.35, seed);
    const Cell start(20, 13);
    m.blocked[static_cast<size_t>(start.y()) * m.width + start.x()] = 0;  // a fill to look at
    for (const Connectivity c : kConnectivities) {
      std::vector<std::uint8_t> painted(m.blocked.size(), 0);
      std::vector<std::uint8_t> r;
      FloodRuns(m.View(), start, c, &r, [&](int y, int x0, int x1) {
        EXPECT_LE(x0, x1);
        EXPECT_FALSE(m.Free(x0 - 1, y));
        EXPECT_FALSE(m.Free(x1 + 1, y));
        for (int x = x0; x <= x1; ++x) {
          EXPECT_TRUE(m.Free(x, y));
          EXPECT_EQ(painted[static_cast<size_t>(y) * m.width + x], 0) << "run reported twice";
          painted[static_cast<size_t>(y) * m.width + x] = 1;
        }
        return true;
      });
      EXPECT_EQ(painted, r);
      EXPECT_EQ(r, BruteForceFill(m, start, c));
    }
  }
}

TEST(ReachabilityTest, StoppingEarlyKeepsExactlyTheReportedRuns) {
  Mask m = RandomMask(50, 50, 0.3, 9);
  const Cell start(25, 25);
  m.blocked[static_cast<size_t>(start.y()) * m.width + start.x()] = 0;
  for (const Connectivity c : kConnectivities) {
    std::vector<std::tuple<int, int, int>> all_runs;
    std::vector<std::uint8_t> all;
    FloodRuns(m.View(), start, c, &all, [&](int y, int x0, int x1) {
      all_runs.emplace_back(y, x0, x1);
      return true;
    });
    const int total_runs = static_cast<int>(all_runs.size());
    ASSERT_GT(total_runs, 10);
    for (const int stop_after : {1, 2, total_runs / 2, total_runs}) {
      std::vector<std::uint8_t> painted(m.blocked.size(), 0);
      std::vector<std::tuple<int, int, int>> runs;
      std::vector<std::uint8_t> r;
      FloodRuns(m.View(), start, c, &r, [&](int y, int x0, int x1) {
        for (int x = x0; x <= x1; ++x) painted[static_cast<size_t>(y) * m.width + x] = 1;
        runs.emplace_back(y, x0, x1);
        return static_cast<int>(runs.size()) < stop_after;
      });
      ASSERT_EQ(static_cast<int>(runs.size()), stop_after);
      // The same runs in the same order as the full search, cut off after the last reported.
      EXPECT_TRUE(std::equal(runs.begin(), runs.end(), all_runs.begin()))
          << "stopped after " << stop_after;
      EXPECT_EQ(r, painted) << "stopped after " << stop_after;
    }
  }
}

TEST(ReachabilityTest, LabelComponentsEqualsBruteForceLabels) {
  for (const Size& size : kSizes) {
    for (const double density : kDensities) {
      for (std::uint64_t seed = 1; seed <= 2; ++seed) {
        const Mask m = RandomMask(size.width, size.height, density, seed);
        for (const Connectivity c : kConnectivities) {
          ASSERT_EQ(LabelComponents(m.View(), c), BruteForceLabels(m, c))
              << size.width << "x" << size.height << " density " << density << " seed " << seed
              << " eight " << (c == Connectivity::kEight);
        }
      }
    }
  }
  const PlanningGrid grid = testing::RandomGrid(30, 20, 0.4, 3);
  const Mask m{grid.info.width, grid.info.height, grid.blocked};
  EXPECT_EQ(LabelFreeComponents(grid), BruteForceLabels(m, Connectivity::kNoCornerCutting));
}

}  // namespace
}  // namespace entropy_explorer::planning
