// Occupancy grid updates against octomap::OcTree::insertPointCloud on the identical scans
// (120 rays, 5 m, 0.05 m cells, the grid's log-odds parameters given to the OcTree too), the
// cost of mirroring the grid into an OcTree, the per-step layers, and memory of both maps.
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/mapping/octomap_mirror.h"
#include "entropy_explorer/core/sim/segment_index.h"
#include "entropy_explorer/core/world/world.h"

namespace {

using entropy_explorer::GridInfo;
using entropy_explorer::NormalSampler;
using entropy_explorer::Vec2;
namespace mapping = entropy_explorer::mapping;
namespace sim = entropy_explorer::sim;
namespace world = entropy_explorer::world;

constexpr double kResolution = 0.05;
constexpr int kRays = 120;
constexpr double kRangeMin = 0.1;
constexpr double kRangeMax = 5.0;
constexpr int kNumScans = 200;

// 18 m x 18 m room with six boxes; with the 1 m margin the grid is 400 x 400 cells at 0.05 m.
world::World Room() {
  world::World w;
  w.boundary_min = Vec2(0, 0);
  w.boundary_max = Vec2(18, 18);
  const double boxes[6][4] = {{3, 3, 5, 4},     {8, 2, 9, 7},    {12, 10, 16, 11},
                              {4, 12, 6, 15},   {10, 14, 11, 16}, {14, 3, 15.5, 5}};
  for (const auto& b : boxes) {
    world::Polygon p;
    p.vertices = {Vec2(b[0], b[1]), Vec2(b[2], b[1]), Vec2(b[2], b[3]), Vec2(b[0], b[3])};
    w.obstacles.push_back(p);
  }
  return w;
}

struct Scan {
  Vec2 origin;
  std::vector<float> ranges;
  octomap::Pointcloud cloud;  // endpoints at z = resolution / 2; no-return rays beyond max range
};

struct Fixture {
  world::World room = Room();
  GridInfo info;
  std::vector<Scan> scans;
  int64_t ray_cells = 0;     // grid cell updates over all scans (once per ray per cell)
  int64_t octree_cells = 0;  // distinct OcTree keys updated over all scans (insertPointCloud)

  Fixture() {
    info = mapping::OccupancyGrid::GridForBounds(room.boundary_min, room.boundary_max, 1.0,
                                                 kResolution);
    const sim::SegmentIndex index(room.WallSegments());
    std::mt19937_64 rng(entropy_explorer::DeriveSeed(1, "occupancy_grid_bench"));
    const double z = kResolution / 2;
    while (static_cast<int>(scans.size()) < kNumScans) {
      const Vec2 p(0.3 + 17.4 * NormalSampler::Uniform(rng),
                   0.3 + 17.4 * NormalSampler::Uniform(rng));
      if (!room.IsFree(p) || room.DistanceToWalls(p) < 0.2) continue;
      Scan s;
      s.origin = p;
      for (int i = 0; i < kRays; ++i) {
        const double a = -M_PI + i * (2 * M_PI / kRays);
        const Vec2 d(std::cos(a), std::sin(a));
        const std::optional<double> r = index.CastRay(p, d, kRangeMax);
        const bool hit = r && *r < kRangeMax;
        s.ranges.push_back(hit ? static_cast<float>(*r) : std::numeric_limits<float>::infinity());
        const double shown = hit ? *r : kRangeMax + 1.0;
        s.cloud.push_back(static_cast<float>(p.x() + shown * d.x()),
                          static_cast<float>(p.y() + shown * d.y()), static_cast<float>(z));
      }
      scans.push_back(std::move(s));
    }
    mapping::OccupancyGrid grid(info);
    octomap::OcTree tree(kResolution);
    for (const Scan& s : scans) {
      ray_cells += grid.IntegrateScan(View(s)).cells_updated;
      octomap::KeySet free_cells, occupied_cells;
      tree.computeUpdate(s.cloud, Origin3(s), free_cells, occupied_cells, kRangeMax);
      octree_cells += static_cast<int64_t>(free_cells.size() + occupied_cells.size());
    }
  }

