// Goal selection on a realistic half-explored 400 x 400 map (38 m x 38 m room with boxes and
// interior walls plus the 1 m margin, at 0.1 m; 300 simulated 120-ray scans from poses in the
// left half): the entropy layers alone, layers + candidate scoring (with and without the
// reachability flood fill), the A*-checked full cycle, the pieces it is built from, the
// exploration nodelet's whole selection cycle (ExplorationState::Step: planning grid, frontier
// reachability, selection), the planning grid against its previous distance-transform
// inflation, the entropy_gain selector and its path-length wavefront (AStarPlanner::PathLengths
// against the textbook Dijkstra it replaced), and the nearest-frontier baseline on the same map
// and robot position.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <opencv2/imgproc.hpp>
#include <random>
#include <utility>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/exploration/entropy_gain_selector.h"
#include "entropy_explorer/core/exploration/entropy_goal_selector.h"
#include "entropy_explorer/core/exploration/entropy_layers.h"
#include "entropy_explorer/core/exploration/exploration_state.h"
#include "entropy_explorer/core/exploration/frontier_selector.h"
#include "entropy_explorer/core/exploration/goal_selector.h"
#include "entropy_explorer/core/exploration/planning_grid_cache.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/planning/reachability.h"
#include "entropy_explorer/core/planning/replanner.h"
#include "entropy_explorer/core/sim/segment_index.h"
#include "entropy_explorer/core/world/world.h"
#include "support/astar_reference.h"

namespace {

using entropy_explorer::Cell;
using entropy_explorer::GridInfo;
using entropy_explorer::NormalSampler;
using entropy_explorer::Vec2;
namespace exploration = entropy_explorer::exploration;
namespace mapping = entropy_explorer::mapping;
namespace planning = entropy_explorer::planning;
namespace sim = entropy_explorer::sim;
namespace world = entropy_explorer::world;

constexpr int kRays = 120;
constexpr double kRangeMax = 5.0;
constexpr int kNumScans = 300;

world::World Room() {
  world::World w;
  w.boundary_min = Vec2(0, 0);
  w.boundary_max = Vec2(38, 38);
  const double boxes[][4] = {{3, 3, 5, 4},     {8, 2, 9, 7},       {12, 10, 16, 11},
                             {4, 12, 6, 15},   {10, 14, 11, 16},   {14, 3, 15.5, 5},
                             {2, 24, 8, 24.3}, {11, 20, 11.3, 30}, {16, 30, 18, 33},
                             {22, 5, 24, 8},   {26, 15, 34, 15.3}, {28, 25, 30, 28}};
  for (const auto& b : boxes) {
    world::Polygon p;
    p.vertices = {Vec2(b[0], b[1]), Vec2(b[2], b[1]), Vec2(b[2], b[3]), Vec2(b[0], b[3])};
    w.obstacles.push_back(p);
  }
  return w;
}

void IntegrateScanAt(const sim::SegmentIndex& index, const Vec2& p, mapping::OccupancyGrid* map) {
  std::vector<float> ranges;
  for (int i = 0; i < kRays; ++i) {
    const double a = -M_PI + i * (2 * M_PI / kRays);
    const std::optional<double> r = index.CastRay(p, Vec2(std::cos(a), std::sin(a)), kRangeMax);
    ranges.push_back(r && *r < kRangeMax ? static_cast<float>(*r)
                                         : std::numeric_limits<float>::infinity());
  }
  mapping::ScanView v;
  v.origin = p;
  v.angle_min_rad = -M_PI;
  v.angle_increment_rad = 2 * M_PI / kRays;
  v.ranges = ranges.data();
  v.count = kRays;
  v.range_min_m = 0.1;
  v.range_max_m = kRangeMax;
  map->IntegrateScan(v);
}

// `map` and, as the exploration nodelet sees it one selection cycle later, `next_map`: ten more
// scans while the robot drove 1 m (10 steps at 1 m/s) from `robot` to `next_robot`. Benchmarks
// of the whole cycle alternate between the two, so that each cycle finds a realistic change
// (the layers are updated incrementally; an unchanged map would cost them nothing).
struct Fixture {
  mapping::OccupancyGrid map;
  mapping::OccupancyGrid next_map;
  planning::PlanningGrid planning_grid;
  planning::PlanningGrid next_planning_grid;
  Vec2 robot = Vec2(9.5, 18.5);
  Vec2 next_robot = Vec2(10.5, 18.5);
  std::vector<Vec2> beacons = {Vec2(5, 5), Vec2(15, 20), Vec2(8, 33), Vec2(30, 30)};

