// A* speed on Moving AI queries: AStarPlanner against the textbook std::priority_queue A*
// (AStarReference) in the same program, on the same fixed subset of queries (every 10th
// scenario of 8room_000 and random512-10-0). Both run unsmoothed, so they do the same search;
// expansions_per_s is a rate over CPU time. After the runs a table gives planner / reference.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/movingai.h"
#include "support/astar_reference.h"

namespace {

namespace planning = entropy_explorer::planning;

struct Queries {
  planning::PlanningGrid grid;
  std::vector<planning::MovingAiScenario> scenarios;
};

const Queries& Load(const std::string& map) {
  static std::map<std::string, Queries> cache;
  auto it = cache.find(map);
  if (it == cache.end()) {
    const std::string dir = std::string(EE_SOURCE_DIR) + "/../shared/data/movingai/";
    Queries q;
    q.grid = planning::LoadMovingAiMap(dir + map);
    const auto all = planning::LoadMovingAiScenarios(dir + map + ".scen");
    for (std::size_t i = 0; i < all.size(); i += 10) q.scenarios.push_back(all[i]);
    it = cache.emplace(map, std::move(q)).first;
  }
  return it->second;
}

template <typename Planner>
void Run(benchmark::State& state, Planner& planner, const std::string& map) {
  const Queries& q = Load(map);
  long expansions = 0;
  for (auto _ : state) {
    for (const planning::MovingAiScenario& s : q.scenarios) {
      const planning::PlanResult r = planner.Plan(q.grid, s.start, s.goal);
      if (!r.ok()) state.SkipWithError("a Moving AI query failed");
      expansions += r.expansions;
      benchmark::DoNotOptimize(r.raw_length_m);
    }
  }
  state.counters["expansions_per_s"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kIsRate);
  state.counters["queries"] = static_cast<double>(q.scenarios.size());
}

void BM_AStar_Planner_8room(benchmark::State& state) {
  planning::AStarConfig config;
  config.smooth = false;
  planning::AStarPlanner planner(config);
  Run(state, planner, "8room_000.map");
}
void BM_AStar_Reference_8room(benchmark::State& state) {
  planning::AStarReference planner;
  Run(state, planner, "8room_000.map");
}
void BM_AStar_Planner_Random512(benchmark::State& state) {
  planning::AStarConfig config;
  config.smooth = false;
  planning::AStarPlanner planner(config);
  Run(state, planner, "random512-10-0.map");
}
void BM_AStar_Reference_Random512(benchmark::State& state) {
  planning::AStarReference planner;
  Run(state, planner, "random512-10-0.map");
}
// The full query as the exploration stack runs it: search plus line-of-sight smoothing.
void BM_AStar_PlannerSmoothed_8room(benchmark::State& state) {
  planning::AStarPlanner planner;
  Run(state, planner, "8room_000.map");
}

BENCHMARK(BM_AStar_Planner_8room)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_AStar_Reference_8room)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_AStar_Planner_Random512)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_AStar_Reference_Random512)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_AStar_PlannerSmoothed_8room)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Console output plus a closing table of planner / reference expansion rates.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      // With --benchmark_repetitions the table uses the median (aggregates only, or the
      // median beside the single runs).
      const bool aggregate = run.run_type == Run::RT_Aggregate;
      if (aggregate && run.aggregate_name != "median") continue;
      const auto it = run.counters.find("expansions_per_s");
      if (it == run.counters.end()) continue;
      const std::string name = run.run_name.function_name;
      if (aggregate || rates_.count(name) == 0 || !medians_.count(name)) {
        rates_[name] = it->second.value;
        if (aggregate) medians_.insert(name);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n%-12s %16s %16s %8s\n", "map", "planner exp/s", "reference exp/s", "ratio");
    for (const char* map : {"8room", "Random512"}) {
      const double fast = Rate(std::string("BM_AStar_Planner_") + map);
      const double slow = Rate(std::string("BM_AStar_Reference_") + map);
      if (fast > 0.0 && slow > 0.0) {
        std::printf("%-12s %16.3e %16.3e %8.2f\n", map, fast, slow, fast / slow);
      }
    }
  }

 private:
  double Rate(const std::string& prefix) const {
    for (const auto& [name, rate] : rates_) {
      if (name.rfind(prefix, 0) == 0) return rate;
    }
    return 0.0;
  }
  std::map<std::string, double> rates_;
  std::set<std::string> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
