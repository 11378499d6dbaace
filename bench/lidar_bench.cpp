// LiDAR ray casting: the grid-indexed SegmentIndex against testing every wall segment, on the
// same world, positions and rays; plus one full simulator step (motion, scan, camera).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/sim/lidar_model.h"
#include "entropy_explorer/core/sim/segment_index.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "entropy_explorer/core/world/world.h"

namespace {

using entropy_explorer::NormalSampler;
using entropy_explorer::Segment;
using entropy_explorer::Vec2;
namespace sim = entropy_explorer::sim;
namespace world = entropy_explorer::world;

constexpr int kNumPositions = 256;

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * NormalSampler::Uniform(rng);
}

// 25 m x 25 m with 110 random convex polygons (3..8 vertices, radius 0.2..0.8 m): ~600 edges.
world::World BenchWorld() {
  std::mt19937_64 rng(2024);
  world::World w;
  w.boundary_min = Vec2(0, 0);
  w.boundary_max = Vec2(25, 25);
  for (int p = 0; p < 110; ++p) {
    const Vec2 centre(Uniform(rng, 1, 24), Uniform(rng, 1, 24));
    const double radius = Uniform(rng, 0.2, 0.8);
    const int k = 3 + static_cast<int>(rng() % 6);
    const double base = Uniform(rng, 0, 2 * M_PI);
    world::Polygon poly;
    for (int i = 0; i < k; ++i) {
      const double a = base + (i + Uniform(rng, 0, 0.8)) * 2 * M_PI / k;
      poly.vertices.push_back(centre + radius * Vec2(std::cos(a), std::sin(a)));
    }
    w.obstacles.push_back(poly);
  }
  for (int i = 0; i < 10; ++i) {
    Vec2 b;
    do b = Vec2(Uniform(rng, 0.5, 24.5), Uniform(rng, 0.5, 24.5));
    while (!w.IsFree(b));
    w.beacons.push_back(b);
  }
  do w.start = Vec2(Uniform(rng, 1, 24), Uniform(rng, 1, 24));
  while (!w.IsFree(w.start) || w.DistanceToWalls(w.start) < 0.3);
  return w;
}

std::vector<Vec2> FreePositions(const world::World& w) {
  std::mt19937_64 rng(77);
  std::vector<Vec2> out;
  while (static_cast<int>(out.size()) < kNumPositions) {
    const Vec2 p(Uniform(rng, 0, 25), Uniform(rng, 0, 25));
    if (w.IsFree(p)) out.push_back(p);
  }
  return out;
}

void BM_Lidar_IndexedScan(benchmark::State& state) {
  const world::World w = BenchWorld();
  const sim::SegmentIndex index(w.WallSegments());
  const sim::LidarModel lidar{sim::LidarConfig{}};
  const std::vector<Vec2> positions = FreePositions(w);
  std::mt19937_64 rng(1);
  NormalSampler normal;
  std::vector<float> ranges;
  size_t k = 0;
  for (auto _ : state) {
    lidar.Scan(index, positions[k++ % positions.size()], rng, normal, &ranges);
    benchmark::DoNotOptimize(ranges.data());
  }
  state.counters["edges"] = static_cast<double>(index.segments().size());
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * lidar.directions().size(),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Lidar_IndexedScan);

// The same 120 rays per position through BruteForceCastRay (every segment tested), with the
// same noise and REP 117 post-processing as LidarModel::Scan, so only the ray casting differs.
void BM_Lidar_BruteForceScan(benchmark::State& state) {
  const world::World w = BenchWorld();
  const std::vector<Segment> segments = w.WallSegments();
  const sim::LidarModel lidar{sim::LidarConfig{}};
  const sim::LidarConfig& c = lidar.config();
  const std::vector<Vec2> positions = FreePositions(w);
  std::mt19937_64 rng(1);
  NormalSampler normal;
  std::vector<float> ranges(lidar.directions().size());
  size_t k = 0;
  for (auto _ : state) {
    const Vec2& pos = positions[k++ % positions.size()];
    for (size_t i = 0; i < ranges.size(); ++i) {
      const double noise = c.range_noise_std_m * normal(rng);
      const double hit =
          sim::BruteForceCastRay(segments, pos, lidar.directions()[i], c.max_range_m);
      if (!std::isfinite(hit)) {
        ranges[i] = INFINITY;
      } else {
        const double r = hit + noise;
        ranges[i] = r < c.min_range_m ? -INFINITY : static_cast<float>(std::min(r, c.max_range_m));
      }
    }
    benchmark::DoNotOptimize(ranges.data());
  }
  state.counters["edges"] = static_cast<double>(segments.size());
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * ranges.size(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Lidar_BruteForceScan);

// One simulator step as the nodelet runs it: Step + Scan + ObserveBeacons (10 beacons). The
// robot drives at 1 m/s and turns by a fixed angle whenever it collides, so it keeps exploring
// the world instead of pressing against one wall.
void BM_Simulator_Step(benchmark::State& state) {
  sim::SimulatorConfig config;
  config.seed = 5;
  sim::Simulator simulator(BenchWorld(), config);
  std::vector<float> ranges;
  std::vector<Vec2> observed;
  double heading = 0.3;
  std::int64_t steps = 0;
  size_t observations = 0;
  for (auto _ : state) {
    if (simulator.Step(Vec2(std::cos(heading), std::sin(heading))).collided) heading += 2.0;
    simulator.Scan(&ranges);
    simulator.ObserveBeacons(&observed);
    observations += observed.size();
    ++steps;
    benchmark::DoNotOptimize(ranges.data());
    benchmark::DoNotOptimize(observed.data());
  }
  state.counters["beacons_seen"] =
      static_cast<double>(observations) / static_cast<double>(std::max<std::int64_t>(1, steps));
  state.counters["collision_share"] = static_cast<double>(simulator.collisions()) /
                                      static_cast<double>(std::max<std::int64_t>(1, steps));
  state.counters["path_m"] = simulator.path_length_m();
}
BENCHMARK(BM_Simulator_Step);

}  // namespace

BENCHMARK_MAIN();
