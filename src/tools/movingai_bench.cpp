// Plans every scenario of a Moving AI benchmark and compares with the published optimum:
//   rosrun entropy_explorer movingai_bench MAP SCEN [--planner astar|rrt] [--limit N]
// Exit status: 0 when every plan succeeded and (A*) matched within relative 1e-5, 1 otherwise,
// 2 on bad arguments or files.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/movingai.h"
#include "entropy_explorer/core/planning/rrt_planner.h"

namespace {

namespace planning = entropy_explorer::planning;

constexpr double kTolerance = 1e-5;  // the scenario files' rounding (SOURCES.md)

int Usage(const char* message) {
  std::fprintf(stderr,
               "movingai_bench: %s\n"
               "usage: movingai_bench MAP SCEN [--planner astar|rrt] [--limit N]\n"
               "  MAP   a Moving AI .map file\n"
               "  SCEN  its .map.scen file\n"
               "  --planner  astar (default; compares the unsmoothed length) or rrt\n"
               "  --limit N  plan only the first N scenarios (N > 0)\n",
               message);
  return 2;
}

std::string Basename(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::string planner_name = "astar";
  long limit = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      Usage("plans Moving AI scenarios");
      return 0;
    } else if (arg == "--planner") {
      if (i + 1 >= argc) return Usage("--planner needs a value (astar or rrt)");
      planner_name = argv[++i];
      if (planner_name != "astar" && planner_name != "rrt") {
        return Usage(("unknown planner '" + planner_name + "' (use astar or rrt)").c_str());
      }
    } else if (arg == "--limit") {
      if (i + 1 >= argc) return Usage("--limit needs a positive integer");
      char* end = nullptr;
      limit = std::strtol(argv[++i], &end, 10);
      if (end == argv[i] || *end != '\0' || limit <= 0) {
        return Usage(("--limit '" + std::string(argv[i]) + "' is not a positive integer").c_str());
      }
    } else if (!arg.empty() && arg[0] == '-') {
      return Usage(("unknown option '" + arg + "'").c_str());
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) {
    return Usage(("expected MAP and SCEN, got " + std::to_string(positional.size()) +
                  " file arguments").c_str());
  }

  planning::PlanningGrid grid;
  std::vector<planning::MovingAiScenario> scenarios;
  try {
    grid = planning::LoadMovingAiMap(positional[0]);
    scenarios = planning::LoadMovingAiScenarios(positional[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "movingai_bench: %s\n", e.what());
    return 2;
  }
  if (scenarios.empty()) {
    std::fprintf(stderr, "movingai_bench: %s has no scenario rows\n", positional[1].c_str());
    return 2;
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const planning::MovingAiScenario& s = scenarios[i];
    if (s.map_width != grid.info.width || s.map_height != grid.info.height) {
      std::fprintf(stderr,
                   "movingai_bench: scenario row %zu is for a %d x %d map, %s is %d x %d\n",
                   i, s.map_width, s.map_height, positional[0].c_str(), grid.info.width,
                   grid.info.height);
      return 2;
    }
    if (Basename(s.map) != Basename(positional[0])) {
      std::fprintf(stderr, "movingai_bench: scenario row %zu is for map '%s', not '%s'\n", i,
                   s.map.c_str(), Basename(positional[0]).c_str());
      return 2;
    }
  }
  const std::size_t rows =
      limit > 0 ? std::min(scenarios.size(), static_cast<std::size_t>(limit)) : scenarios.size();

  planning::AStarConfig astar_config;
  astar_config.smooth = false;
  planning::AStarPlanner astar(astar_config);
  planning::RrtPlanner rrt{planning::RrtConfig()};
  const bool use_astar = planner_name == "astar";

  std::printf("%6s %6s %9s %9s %12s %12s %10s %s\n", "row", "bucket", "start", "goal",
              "computed", "optimal", "rel_error", "status");
  double max_error = 0.0;
  long expansions = 0;
  long failures = 0;
  double cpu_s = 0.0;
  for (std::size_t i = 0; i < rows; ++i) {
    const planning::MovingAiScenario& s = scenarios[i];
    const std::clock_t t0 = std::clock();
    const planning::PlanResult r =
        use_astar ? astar.Plan(grid, s.start, s.goal) : rrt.Plan(grid, s.start, s.goal);
    cpu_s += static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
    expansions += r.expansions;
    const double computed = use_astar ? r.raw_length_m : r.length_m;
    double error = std::nan("");
    if (r.ok()) {
      error = std::abs(computed - s.optimal_length) / std::max(1.0, s.optimal_length);
      max_error = std::max(max_error, error);
    } else {
      ++failures;
    }
    char start[32];
    char goal[32];
    std::snprintf(start, sizeof(start), "%d,%d", s.start.x(), s.start.y());
    std::snprintf(goal, sizeof(goal), "%d,%d", s.goal.x(), s.goal.y());
    std::printf("%6zu %6d %9s %9s %12.5f %12.5f %10.2e %s\n", i, s.bucket, start, goal,
                r.ok() ? computed : 0.0, s.optimal_length, error, planning::ToString(r.status));
  }
  const double rate = cpu_s > 0.0 ? expansions / cpu_s : 0.0;
  std::printf(
      "summary: planner=%s rows=%zu failures=%ld max_rel_error=%.3e expansions=%ld "
      "cpu_s=%.3f expansions_per_s=%.3e\n",
      planner_name.c_str(), rows, failures, max_error, expansions, cpu_s, rate);
  const bool ok = failures == 0 && (!use_astar || max_error <= kTolerance);
  return ok ? 0 : 1;
}
