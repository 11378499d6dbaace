#include "entropy_explorer/core/exploration/selection_cache.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/exploration/entropy_gain_selector.h"
#include "entropy_explorer/core/exploration/entropy_goal_selector.h"
#include "entropy_explorer/core/exploration/exploration_state.h"
#include "entropy_explorer/core/exploration/frontier_cells.h"
#include "entropy_explorer/core/exploration/frontier_selector.h"
#include "entropy_explorer/core/exploration/planning_grid_cache.h"
#include "entropy_explorer/core/planning/reachability.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

using testing::kFree;
using testing::kOccupied;
using testing::UnknownMap;

// Paints a random box of unknown, free or occupied cells.
void PaintRandomBox(std::mt19937_64* rng, mapping::OccupancyGrid* map) {
  const GridInfo& info = map->info();
  std::uniform_int_distribution<int> x(0, info.width - 1);
  std::uniform_int_distribution<int> y(0, info.height - 1);
  std::uniform_int_distribution<int> size(1, 6);
  std::uniform_int_distribution<int> kind(0, 2);
  const int x0 = x(*rng);
  const int y0 = y(*rng);
  const int w = size(*rng);
  const int h = size(*rng);
  const int k = kind(*rng);
  const float value = k == 0 ? 0.0f : k == 1 ? kFree : kOccupied;
  for (int yy = y0; yy < std::min(info.height, y0 + h); ++yy) {
    for (int xx = x0; xx < std::min(info.width, x0 + w); ++xx) {
      map->SetLogOdds(Cell(xx, yy), value);
    }
  }
}

mapping::OccupancyGrid RandomMap(std::uint64_t seed, int width, int height) {
  std::mt19937_64 rng(DeriveSeed(seed, "selection_cache_test"));
  mapping::OccupancyGrid map = UnknownMap(width, height);
  const GridInfo& info = map.info();
  for (int i = 0; i < info.NumCells(); ++i) {
    const double u = NormalSampler::Uniform(rng);
    if (u < 0.7) map.SetLogOdds(info.CellOfIndex(i), u < 0.12 ? kOccupied : kFree);
  }
  return map;
}

// A width x height hall of free cells, walled on the left, top and bottom, observed for
// x < observed cells; unknown beyond.
mapping::OccupancyGrid Hall(int width, int height, int observed) {
  mapping::OccupancyGrid map = UnknownMap(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < observed; ++x) {
      const bool border = x == 0 || y == 0 || y == height - 1;
      map.SetLogOdds(Cell(x, y), border ? kOccupied : kFree);
    }
  }
  return map;
}

planning::InflationConfig NoInflation() {
  planning::InflationConfig inflation;
  inflation.robot_radius_m = 0.0;
  inflation.margin_m = 0.0;
  return inflation;
}

// Kept across edits, the frontier mask equals a full FrontierMask after every one, and an edit
// of a few rows recomputes only the rows around them.
TEST(SelectionCacheTest, FrontierKeptAcrossEditsEqualsAFullMask) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    mapping::OccupancyGrid map = RandomMap(seed, 41, 37);
    std::mt19937_64 rng(DeriveSeed(seed, "selection_cache_edits"));
    SelectionCache cache;
    std::vector<std::uint8_t> expected;
    for (int step = 0; step < 60; ++step) {
      FrontierMask(map, &expected);
      ASSERT_EQ(cache.Frontier(map), expected) << "seed " << seed << " step " << step;
      if (step > 0) {
        EXPECT_LE(cache.last_frontier_rows(), 6 + 2) << "seed " << seed;
      }
      PaintRandomBox(&rng, &map);
    }
    ASSERT_EQ(cache.Frontier(map), (FrontierMask(map, &expected), expected));
    // Nothing changed since: nothing recomputed.
    cache.Frontier(map);
    EXPECT_EQ(cache.last_frontier_rows(), 0);
  }
}

// A map of another size (or a copy from another source: other stamps) is handled whole.
TEST(SelectionCacheTest, FrontierOfAnotherGridIsComputedWhole) {
  SelectionCache cache;
  const mapping::OccupancyGrid a = RandomMap(1, 20, 10);
  const mapping::OccupancyGrid b = RandomMap(2, 13, 17);
  std::vector<std::uint8_t> expected;
  FrontierMask(a, &expected);
  EXPECT_EQ(cache.Frontier(a), expected);
  FrontierMask(b, &expected);
  EXPECT_EQ(cache.Frontier(b), expected);
  EXPECT_EQ(cache.last_frontier_rows(), 17);
}