  static mapping::ScanView View(const Scan& s) {
    mapping::ScanView v;
    v.origin = s.origin;
    v.angle_min_rad = -M_PI;
    v.angle_increment_rad = 2 * M_PI / kRays;
    v.ranges = s.ranges.data();
    v.count = kRays;
    v.range_min_m = kRangeMin;
    v.range_max_m = kRangeMax;
    return v;
  }
  static octomap::point3d Origin3(const Scan& s) {
    return octomap::point3d(static_cast<float>(s.origin.x()), static_cast<float>(s.origin.y()),
                            static_cast<float>(kResolution / 2));
  }
};

const Fixture& GetFixture() {
  static const Fixture fixture;
  return fixture;
}

double ProbabilityOf(double l) { return 1.0 - 1.0 / (1.0 + std::exp(l)); }

// An OcTree with the grid's map math: hit +0.85, miss -0.4, clamp [-10, 10].
void ConfigureLikeGrid(octomap::OcTree* tree) {
  const mapping::OccupancyGridConfig c;
  tree->setProbHit(ProbabilityOf(c.l_occ));
  tree->setProbMiss(ProbabilityOf(c.l_free));
  tree->setClampingThresMin(ProbabilityOf(c.l_min));
  tree->setClampingThresMax(ProbabilityOf(c.l_max));
}

// items = rays; cells_per_s from the cells one pass over the scans updates.
void SetRates(benchmark::State& state, int64_t cells_per_pass, int scans_per_iteration = 1) {
  const double scans = static_cast<double>(state.iterations()) * scans_per_iteration;
  state.SetItemsProcessed(static_cast<int64_t>(scans) * kRays);
  state.counters["cells_per_s"] = benchmark::Counter(
      static_cast<double>(cells_per_pass) / kNumScans * scans, benchmark::Counter::kIsRate);
}

// One scan per iteration, cycling through the 200 scans on a persistent map.
void BM_OccupancyGrid_IntegrateScan(benchmark::State& state) {
  const Fixture& f = GetFixture();
  mapping::OccupancyGrid grid(f.info);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(grid.IntegrateScan(Fixture::View(f.scans[k])));
    k = (k + 1) % f.scans.size();
  }
  SetRates(state, f.ray_cells);
}
BENCHMARK(BM_OccupancyGrid_IntegrateScan);

// As the mapping nodelet runs it: also collect the touched cells for the mirror.
void BM_OccupancyGrid_IntegrateScanTouched(benchmark::State& state) {
  const Fixture& f = GetFixture();
  mapping::OccupancyGrid grid(f.info);
  std::vector<int> touched;
  size_t k = 0;
  for (auto _ : state) {
    grid.IntegrateScan(Fixture::View(f.scans[k]), &touched);
    benchmark::DoNotOptimize(touched.data());
    k = (k + 1) % f.scans.size();
  }
  SetRates(state, f.ray_cells);
}
BENCHMARK(BM_OccupancyGrid_IntegrateScanTouched);

// Baseline: OctoMap's own scan insertion on the identical scans, persistent tree.
void BM_OctoMap_InsertPointCloud(benchmark::State& state) {
  const Fixture& f = GetFixture();
  octomap::OcTree tree(kResolution);
  ConfigureLikeGrid(&tree);
  size_t k = 0;
  for (auto _ : state) {
    tree.insertPointCloud(f.scans[k].cloud, Fixture::Origin3(f.scans[k]), kRangeMax);
    k = (k + 1) % f.scans.size();
  }
  SetRates(state, f.octree_cells);
}
BENCHMARK(BM_OctoMap_InsertPointCloud);

// A whole mapping session from an empty map (200 scans per iteration, map built and freed
// inside): the grid integrating and mirroring every scan, against OctoMap inserting them. This
// includes creating every node, which the steady-state cases below amortise away.
void BM_Session_GridPlusMirror(benchmark::State& state) {
  const Fixture& f = GetFixture();
  std::vector<int> touched;
  for (auto _ : state) {
    mapping::OccupancyGrid grid(f.info);
    mapping::OctomapMirror mirror(grid);
    for (const Scan& s : f.scans) {
      grid.IntegrateScan(Fixture::View(s), &touched);
      mirror.Update(grid, touched);
    }
    benchmark::DoNotOptimize(mirror.NumNodes());
  }
  SetRates(state, f.ray_cells, kNumScans);
}
BENCHMARK(BM_Session_GridPlusMirror)->Unit(benchmark::kMillisecond);

void BM_Session_GridOnly(benchmark::State& state) {
  const Fixture& f = GetFixture();
  for (auto _ : state) {
    mapping::OccupancyGrid grid(f.info);
    for (const Scan& s : f.scans) grid.IntegrateScan(Fixture::View(s));
    benchmark::DoNotOptimize(grid.NormalizedEntropy());
  }
  SetRates(state, f.ray_cells, kNumScans);
}
BENCHMARK(BM_Session_GridOnly)->Unit(benchmark::kMillisecond);

void BM_Session_OctoMapInsertPointCloud(benchmark::State& state) {
  const Fixture& f = GetFixture();
  for (auto _ : state) {
    octomap::OcTree tree(kResolution);
    ConfigureLikeGrid(&tree);
    for (const Scan& s : f.scans) tree.insertPointCloud(s.cloud, Fixture::Origin3(s), kRangeMax);
    benchmark::DoNotOptimize(tree.size());
  }
  SetRates(state, f.octree_cells, kNumScans);
}
BENCHMARK(BM_Session_OctoMapInsertPointCloud)->Unit(benchmark::kMillisecond);

// The lazy inner-node refresh that tree() and the writers run after in-place leaf writes.
void BM_OctomapMirror_RefreshInnerNodes(benchmark::State& state) {
  const Fixture& f = GetFixture();
  mapping::OccupancyGrid grid(f.info);
  mapping::OctomapMirror mirror(grid);
  std::vector<int> touched;
  for (const Scan& s : f.scans) {
    grid.IntegrateScan(Fixture::View(s), &touched);
    mirror.Update(grid, touched);
  }
  size_t k = 0;
  for (auto _ : state) {
    grid.IntegrateScan(Fixture::View(f.scans[k]), &touched);
    mirror.Update(grid, touched);
    benchmark::DoNotOptimize(mirror.tree().size());
    k = (k + 1) % f.scans.size();
  }
}
BENCHMARK(BM_OctomapMirror_RefreshInnerNodes)->Unit(benchmark::kMicrosecond);

