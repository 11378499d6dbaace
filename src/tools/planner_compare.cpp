// Compares A* and RRT on a built map (the report's appendix): loads a map_server map (e.g. the
// one `save_map:=PREFIX` writes), builds the planning grid the planner nodelet builds (default
// inflation of config/planner.yaml: unknown cells are free), samples random start/goal pairs
// of observed free cells that are reachable from each other, plans each with both planners and
// prints one CSV row per query and planner:
//   rosrun entropy_explorer planner_compare MAP.yaml [--queries N] [--seed S] [--min-distance M]
// Exit status: 0 done, 2 bad arguments, 3 map unreadable, 4 no query could be sampled.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "entropy_explorer/core/mapping/map_loader.h"
#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/query_sampler.h"
#include "entropy_explorer/core/planning/rrt_planner.h"

namespace {

namespace planning = entropy_explorer::planning;
namespace mapping = entropy_explorer::mapping;

int Usage(const char* message) {
  std::fprintf(stderr,
               "planner_compare: %s\n"
               "usage: planner_compare MAP.yaml [--queries N] [--seed S] [--min-distance M]\n"
               "  MAP.yaml        a map_server map (PGM + YAML)\n"
               "  --queries N     start/goal pairs to plan (default 50, N > 0)\n"
               "  --seed S        seed of the pairs and of RRT (default 0)\n"
               "  --min-distance M  metres between start and goal at least (default 1.0)\n"
               "Prints CSV: query,planner,status,time_ms,length_m,raw_length_m,expansions,"
               "start_x,start_y,goal_x,goal_y\n",
               message);
  return 2;
}

bool ParseLong(const char* text, long* value) {
  char* end = nullptr;
  *value = std::strtol(text, &end, 10);
  return end != text && *end == '\0';
}

bool ParseDouble(const char* text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text, &end);
  return end != text && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_path;
  planning::QuerySamplerConfig sampler;
  long seed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--help" || arg == "-h") {
      Usage("compares A* and RRT on a saved map");
      return 0;
    } else if (arg == "--queries") {
      long n = 0;
      if (!has_value || !ParseLong(argv[++i], &n) || n <= 0 || n > 1000000) {
        return Usage("--queries needs an integer in 1..1000000");
      }
      sampler.count = static_cast<int>(n);
    } else if (arg == "--seed") {
      if (!has_value || !ParseLong(argv[++i], &seed) || seed < 0) {
        return Usage("--seed needs an integer >= 0");
      }
    } else if (arg == "--min-distance") {
      if (!has_value || !ParseDouble(argv[++i], &sampler.min_distance_m) ||
          !sampler.Validate().empty()) {
        return Usage("--min-distance needs a finite number >= 0");
      }
    } else if (!arg.empty() && arg[0] == '-') {
      return Usage(("unknown option '" + arg + "'").c_str());
    } else if (map_path.empty()) {
      map_path = arg;
    } else {
      return Usage(("unexpected argument '" + arg + "'").c_str());
    }
  }
  if (map_path.empty()) return Usage("the map YAML is missing");

  const mapping::MapLoadResult loaded = mapping::LoadMapPgmYaml(map_path);
  if (!loaded.map) {
    std::fprintf(stderr, "planner_compare: %s\n", loaded.error.c_str());
    return 3;
  }
  const mapping::LoadedMap& map = *loaded.map;
  const planning::PlanningGrid grid = planning::BuildPlanningGrid(
      map.info, map.probability, map.known, planning::InflationConfig());
  std::vector<std::uint8_t> observed_free(map.known.size(), 0);
  for (size_t i = 0; i < map.known.size(); ++i) {
    observed_free[i] = map.known[i] != 0 && map.probability[i] < 0.5f ? 1 : 0;
  }
  const std::vector<planning::PlanningQuery> queries = planning::SampleReachableQueries(
      grid, observed_free, sampler, static_cast<std::uint64_t>(seed));
  if (queries.empty()) {
    std::fprintf(stderr, "planner_compare: %s: no reachable start/goal pair %g m apart found\n",
                 map_path.c_str(), sampler.min_distance_m);
    return 4;
  }
  if (static_cast<int>(queries.size()) < sampler.count) {
    std::fprintf(stderr, "planner_compare: only %zu of %d queries could be sampled\n",
                 queries.size(), sampler.count);
  }

  planning::AStarPlanner astar;
  planning::RrtConfig rrt_config;
  rrt_config.seed = static_cast<std::uint64_t>(seed);
  planning::RrtPlanner rrt(rrt_config);
  std::printf(
      "query,planner,status,time_ms,length_m,raw_length_m,expansions,start_x,start_y,"
      "goal_x,goal_y\n");
  for (size_t q = 0; q < queries.size(); ++q) {
    const auto& query = queries[q];
    const entropy_explorer::Vec2 s = grid.info.CellCenter(query.start);
    const entropy_explorer::Vec2 g = grid.info.CellCenter(query.goal);
    for (int which = 0; which < 2; ++which) {
      const auto t0 = std::chrono::steady_clock::now();
      const planning::PlanResult r = which == 0 ? astar.Plan(grid, query.start, query.goal)
                                                : rrt.Plan(grid, query.start, query.goal);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%zu,%s,%s,%.4f,%.4f,%.4f,%ld,%.3f,%.3f,%.3f,%.3f\n", q,
                  which == 0 ? "astar" : "rrt", planning::ToString(r.status), ms, r.length_m,
                  r.raw_length_m, r.expansions, s.x(), s.y(), g.x(), g.y());
    }
  }
  return 0;
}