// Reachable equals ReachableCells from every start; it floods again only when the start lies
// outside the last component or the grid's blocked cells changed (even in the same object).
TEST(SelectionCacheTest, ReachableIsReusedOnlyWhenExact) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    mapping::OccupancyGrid map = RandomMap(seed, 33, 29);
    std::mt19937_64 rng(DeriveSeed(seed, "selection_cache_reach"));
    SelectionCache cache;
    PlanningGridCache grids;
    for (int step = 0; step < 12; ++step) {
      const planning::PlanningGrid& grid = grids.Update(map, NoInflation());
      for (int i = 0; i < grid.info.NumCells(); i += 5) {
        const Cell start = grid.info.CellOfIndex(i);
        std::vector<std::uint8_t> expected;
        planning::ReachableCells(grid, start, &expected);
        ASSERT_EQ(cache.Reachable(grid, start), expected) << "seed " << seed << " start " << i;
        // Another cell of the same component: the same answer, without a flood.
        for (int j = grid.info.NumCells() - 1; j >= 0; --j) {
          if (!expected[static_cast<size_t>(j)] || j == i) continue;
          const int floods = cache.floods();
          ASSERT_EQ(cache.Reachable(grid, grid.info.CellOfIndex(j)), expected);
          EXPECT_EQ(cache.floods(), floods) << "seed " << seed << " start " << i;
          break;
        }
      }
      // The same start on an unchanged grid never floods again.
      const Cell start = grid.info.CellOfIndex(grid.info.NumCells() / 2);
      cache.Reachable(grid, start);
      const int floods = cache.floods();
      cache.Reachable(grid, start);
      if (!grid.IsBlocked(start)) {
        EXPECT_EQ(cache.floods(), floods);
      }
      PaintRandomBox(&rng, &map);
      PaintRandomBox(&rng, &map);
    }
  }
}

TEST(SelectionCacheTest, ReachableFloodsAgainWhenTheSameGridObjectChanges) {
  mapping::OccupancyGrid map = UnknownMap(20, 5);
  for (int x = 0; x < 20; ++x) {
    for (int y = 0; y < 5; ++y) map.SetLogOdds(Cell(x, y), kFree);
  }
  planning::PlanningGrid grid = PlanningGridFromMap(map, NoInflation());
  SelectionCache cache;
  EXPECT_EQ(cache.Reachable(grid, Cell(1, 1))[grid.info.Index(Cell(18, 1))], 1);
  // A wall across the corridor, written into the same object.
  for (int y = 0; y < 5; ++y) grid.blocked[grid.info.Index(Cell(10, y))] = 1;
  EXPECT_EQ(cache.Reachable(grid, Cell(1, 1))[grid.info.Index(Cell(18, 1))], 0);
  EXPECT_EQ(cache.floods(), 2);
  // The far side is another component: its own flood.
  EXPECT_EQ(cache.Reachable(grid, Cell(18, 1))[grid.info.Index(Cell(1, 1))], 0);
  EXPECT_EQ(cache.floods(), 3);
  // A blocked start: nothing reachable.
  const std::vector<std::uint8_t>& none = cache.Reachable(grid, Cell(10, 2));
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
  // Outside the grid: nothing reachable either, and no throw.
  const std::vector<std::uint8_t>& outside = cache.Reachable(grid, Cell(-3, 40));
  EXPECT_EQ(std::count(outside.begin(), outside.end(), 1), 0);
}

TEST(SelectionCacheTest, CountEqualsTheCountedFill) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    mapping::OccupancyGrid map = RandomMap(seed, 37, 23);
    std::mt19937_64 rng(DeriveSeed(seed, "selection_cache_count"));
    SelectionCache cache;
    for (int step = 0; step < 10; ++step) {
      const planning::PlanningGrid grid = PlanningGridFromMap(map, NoInflation());
      std::vector<std::uint8_t> scratch;
      for (int i = 0; i < grid.info.NumCells(); i += 11) {
        const Cell start = grid.info.CellOfIndex(i);
        ASSERT_EQ(cache.CountReachableFrontier(map, grid, start),
                  CountReachableFrontierCells(map, grid, start, std::numeric_limits<int>::max(),
                                              &scratch))
            << "seed " << seed << " step " << step << " start " << i;
      }
      PaintRandomBox(&rng, &map);
    }
  }
}

