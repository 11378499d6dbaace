// slam_eval: headless multi-seed evaluation of the localization (SPEC section 6 "Metrics").
// Runs the same core code as the lockstep ring of slam_round_trip.test (sim::Simulator ->
// localization::Localizer -> control::PdController on a fixed route, the command of step k
// computed from the estimate at step k), for every world x mapper x seed, and prints the
// report's table layout: overall / first 20 steps / after 20 steps, mean and std over the
// steps of a run, averaged over the seeds (and RMSE for the localization errors).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "entropy_explorer/core/control/pd_controller.h"
#include "entropy_explorer/core/localization/localizer.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "entropy_explorer/core/world/world_loader.h"

namespace {

using entropy_explorer::Mat2;
using entropy_explorer::Vec2;
namespace loc = entropy_explorer::localization;

constexpr int kSplitStep = 20;  // the report's "first 20 steps" / "after 20 steps"

void Usage(std::ostream& out) {
  out << "usage: slam_eval [--source-dir DIR] [--worlds a,b] [--mappers m1,m2] [--seeds N]\n"
         "                 [--first-seed S] [--max-steps K] [--steer estimate|truth]\n"
         "Runs config/worlds/<world>.yaml with config/routes/<world>.yaml (waypoints, loops) for\n"
         "seeds S..S+N-1 (default 1..10) and mappers (default kalman,particle,hybrid,fastslam),\n"
         "with the default simulator and localization parameters (config/simulator.yaml,\n"
         "config/localization.yaml), and prints per-world tables. The route follower steers by "
         "the\n"
         "SLAM estimate (as in slam_round_trip.test) or, with --steer truth, by the true "
         "position.\n";
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// Mean and population std of a sample; NaN when empty.
struct MeanStd {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
  double rmse = std::numeric_limits<double>::quiet_NaN();
};

MeanStd Stats(const std::vector<double>& v, std::size_t begin, std::size_t end) {
  MeanStd s;
  end = std::min(end, v.size());
  if (begin >= end) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    sum += v[i];
    sum_sq += v[i] * v[i];
  }
  const double n = static_cast<double>(end - begin);
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  double var = 0.0;
  for (std::size_t i = begin; i < end; ++i) var += (v[i] - s.mean) * (v[i] - s.mean);
  s.std = std::sqrt(var / n);
  return s;
}

// (1/m) sum_j min_i |mu_j - b_i|^2 over the m mapped beacons; NaN when none is mapped.
double BeaconMse(const loc::BeaconSet& mapped, const std::vector<Vec2>& truth) {
  if (mapped.empty() || truth.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (const loc::BeaconEstimate& b : mapped) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec2& t : truth) best = std::min(best, (b.position - t).squaredNorm());
    sum += best;
  }
  return sum / static_cast<double>(mapped.size());
}

struct Run {
  std::vector<double> slam_error, odom_error, beacon_mse;  // per step (MSE: steps with a map)
  int steps = 0, beacons = 0, missed = 0, spurious = 0, collisions = 0;
  double final_slam = 0.0, final_odom = 0.0, final_mse = 0.0;
};

Run RunOnce(const entropy_explorer::world::World& world, const std::vector<Vec2>& route,
            loc::BeaconMapperType mapper, std::uint64_t seed, int max_steps, bool steer_by_truth) {
  entropy_explorer::sim::SimulatorConfig sc;
  sc.seed = seed;
  entropy_explorer::sim::Simulator sim(world, sc);
  loc::LocalizerConfig lc;
  lc.slam.mapper.type = mapper;
  lc.slam.pf.seed = seed;
  lc.slam.mapper.seed = seed;
  loc::Localizer localizer(lc, world.start);
  entropy_explorer::control::PdController pd(entropy_explorer::control::PdControllerConfig{});
  pd.SetPath(route);

  Run run;
  std::vector<Vec2> obs;
  int done_steps = 0;
  const int hold_steps = 10;  // the route follower's done_hold_steps
  for (int k = 0; k < max_steps; ++k) {
    sim.ObserveBeacons(&obs);
    localizer.Step(sim.odom_position(), obs, sim.camera_covariance(), sim.true_position());
    const Vec2 estimate = localizer.Mean();
    run.slam_error.push_back((estimate - sim.true_position()).norm());
    run.odom_error.push_back((sim.odom_position() - sim.true_position()).norm());
    const loc::BeaconSet beacons = loc::ConfirmedBeacons(localizer.Beacons());
    const double mse = BeaconMse(beacons, world.beacons);
    if (std::isfinite(mse)) run.beacon_mse.push_back(mse);
    const Vec2 u =
        pd.Compute(steer_by_truth ? sim.true_position() : estimate, k == 0 ? 0.0 : sc.dt_s);
    if (pd.Done() && ++done_steps > hold_steps) break;
    sim.Step(u);
  }
  run.steps = static_cast<int>(run.slam_error.size());
  run.final_slam = run.slam_error.back();
  run.final_odom = run.odom_error.back();
  const loc::BeaconSet beacons = loc::ConfirmedBeacons(localizer.Beacons());
  run.final_mse = BeaconMse(beacons, world.beacons);
  run.beacons = static_cast<int>(beacons.size());
  run.collisions = sim.collisions();
  const double r = lc.slam.mapper.association_radius_m;
  for (const Vec2& t : world.beacons) {
    bool found = false;
    for (const auto& b : beacons) found = found || (b.position - t).norm() <= r;
    run.missed += found ? 0 : 1;
  }
  for (const auto& b : beacons) {
    bool near = false;
    for (const Vec2& t : world.beacons) near = near || (b.position - t).norm() <= r;
    run.spurious += near ? 0 : 1;
  }
  return run;
}