  Fixture()
      : map(mapping::OccupancyGrid::GridForBounds(Vec2(0, 0), Vec2(38, 38), 1.0, 0.1)),
        next_map(map.info()) {
    const world::World room = Room();
    const sim::SegmentIndex index(room.WallSegments());
    std::mt19937_64 rng(entropy_explorer::DeriveSeed(1, "goal_selector_bench"));
    int scans = 0;
    while (scans < kNumScans) {
      const Vec2 p(0.3 + 18.7 * NormalSampler::Uniform(rng),
                   0.3 + 37.4 * NormalSampler::Uniform(rng));
      if (!room.IsFree(p) || room.DistanceToWalls(p) < 0.3) continue;
      IntegrateScanAt(index, p, &map);
      ++scans;
    }
    next_map = map;
    for (int i = 1; i <= 10; ++i) {
      IntegrateScanAt(index, robot + (next_robot - robot) * (i / 10.0), &next_map);
    }
    planning_grid = exploration::PlanningGridFromMap(map, planning::InflationConfig());
    next_planning_grid = exploration::PlanningGridFromMap(next_map, planning::InflationConfig());
  }
  // Iteration i's map, planning grid and robot position (alternating).
  const mapping::OccupancyGrid& Map(int i) const { return i % 2 ? next_map : map; }
  const planning::PlanningGrid& Grid(int i) const {
    return i % 2 ? next_planning_grid : planning_grid;
  }
  const Vec2& Robot(int i) const { return i % 2 ? next_robot : robot; }
};

const Fixture& GetFixture() {
  static const Fixture fixture;
  return fixture;
}

void KnownShare(benchmark::State& state, const mapping::OccupancyGrid& map) {
  int known = 0;
  for (float l : map.log_odds()) known += l != 0.0f ? 1 : 0;
  state.counters["known_share"] = static_cast<double>(known) / map.info().NumCells();
}

// A full pass (the layers' record of their source map is dropped before each call; the buffers
// are reused).
void BM_EntropyLayers_Compute(benchmark::State& state) {
  const Fixture& f = GetFixture();
  exploration::EntropyLayers layers;
  for (auto _ : state) {
    layers.source_row_stamps.clear();
    exploration::ComputeEntropyLayers(f.map, &layers);
    benchmark::DoNotOptimize(layers.gradient.data);
  }
  state.SetItemsProcessed(state.iterations() * f.map.info().NumCells());
  KnownShare(state, f.map);
}
BENCHMARK(BM_EntropyLayers_Compute)->Unit(benchmark::kMicrosecond);

// The incremental update a selection cycle pays: the map alternates between `map` and
// `next_map` (ten scans apart).
void BM_EntropyLayers_AfterTenScans(benchmark::State& state) {
  const Fixture& f = GetFixture();
  exploration::EntropyLayers layers;
  exploration::ComputeEntropyLayers(f.map, &layers);
  int i = 1;
  long cells = 0;
  for (auto _ : state) {
    exploration::ComputeEntropyLayers(f.Map(i++), &layers);
    cells += layers.last_recomputed_cells;
    benchmark::DoNotOptimize(layers.gradient.data);
  }
  state.counters["recomputed_share"] =
      static_cast<double>(cells) / state.iterations() / f.map.info().NumCells();
}
BENCHMARK(BM_EntropyLayers_AfterTenScans)->Unit(benchmark::kMicrosecond);

// Steps 1-6 without A*: layers, candidate filters, top-k, scores, sort. prefilter = 0 is the
// report's pipeline; 1 adds the reachability flood fill from the robot. Alternating maps.
void BM_EntropySelector_LayersAndScoring(benchmark::State& state) {
  const Fixture& f = GetFixture();
  exploration::EntropyGoalSelectorConfig config;
  config.search.reachability_prefilter = state.range(0) != 0;
  exploration::EntropyGoalSelector selector(config);
  selector.UpdateVisits(f.map.info(), f.robot);
  size_t candidates = 0;
  int i = 0;
  for (auto _ : state) {
    const exploration::EntropyRanking r = selector.Rank(f.Map(i), f.Grid(i), f.Robot(i), f.beacons);
    ++i;
    candidates = r.candidates.size();
    benchmark::DoNotOptimize(candidates);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
}
BENCHMARK(BM_EntropySelector_LayersAndScoring)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A full selection cycle in steady state (buffers warm): visit update, ranking, A* to
// candidates in score order. Reachability prefilter on (the default). Alternating maps.
// Select cycles of a default-configured selector on the alternating maps; the last result.
template <typename Selector>
exploration::SelectionResult RunSelectCycles(benchmark::State& state) {
  const Fixture& f = GetFixture();
  Selector selector;
  exploration::SelectionResult r;
  int i = 0;
  for (auto _ : state) {
    r = selector.Select(f.Map(i), f.Grid(i), f.Robot(i), f.beacons);
    ++i;
    benchmark::DoNotOptimize(r.goal);
  }
  state.counters["plans"] = r.plans_tried;
  state.counters["ok"] = r.ok() ? 1 : 0;
  return r;
}

void BM_EntropySelector_Select(benchmark::State& state) {
  const exploration::SelectionResult r = RunSelectCycles<exploration::EntropyGoalSelector>(state);
  state.counters["expansions"] = static_cast<double>(r.plan.expansions);
}
BENCHMARK(BM_EntropySelector_Select)->Unit(benchmark::kMicrosecond);

// The first cycle of a new selector (allocations included), prefilter off (0, the report's
// way: A* finds out what is unreachable, within max_plans_per_cycle = 8) and on (1).
void BM_EntropySelector_FirstCycle(benchmark::State& state) {
  const Fixture& f = GetFixture();
  exploration::EntropyGoalSelectorConfig config;
  config.search.reachability_prefilter = state.range(0) != 0;
  exploration::SelectionResult r;
  for (auto _ : state) {
    state.PauseTiming();
    exploration::EntropyGoalSelector selector(config);
    state.ResumeTiming();
    r = selector.Select(f.map, f.planning_grid, f.robot, f.beacons);
    benchmark::DoNotOptimize(r.goal);
  }
  state.counters["plans"] = r.plans_tried;
  state.counters["ok"] = r.ok() ? 1 : 0;
}
BENCHMARK(BM_EntropySelector_FirstCycle)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The A* call that checks the chosen goal, alone.
void BM_EntropySelector_GoalAStar(benchmark::State& state) {
  const Fixture& f = GetFixture();
  exploration::EntropyGoalSelector selector;
  const exploration::SelectionResult r =
      selector.Select(f.map, f.planning_grid, f.robot, f.beacons);
  if (!r.ok()) {
    state.SkipWithError("no goal");
    return;
  }
  planning::AStarPlanner planner;
  const Cell start = f.map.info().WorldToCell(f.robot);
  for (auto _ : state) {
    const planning::PlanResult plan = planner.Plan(f.planning_grid, start, r.goal_cell);
    benchmark::DoNotOptimize(plan.length_m);
  }
  state.counters["path_m"] = r.plan.length_m;
}
BENCHMARK(BM_EntropySelector_GoalAStar)->Unit(benchmark::kMicrosecond);

// A full entropy_gain selection cycle in steady state (default config), alternating maps.
void BM_EntropyGainSelector_Select(benchmark::State& state) {
  const exploration::SelectionResult r = RunSelectCycles<exploration::EntropyGainSelector>(state);
  state.counters["candidates"] = r.candidates;
}
BENCHMARK(BM_EntropyGainSelector_Select)->Unit(benchmark::kMicrosecond);

// The fixture's planning grid without (0) and with (1) an extra cost of 0.5 m per unknown cell.
const planning::PlanningGrid& PathLengthGrid(int with_extra) {
  static const planning::PlanningGrid with_penalty = [] {
    planning::InflationConfig inflation;
    inflation.unknown_penalty = 0.5;
    return exploration::PlanningGridFromMap(GetFixture().map, inflation);
  }();
  return with_extra ? with_penalty : GetFixture().planning_grid;
}

// The textbook Dijkstra (AStarReference::PathLengths, what EntropyGainSelector used before
// AStarPlanner::PathLengths) is the baseline of BM_PlanningGrid_PathLengths (same grid, start
// and results).
void TextbookPathLengths(const planning::PlanningGrid& grid, const Cell& start,
                         std::vector<double>* length) {
  planning::AStarReference().PathLengths(grid, start, length);
}

void PathLengthCounters(benchmark::State& state, const std::vector<double>& length) {
  int reached = 0;
  for (double d : length) reached += std::isfinite(d) ? 1 : 0;
  state.counters["reached"] = reached;
}

// Path lengths from the robot to every cell of the 400 x 400 planning grid, without (0) and
// with (1) extra costs: AStarPlanner::PathLengths (radix heap, padded grid; the planner is
// reused as in the selector, so its grid copy is warm) ...
void BM_PlanningGrid_PathLengths(benchmark::State& state) {
  const planning::PlanningGrid& grid = PathLengthGrid(static_cast<int>(state.range(0)));
  const Cell start = grid.info.WorldToCell(GetFixture().robot);
  planning::AStarPlanner planner;
  std::vector<double> length;
  for (auto _ : state) {
    planner.PathLengths(grid, start, &length);
    benchmark::DoNotOptimize(length.data());
  }
  PathLengthCounters(state, length);
  std::vector<double> expected;
  TextbookPathLengths(grid, start, &expected);
  if (length != expected) state.SkipWithError("differs from the textbook Dijkstra");
}
BENCHMARK(BM_PlanningGrid_PathLengths)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// ... and the textbook Dijkstra baseline on the same grids.
void BM_PlanningGrid_PathLengths_TextbookBaseline(benchmark::State& state) {
  const planning::PlanningGrid& grid = PathLengthGrid(static_cast<int>(state.range(0)));
  const Cell start = grid.info.WorldToCell(GetFixture().robot);
  std::vector<double> length;
  for (auto _ : state) {
    TextbookPathLengths(grid, start, &length);
    benchmark::DoNotOptimize(length.data());
  }
  PathLengthCounters(state, length);
}
BENCHMARK(BM_PlanningGrid_PathLengths_TextbookBaseline)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);

void BM_ReachableCells(benchmark::State& state) {
  const Fixture& f = GetFixture();
  std::vector<std::uint8_t> reachable;
  const Cell start = f.map.info().WorldToCell(f.robot);
  for (auto _ : state) {
    planning::ReachableCells(f.planning_grid, start, &reachable);
    benchmark::DoNotOptimize(reachable.data());
  }
}
BENCHMARK(BM_ReachableCells)->Unit(benchmark::kMicrosecond);

// Building the inflated planning grid from the map (done once per selection cycle by
// ExplorationState, shared by the selectors).
void BM_PlanningGridFromMap(benchmark::State& state) {
  const Fixture& f = GetFixture();
  for (auto _ : state) {
    const planning::PlanningGrid g =
        exploration::PlanningGridFromMap(f.map, planning::InflationConfig());
    benchmark::DoNotOptimize(g.blocked.data());
  }
}
BENCHMARK(BM_PlanningGridFromMap)->Unit(benchmark::kMicrosecond);

// The previous inflation, kept here as the baseline of BM_PlanningGridFromMap on the same map:
// probability and known vectors from the log-odds, then every cell's exact Euclidean distance
// to the nearest obstacle by cv::distanceTransform, thresholded at the radius.
planning::PlanningGrid DistanceTransformPlanningGrid(const mapping::OccupancyGrid& map,
                                                     const planning::InflationConfig& config) {
  const GridInfo& info = map.info();
  const double t = config.occupied_threshold;
  const double logit = std::log(t / (1.0 - t));
  const std::vector<float>& log_odds = map.log_odds();
  std::vector<float> probability(log_odds.size());
  std::vector<std::uint8_t> known(log_odds.size());
  for (size_t i = 0; i < log_odds.size(); ++i) {
    probability[i] = double{log_odds[i]} > logit ? 1.0f : 0.0f;
    known[i] = log_odds[i] != 0.0f ? 1 : 0;
  }
  planning::PlanningGrid grid;
  grid.info = info;
  grid.blocked.assign(log_odds.size(), 0);
  cv::Mat free_mask(info.height, info.width, CV_8UC1);
  for (int y = 0; y < info.height; ++y) {
    std::uint8_t* row = free_mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < info.width; ++x) {
      row[x] = probability[static_cast<size_t>(y) * info.width + x] > t ? 0 : 1;
    }
  }
  cv::Mat distance;
  cv::distanceTransform(free_mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const double radius = (config.robot_radius_m + config.margin_m) / info.resolution_m + 1e-4;
  for (int y = 0; y < info.height; ++y) {
    const float* row = distance.ptr<float>(y);
    for (int x = 0; x < info.width; ++x) {
      if (row[x] <= radius) grid.blocked[static_cast<size_t>(y) * info.width + x] = 1;
    }
  }
  return grid;
}

void BM_PlanningGridFromMap_DistanceTransformBaseline(benchmark::State& state) {
  const Fixture& f = GetFixture();
  const planning::InflationConfig config;
  if (DistanceTransformPlanningGrid(f.map, config).blocked != f.planning_grid.blocked) {
    state.SkipWithError("the baseline's planning grid differs from PlanningGridFromMap's");
    return;
  }
  for (auto _ : state) {
    const planning::PlanningGrid g = DistanceTransformPlanningGrid(f.map, config);
    benchmark::DoNotOptimize(g.blocked.data());
  }
}
BENCHMARK(BM_PlanningGridFromMap_DistanceTransformBaseline)->Unit(benchmark::kMicrosecond);

// Exactly what the exploration nodelet pays per selection cycle: ExplorationState::Step with
// the default config (planning grid built from the map, reachable-frontier count, then the
// entropy selector's Select). Each iteration first reports the current goal unreachable so
// that the step runs a cycle (and blacklists that goal, as a real unreachable report does).
// The map alternates between `map` and `next_map`, as successive cycles see it.
void BM_ExplorationState_SelectionCycle(benchmark::State& state) {
  const Fixture& f = GetFixture();
  exploration::ExplorationState explorer(std::make_unique<exploration::EntropyGoalSelector>(),
                                         exploration::ExplorationConfig());
  double t = 0.0;
  int cycles = 0;
  int goals = 0;
  int i = 0;
  int floods = 0;
  for (auto _ : state) {
    explorer.ReportUnreachable();
    t += 10.0;  // past any retry period
    const int floods_before = explorer.selection_cache().floods();
    const exploration::ExplorationStep step = explorer.Step(t, f.Map(i), f.Robot(i), f.beacons);
    floods += explorer.selection_cache().floods() - floods_before;
    ++i;
    cycles += step.selection_ran ? 1 : 0;
    goals += step.goal_changed ? 1 : 0;
    benchmark::DoNotOptimize(step.goal);
  }
  if (cycles != state.iterations()) state.SkipWithError("a step ran no selection cycle");
  state.counters["goal_share"] = static_cast<double>(goals) / static_cast<double>(cycles);
  state.counters["floods_per_cycle"] = static_cast<double>(floods) / std::max(1, cycles);
}
BENCHMARK(BM_ExplorationState_SelectionCycle)->Unit(benchmark::kMicrosecond);

void BM_FrontierSelector_Mask(benchmark::State& state) {
  const Fixture& f = GetFixture();
  std::vector<std::uint8_t> mask;
  for (auto _ : state) {
    exploration::FrontierMask(f.map, &mask);
    benchmark::DoNotOptimize(mask.data());
  }
}
BENCHMARK(BM_FrontierSelector_Mask)->Unit(benchmark::kMicrosecond);

void BM_FrontierSelector_Select(benchmark::State& state) {
  const Fixture& f = GetFixture();
  exploration::FrontierSelectorConfig config;
  config.search.reachability_prefilter = state.range(0) != 0;
  exploration::SelectionResult r;
  size_t clusters = 0;
  for (auto _ : state) {
    state.PauseTiming();
    exploration::FrontierSelector selector(config);
    state.ResumeTiming();
    r = selector.Select(f.map, f.planning_grid, f.robot, f.beacons);
    clusters = selector.clusters().size();
    benchmark::DoNotOptimize(r.goal);
  }
  state.counters["clusters"] = static_cast<double>(clusters);
  state.counters["plans"] = r.plans_tried;
  state.counters["ok"] = r.ok() ? 1 : 0;
}
BENCHMARK(BM_FrontierSelector_Select)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A 100 m x 100 m building floor at 0.1 m (1000 x 1000 cells): 5 m x 5 m rooms whose walls
// (0.2 m) have a 1 m door in the middle of each side, observed for x < 62.5 m (mid-room) and
// unknown beyond: the frontier crosses 20 rooms. Unknown is free to the planner, so the
// robot's component spans the unknown part too.
struct BuildingFixture {
  mapping::OccupancyGrid map;
  planning::PlanningGrid planning_grid;
  Vec2 robot = Vec2(2.5, 2.5);