TEST(SelectionCacheTest, CountWithAMismatchedPlanningGridIsAnError) {
  SelectionCache cache;
  const mapping::OccupancyGrid map = UnknownMap(10, 10);
  const planning::PlanningGrid grid = PlanningGridFromMap(UnknownMap(11, 10), NoInflation());
  EXPECT_THROW(cache.CountReachableFrontier(map, grid, Cell(1, 1)), std::invalid_argument);
}

// One selection cycle of an ExplorationState floods the robot's component once: the truthful
// stop's count, the entropy selector's prefilter (in both its windows) and the nearest-frontier
// fallback share it.
TEST(SelectionCacheTest, ACycleFloodsTheRobotsComponentOnce) {
  // A free 50 x 10 m hall observed for x < 40 m: its frontier, 38 m from (2, 2), is beyond the
  // entropy selector's wider window (36 m), so the fallback picks the goal.
  const mapping::OccupancyGrid map = Hall(500, 100, 400);
  ExplorationState explorer(std::make_unique<EntropyGoalSelector>(), ExplorationConfig());
  const ExplorationStep step = explorer.Step(0.0, map, Vec2(2.0, 2.0), {});
  ASSERT_TRUE(step.selection_ran);
  ASSERT_TRUE(step.goal_changed);
  EXPECT_EQ(step.source, SelectionSource::kNearestFrontier);
  EXPECT_GT(step.reachable_frontier_cells, 0);
  EXPECT_EQ(explorer.selection_cache().floods(), 1);
}

// Records the cache it is given.
class CacheRecordingSelector : public GoalSelector {
 public:
  explicit CacheRecordingSelector(SelectionCache** given) : given_(given) {}
  SelectionResult Select(const mapping::OccupancyGrid&, const planning::PlanningGrid&,
                         const Vec2&, const std::vector<Vec2>&) override {
    return SelectionResult();
  }
  void Blacklist(const Vec2&) override {}
  void UseCache(SelectionCache* cache) override { *given_ = cache; }
  int cycle() const override { return 0; }
  const char* name() const override { return "recording"; }

 private:
  SelectionCache** given_;
};

TEST(SelectionCacheTest, ExplorationStateGivesItsCacheToTheSelector) {
  SelectionCache* given = nullptr;
  ExplorationState explorer(std::make_unique<CacheRecordingSelector>(&given), ExplorationConfig());
  EXPECT_EQ(given, &explorer.selection_cache());
}

// Each selector computes through the cache it is given: one flood, and the frontier mask where
// it needs one.
TEST(SelectionCacheTest, SelectorsUseTheCacheTheyAreGiven) {
  const mapping::OccupancyGrid map = Hall(120, 60, 80);
  const planning::PlanningGrid grid = PlanningGridFromMap(map, planning::InflationConfig());
  std::vector<std::unique_ptr<GoalSelector>> selectors;
  selectors.push_back(std::make_unique<EntropyGoalSelector>());
  selectors.push_back(std::make_unique<FrontierSelector>(FrontierSelectorConfig()));
  selectors.push_back(std::make_unique<EntropyGainSelector>());
  for (const std::unique_ptr<GoalSelector>& selector : selectors) {
    SelectionCache cache;
    selector->UseCache(&cache);
    const SelectionResult r = selector->Select(map, grid, Vec2(2.0, 3.0), {});
    EXPECT_TRUE(r.ok()) << selector->name();
    const bool floods = std::string(selector->name()) != "entropy_gain";
    EXPECT_EQ(cache.floods(), floods ? 1 : 0) << selector->name();
    const bool frontier = std::string(selector->name()) != "entropy";
    EXPECT_EQ(cache.last_frontier_rows(), frontier ? 60 : 0) << selector->name();
  }
}

}  // namespace
}  // namespace entropy_explorer::exploration