// Averages one statistic over the runs.
template <typename F>
double AverageOver(const std::vector<Run>& runs, F f) {
  double sum = 0.0;
  int n = 0;
  for (const Run& r : runs) {
    const double v = f(r);
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

struct Period {
  const char* name;
  std::size_t begin, end;
};
const Period kPeriods[] = {{"Overall", 0, std::numeric_limits<std::size_t>::max()},
                           {"First 20 steps", 0, kSplitStep},
                           {"After 20 steps", kSplitStep, std::numeric_limits<std::size_t>::max()}};

void PrintTables(const std::string& world, int seeds,
                 const std::map<std::string, std::vector<Run>>& runs,
                 const std::vector<std::string>& mappers) {
  std::printf("\n### %s (%d seeds)\n\n", world.c_str(), seeds);
  // Localization error: naive odometry (the same in every mapper's runs; taken from the first)
  // and the SLAM estimate per mapper.
  std::printf("Localization error |p - p_true| (m), per-step statistics averaged over seeds\n\n");
  std::printf("| Time period | Metric | Naive odometry |");
  for (const auto& m : mappers) std::printf(" SLAM %s |", m.c_str());
  std::printf("\n|---|---|---|");
  for (std::size_t i = 0; i < mappers.size(); ++i) std::printf("---|");
  std::printf("\n");
  const std::vector<Run>& odom_runs = runs.at(mappers.front());
  for (const Period& p : kPeriods) {
    for (const char* metric : {"Mean", "Std Dev", "RMSE"}) {
      auto pick = [&](const std::vector<double>& v) {
        const MeanStd s = Stats(v, p.begin, p.end);
        return metric[0] == 'M' ? s.mean : metric[0] == 'S' ? s.std : s.rmse;
      };
      std::printf("| %s | %s | %.4f |", p.name, metric,
                  AverageOver(odom_runs, [&](const Run& r) { return pick(r.odom_error); }));
      for (const auto& m : mappers) {
        std::printf(" %.4f |",
                    AverageOver(runs.at(m), [&](const Run& r) { return pick(r.slam_error); }));
      }
      std::printf("\n");
    }
  }
  auto max_of = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  auto worst = [](const std::vector<Run>& rs, auto f) {
    double w = 0.0;
    for (const Run& r : rs) w = std::max(w, f(r));
    return w;
  };
  std::printf("| Overall | Max (mean / worst seed) | %.4f / %.4f |",
              AverageOver(odom_runs, [&](const Run& r) { return max_of(r.odom_error); }),
              worst(odom_runs, [&](const Run& r) { return max_of(r.odom_error); }));
  for (const auto& m : mappers) {
    std::printf(" %.4f / %.4f |",
                AverageOver(runs.at(m), [&](const Run& r) { return max_of(r.slam_error); }),
                worst(runs.at(m), [&](const Run& r) { return max_of(r.slam_error); }));
  }
  auto best = [](const std::vector<Run>& rs, auto f) {
    double b = std::numeric_limits<double>::infinity();
    for (const Run& r : rs) b = std::min(b, f(r));
    return b;
  };
  std::printf("\n| Final step | Min over seeds | %.4f |",
              best(odom_runs, [](const Run& r) { return r.final_odom; }));
  for (const auto& m : mappers) {
    std::printf(" %.4f |", best(runs.at(m), [](const Run& r) { return r.final_slam; }));
  }
  std::printf("\n| Final step | Max over seeds | %.4f |",
              worst(odom_runs, [](const Run& r) { return r.final_odom; }));
  for (const auto& m : mappers) {
    std::printf(" %.4f |", worst(runs.at(m), [](const Run& r) { return r.final_slam; }));
  }
  std::printf("\n");
  std::printf("| Final step | Mean | %.4f |",
              AverageOver(odom_runs, [](const Run& r) { return r.final_odom; }));
  for (const auto& m : mappers) {
    std::printf(" %.4f |", AverageOver(runs.at(m), [](const Run& r) { return r.final_slam; }));
  }
  std::printf(
      "\n\nBeacon MSE (m^2), per-step statistics over the steps with a map, averaged "
      "over seeds\n\n| Time period | Metric |");
  for (const auto& m : mappers) std::printf(" %s |", m.c_str());
  std::printf("\n|---|---|");
  for (std::size_t i = 0; i < mappers.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (const Period& p : kPeriods) {
    for (const char* metric : {"MSE", "Std Dev"}) {
      std::printf("| %s | %s |", p.name, metric);
      for (const auto& m : mappers) {
        std::printf(" %.4f |", AverageOver(runs.at(m), [&](const Run& r) {
                      const MeanStd s = Stats(r.beacon_mse, p.begin, p.end);
                      return metric[0] == 'M' ? s.mean : s.std;
                    }));
      }
      std::printf("\n");
    }
  }
  std::printf("| Final map | MSE |");
  for (const auto& m : mappers) {
    std::printf(" %.4f |", AverageOver(runs.at(m), [](const Run& r) { return r.final_mse; }));
  }
  std::printf("\n| Final map | mapped / missed / spurious (mean) |");
  for (const auto& m : mappers) {
    const auto& rs = runs.at(m);
    std::printf(" %.1f / %.1f / %.1f |", AverageOver(rs, [](const Run& r) { return r.beacons; }),
                AverageOver(rs, [](const Run& r) { return r.missed; }),
                AverageOver(rs, [](const Run& r) { return r.spurious; }));
  }
  std::printf("\n\nRuns: %.0f steps on average, %.1f collisions on average.\n",
              AverageOver(odom_runs, [](const Run& r) { return r.steps; }),
              AverageOver(odom_runs, [](const Run& r) { return r.collisions; }));
}

}  // namespace

int main(int argc, char** argv) {
  std::string source_dir = ".";
  std::vector<std::string> worlds = {"round_trip", "beacon_field"};
  std::vector<std::string> mappers = {"kalman", "particle", "hybrid", "fastslam"};
  int seeds = 10;
  std::uint64_t first_seed = 1;
  int max_steps = 5000;
  bool steer_by_truth = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "slam_eval: " << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (arg == "-h" || arg == "--help") {
        Usage(std::cout);
        return 0;
      } else if (arg == "--source-dir") {
        source_dir = value();
      } else if (arg == "--worlds") {
        worlds = Split(value());
      } else if (arg == "--mappers") {
        mappers = Split(value());
      } else if (arg == "--seeds") {
        seeds = std::stoi(value());
      } else if (arg == "--first-seed") {
        first_seed = std::stoull(value());
      } else if (arg == "--steer") {
        const std::string v = value();
        if (v != "estimate" && v != "truth") throw std::invalid_argument(v);
        steer_by_truth = v == "truth";
      } else if (arg == "--max-steps") {
        max_steps = std::stoi(value());
      } else {
        std::cerr << "slam_eval: unknown option '" << arg << "'\n";
        Usage(std::cerr);
        return 2;
      }
    } catch (const std::exception&) {
      std::cerr << "slam_eval: bad value for " << arg << "\n";
      return 2;
    }
  }
  if (seeds < 1 || max_steps < 1 || worlds.empty() || mappers.empty()) {
    Usage(std::cerr);
    return 2;
  }
  for (const std::string& m : mappers) {
    if (!loc::ParseBeaconMapperType(m)) {
      std::cerr << "slam_eval: unknown mapper '" << m << "' (kalman, particle, hybrid, fastslam)\n";
      return 2;
    }
  }
  for (const std::string& name : worlds) {
    const std::string world_path = source_dir + "/config/worlds/" + name + ".yaml";
    const std::string route_path = source_dir + "/config/routes/" + name + ".yaml";
    const auto loaded = entropy_explorer::world::LoadWorldFile(world_path);
    if (!loaded.ok()) {
      for (const auto& e : loaded.errors) std::cerr << e << "\n";
      return 1;
    }
    std::vector<Vec2> route;
    try {
      const YAML::Node node = YAML::LoadFile(route_path);
      std::vector<Vec2> waypoints;
      for (const auto& w : node["waypoints"]) {
        waypoints.emplace_back(w[0].as<double>(), w[1].as<double>());
      }
      const int loops = node["loops"] ? node["loops"].as<int>() : 1;
      for (int l = 0; l < loops; ++l) route.insert(route.end(), waypoints.begin(), waypoints.end());
    } catch (const std::exception& e) {
      std::cerr << route_path << ": " << e.what() << "\n";
      return 1;
    }
    std::map<std::string, std::vector<Run>> runs;
    for (const std::string& m : mappers) {
      for (int s = 0; s < seeds; ++s) {
        runs[m].push_back(RunOnce(*loaded.world, route, *loc::ParseBeaconMapperType(m),
                                  first_seed + s, max_steps, steer_by_truth));
      }
    }
    PrintTables(name, seeds, runs, mappers);
  }
  return 0;
}