  BuildingFixture() : map(Info()) {
    const int n = 1000;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const bool wall_x = x % 50 < 2 && !(y % 50 >= 20 && y % 50 < 30);
        const bool wall_y = y % 50 < 2 && !(x % 50 >= 20 && x % 50 < 30);
        const bool border = x == 0 || y == 0 || x == n - 1 || y == n - 1;
        if (border || wall_x || wall_y) {
          map.SetLogOdds(Cell(x, y), 5.0f);
        } else if (x < 625) {
          map.SetLogOdds(Cell(x, y), -3.0f);
        }
      }
    }
    planning_grid = exploration::PlanningGridFromMap(map, planning::InflationConfig());
  }
  static GridInfo Info() {
    GridInfo info;
    info.width = 1000;
    info.height = 1000;
    info.resolution_m = 0.1;
    return info;
  }
};

const BuildingFixture& GetBuilding() {
  static const BuildingFixture fixture;
  return fixture;
}

// The truthful stop's count, once per selection cycle: a flood fill over the robot's whole
// component of the 1000 x 1000 floor and the frontier test on its runs that touch unknown.
void BM_TruthfulStop_ReachableFrontierCells_1000x1000(benchmark::State& state) {
  const BuildingFixture& f = GetBuilding();
  std::vector<std::uint8_t> reachable;
  const Cell start = f.map.info().WorldToCell(f.robot);
  int count = 0;
  for (auto _ : state) {
    count = exploration::CountReachableFrontierCells(f.map, f.planning_grid, start,
                                                     std::numeric_limits<int>::max(), &reachable);
    benchmark::DoNotOptimize(count);
  }
  long component = 0;
  for (std::uint8_t r : reachable) component += r;
  state.counters["frontier_cells"] = count;
  state.counters["component_share"] = static_cast<double>(component) / f.map.info().NumCells();
}
BENCHMARK(BM_TruthfulStop_ReachableFrontierCells_1000x1000)->Unit(benchmark::kMillisecond);

