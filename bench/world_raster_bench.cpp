// World rasterization and the coverage denominator on a 400 x 400 grid (40 m at 0.1 m) with
// 125 random boxes (500 edges + 4 boundary edges), against the per-cell baseline that tests
// IsFree() and the distance to every wall segment.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/world/world.h"
#include "entropy_explorer/core/world/world_raster.h"

namespace {

using entropy_explorer::GridInfo;
using entropy_explorer::NormalSampler;
using entropy_explorer::Vec2;
namespace world = entropy_explorer::world;

constexpr double kRobotRadius = 0.4;

world::World Boxes() {
  world::World w;
  w.boundary_max = Vec2(40, 40);
  w.start = Vec2(0.5, 0.5);
  std::mt19937_64 rng(entropy_explorer::DeriveSeed(1, "world_raster_bench"));
  for (int i = 0; i < 125; ++i) {
    const double x = 1.0 + 37.0 * NormalSampler::Uniform(rng);
    const double y = 1.0 + 37.0 * NormalSampler::Uniform(rng);
    const double sx = 0.2 + 1.5 * NormalSampler::Uniform(rng);
    const double sy = 0.2 + 1.5 * NormalSampler::Uniform(rng);
    w.obstacles.push_back(
        world::Polygon{{Vec2(x, y), Vec2(x + sx, y), Vec2(x + sx, y + sy), Vec2(x, y + sy)}});
  }
  return w;
}

GridInfo Grid(const world::World& w) { return world::WorldGridInfo(w, 0.1, 0.0); }

void BM_WorldRaster_RasterizeOccupied(benchmark::State& state) {
  const world::World w = Boxes();
  const GridInfo g = Grid(w);
  for (auto _ : state) benchmark::DoNotOptimize(world::RasterizeOccupied(w, g));
  state.counters["cells"] = g.NumCells();
}
BENCHMARK(BM_WorldRaster_RasterizeOccupied)->Unit(benchmark::kMillisecond);

void BM_WorldRaster_ReachableFreeCells(benchmark::State& state) {
  const world::World w = Boxes();
  const GridInfo g = Grid(w);
  int reached = 0;
  for (auto _ : state) {
    const auto reach = world::ReachableFreeCells(w, g, kRobotRadius);
    reached = 0;
    for (auto v : reach) reached += v;
    benchmark::DoNotOptimize(reached);
  }
  state.counters["reached"] = reached;
}
BENCHMARK(BM_WorldRaster_ReachableFreeCells)->Unit(benchmark::kMillisecond);

// Baseline: the clear-cell mask alone (no flood fill) from IsFree() and an exact distance to
// every segment per cell.
void BM_WorldRaster_BruteForceClearMask(benchmark::State& state) {
  const world::World w = Boxes();
  const GridInfo g = Grid(w);
  const std::vector<entropy_explorer::Segment> walls = w.WallSegments();
  int clear = 0;
  for (auto _ : state) {
    std::vector<std::uint8_t> mask(g.NumCells(), 0);
    for (int i = 0; i < g.NumCells(); ++i) {
      const Vec2 p = g.CellCenter(g.CellOfIndex(i));
      if (!w.IsFree(p)) continue;
      bool ok = true;
      for (const auto& s : walls) {
        if (world::PointSegmentDistance(p, s) < kRobotRadius) {
          ok = false;
          break;
        }
      }
      mask[i] = ok;
    }
    clear = 0;
    for (auto v : mask) clear += v;
    benchmark::DoNotOptimize(clear);
  }
  state.counters["clear"] = clear;
}
BENCHMARK(BM_WorldRaster_BruteForceClearMask)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