// Mirror Update alone. The touched lists come from integrating the scans in order into a
// fresh grid (arg 0: first pass, every cell new, the most cells per scan) or into a grid that
// has already seen every scan once (arg 1: the steady state of a long run).
void BM_OctomapMirror_Update(benchmark::State& state) {
  const Fixture& f = GetFixture();
  mapping::OccupancyGrid grid(f.info);
  std::vector<std::vector<int>> touched(f.scans.size());
  for (int pass = 0; pass <= state.range(0); ++pass) {
    for (size_t k = 0; k < f.scans.size(); ++k) {
      grid.IntegrateScan(Fixture::View(f.scans[k]), &touched[k]);
    }
  }
  mapping::OctomapMirror mirror(grid);
  mirror.UpdateAll(grid);
  int64_t cells = 0;
  for (const auto& t : touched) cells += static_cast<int64_t>(t.size());
  size_t k = 0;
  for (auto _ : state) {
    mirror.Update(grid, touched[k]);
    k = (k + 1) % f.scans.size();
  }
  state.SetItemsProcessed(state.iterations() * kRays);
  state.counters["touched_per_scan"] = static_cast<double>(cells) / kNumScans;
}
BENCHMARK(BM_OctomapMirror_Update)->Arg(0)->Arg(1);

// Layers published on some steps, on the 400 x 400 map after all scans.
mapping::OccupancyGrid MappedGrid() {
  const Fixture& f = GetFixture();
  mapping::OccupancyGrid grid(f.info);
  for (const Scan& s : f.scans) grid.IntegrateScan(Fixture::View(s));
  return grid;
}

void BM_OccupancyGrid_EntropyLayer(benchmark::State& state) {
  const mapping::OccupancyGrid grid = MappedGrid();
  std::vector<int8_t> layer;
  for (auto _ : state) {
    grid.EntropyLayer(&layer);
    benchmark::DoNotOptimize(layer.data());
  }
  state.counters["cells"] = grid.info().NumCells();
}
BENCHMARK(BM_OccupancyGrid_EntropyLayer)->Unit(benchmark::kMicrosecond);

// Reference for the table: the same layer computed with exp/log per cell.
void BM_OccupancyGrid_EntropyLayerDirect(benchmark::State& state) {
  const mapping::OccupancyGrid grid = MappedGrid();
  std::vector<int8_t> layer(grid.log_odds().size());
  for (auto _ : state) {
    for (size_t i = 0; i < layer.size(); ++i) {
      const double p = ProbabilityOf(grid.log_odds()[i]);
      const double h = (p > 0 && p < 1) ? -p * std::log(p) - (1 - p) * std::log(1 - p) : 0.0;
      layer[i] = static_cast<int8_t>(std::lround(100.0 * h / std::log(2.0)));
    }
    benchmark::DoNotOptimize(layer.data());
  }
}
BENCHMARK(BM_OccupancyGrid_EntropyLayerDirect)->Unit(benchmark::kMicrosecond);

void BM_OccupancyGrid_ToOccupancy(benchmark::State& state) {
  const mapping::OccupancyGrid grid = MappedGrid();
  std::vector<int8_t> data;
  for (auto _ : state) {
    grid.ToOccupancy(&data);
    benchmark::DoNotOptimize(data.data());
  }
}
BENCHMARK(BM_OccupancyGrid_ToOccupancy)->Unit(benchmark::kMicrosecond);

// Memory of the same map (all 200 scans) as grid, as its mirror, and as OctoMap's own tree.
void BM_Memory_SameMap(benchmark::State& state) {
  const Fixture& f = GetFixture();
  mapping::OccupancyGrid grid = MappedGrid();
  mapping::OctomapMirror mirror(grid);
  mirror.UpdateAll(grid);
  octomap::OcTree tree(kResolution);
  ConfigureLikeGrid(&tree);
  for (const Scan& s : f.scans) tree.insertPointCloud(s.cloud, Fixture::Origin3(s), kRangeMax);
  for (auto _ : state) benchmark::DoNotOptimize(grid.MemoryUsage());
  size_t known = 0;
  for (float l : grid.log_odds()) known += l != 0.0f;
  state.counters["grid_bytes"] = static_cast<double>(grid.MemoryUsage());
  state.counters["mirror_bytes"] = static_cast<double>(mirror.MemoryUsage());
  state.counters["octree_bytes"] = static_cast<double>(tree.memoryUsage());
  state.counters["grid_known_cells"] = static_cast<double>(known);
  state.counters["octree_leaves"] = static_cast<double>(tree.getNumLeafNodes());
}
BENCHMARK(BM_Memory_SameMap)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