// The nearest-frontier fallback (min_cluster_size 1) on the same floor: frontier mask,
// clusters, the reachability fill and A* to the nearest cluster.
void BM_TruthfulStop_NearestFrontierFallback_1000x1000(benchmark::State& state) {
  const BuildingFixture& f = GetBuilding();
  exploration::SelectionResult r;
  for (auto _ : state) {
    state.PauseTiming();
    exploration::FrontierSelector selector(exploration::DefaultFallbackConfig());
    state.ResumeTiming();
    r = selector.Select(f.map, f.planning_grid, f.robot, {});
    benchmark::DoNotOptimize(r.goal);
  }
  state.counters["ok"] = r.ok() ? 1 : 0;
  state.counters["path_m"] = r.terms.distance_m;
}
BENCHMARK(BM_TruthfulStop_NearestFrontierFallback_1000x1000)->Unit(benchmark::kMillisecond);

// The exploration nodelet's whole selection cycle (ExplorationState::Step, default config: the
// planning grid, the reachable-frontier count, the entropy selector and, its window being empty
// so far from the frontier, the nearest-frontier fallback) on the 1000 x 1000 floor,
// alternating with a copy in which 2.5 m more of it (x in [62.5, 65) m, rows [y0, y1)) has been
// observed, with wall stubs in it, as successive cycles see the map grow. `floods_per_cycle`
// counts the fills of the robot's component (SelectionCache: shared by the count, the selector
// and the fallback; 1 here, as the planning grid changes between cycles).
void SelectionCycle1000(benchmark::State& state, int y0, int y1, const Vec2& robot) {
  const BuildingFixture& f = GetBuilding();
  mapping::OccupancyGrid next = f.map;
  for (int y = y0; y < y1; ++y) {
    for (int x = 625; x < 650; ++x) {
      if (next.LogOdds(Cell(x, y)) != 0.0f) continue;
      // Free, but for a 0.5 x 0.2 m obstacle in each room it crosses: the planning grid
      // changes too, so that every cycle floods the robot's component again.
      next.SetLogOdds(Cell(x, y), x >= 645 && y % 50 >= 24 && y % 50 < 26 ? 5.0f : -3.0f);
    }
  }
  exploration::ExplorationState explorer(std::make_unique<exploration::EntropyGoalSelector>(),
                                         exploration::ExplorationConfig());
  double t = 0.0;
  int cycles = 0;
  int i = 0;
  int floods = 0;
  for (auto _ : state) {
    explorer.ReportUnreachable();
    t += 10.0;
    const int floods_before = explorer.selection_cache().floods();
    const exploration::ExplorationStep step =
        explorer.Step(t, i % 2 == 0 ? f.map : next, robot, {});
    floods += explorer.selection_cache().floods() - floods_before;
    ++i;
    cycles += step.selection_ran ? 1 : 0;
    benchmark::DoNotOptimize(step.goal);
  }
  if (cycles != state.iterations()) state.SkipWithError("a step ran no selection cycle");
  state.counters["floods_per_cycle"] = static_cast<double>(floods) / std::max(1, cycles);
}

// The robot 60 m from the frontier, at (2.5, 2.5) m, and every row of the map changing between
// cycles (the strip runs the floor's whole height): the incremental layers and grids redo every
// row, the entropy selector's windows are empty, and the fallback plans 60 m or more.
void BM_ExplorationState_SelectionCycle_1000x1000(benchmark::State& state) {
  SelectionCycle1000(state, 1, 999, GetBuilding().robot);
}
BENCHMARK(BM_ExplorationState_SelectionCycle_1000x1000)->Unit(benchmark::kMillisecond);

// The same robot; a 20 m stretch of the frontier changes (rows [400, 600)): what a 10 m LiDAR
// adds over the few scans between two selection cycles.
void BM_ExplorationState_SelectionCycle_1000x1000_Patch(benchmark::State& state) {
  SelectionCycle1000(state, 400, 600, GetBuilding().robot);
}
BENCHMARK(BM_ExplorationState_SelectionCycle_1000x1000_Patch)->Unit(benchmark::kMillisecond);

// The cycle as exploration meets it: the robot 5 m from the frontier (the middle of the room at
// (57.5, 52.5) m) where the 20 m stretch changes; the entropy selector's own window has the
// goals.
void BM_ExplorationState_SelectionCycle_1000x1000_NearFrontier(benchmark::State& state) {
  SelectionCycle1000(state, 400, 600, Vec2(57.5, 52.5));
}
BENCHMARK(BM_ExplorationState_SelectionCycle_1000x1000_NearFrontier)
    ->Unit(benchmark::kMillisecond);

// The planner's work per map message on the 1000 x 1000 floor (Replanner::SetMap): without the
// narrow-passage fallback (0) and with it (1, narrow_margin_m 0.15 as config/inflation.yaml):
// the narrow grid, whose soft band is a second stamping, is built only when a plan needs it, so
// (1) pays only for keeping a copy of the map.
void BM_Replanner_SetMap_1000x1000(benchmark::State& state) {
  const BuildingFixture& f = GetBuilding();
  const std::vector<float>& log_odds = f.map.log_odds();
  std::vector<float> probability(log_odds.size());
  std::vector<std::uint8_t> known(log_odds.size());
  for (size_t i = 0; i < log_odds.size(); ++i) {
    probability[i] = 1.0f / (1.0f + std::exp(-log_odds[i]));
    known[i] = log_odds[i] != 0.0f ? 1 : 0;
  }
  planning::ReplannerConfig config;
  config.inflation.narrow_margin_m = state.range(0) == 1 ? 0.15 : -1.0;
  planning::Replanner replanner(config);
  for (auto _ : state) {
    replanner.SetMap(f.map.info(), probability, known);
    benchmark::DoNotOptimize(replanner.grid().blocked.data());
  }
}
BENCHMARK(BM_Replanner_SetMap_1000x1000)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The two grids themselves on the same floor: the usual one alone (0) and with the narrow grid
// (1), what the planner paid per map message before the narrow grid was built lazily.
void BM_PlannerGrids_1000x1000(benchmark::State& state) {
  const BuildingFixture& f = GetBuilding();
  const planning::InflationConfig usual;
  planning::InflationConfig narrow = usual;
  narrow.narrow_margin_m = 0.15;
  for (auto _ : state) {
    const planning::PlanningGrid g = exploration::PlanningGridFromMap(f.map, usual);
    benchmark::DoNotOptimize(g.blocked.data());
    if (state.range(0) == 1) {
      const planning::PlanningGrid n = exploration::PlanningGridFromMap(f.map, narrow.Narrow());
      benchmark::DoNotOptimize(n.soft.data());
    }
  }
}
BENCHMARK(BM_PlannerGrids_1000x1000)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
