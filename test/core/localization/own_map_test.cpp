#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "entropy_explorer/core/localization/likelihood_field.h"
#include "entropy_explorer/core/localization/slam.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "../sim/test_worlds.h"
#include "lidar_view.h"

namespace entropy_explorer::localization {
namespace {

using sim::testing::BoxWorld;
using testing::LidarView;
using sim::testing::Rect;

// A 24 x 12 m hall with two 14 m shelves: three long aisles, no beacons.
world::World Hall() {
  world::World w = BoxWorld(24.0, 12.0);
  w.start = Vec2(2.0, 2.0);
  w.obstacles.push_back(Rect(5.0, 4.0, 19.0, 4.6));  // a long shelf
  w.obstacles.push_back(Rect(5.0, 7.4, 19.0, 8.0));  // another
  return w;
}

// The configuration of a LiDAR-only Slam with the model `lidar`, seeded with `seed`.
SlamConfig LidarOnly(const LikelihoodFieldConfig& lidar, std::uint64_t seed) {
  SlamConfig config;
  config.sensors = Sensors::kLidar;
  config.lidar = lidar;
  config.pf.seed = seed;
  config.mapper.seed = seed;
  return config;
}

sim::Simulator SeededSimulator(world::World w, std::uint64_t seed) {
  sim::SimulatorConfig sc;
  sc.seed = seed;
  return sim::Simulator(std::move(w), sc);
}

// After simulator.Step: the odometry increment since *last_odom and this step's scan go to
// `slam` (no beacons).
void FeedStep(sim::Simulator& simulator, Vec2* last_odom, std::vector<float>* ranges,
              Slam* slam) {
  const Vec2 odom = simulator.odom_position();
  const Vec2 displacement = odom - *last_odom;
  *last_odom = odom;
  simulator.Scan(ranges);
  const mapping::ScanView scan = LidarView(*ranges, simulator.lidar());
  slam->Step(displacement, {}, simulator.camera_covariance(), &scan);
}

// Mean error of a Slam with `config` driving the hall's loop.
double SlamMeanError(const SlamConfig& config, std::uint64_t seed, double* max_error) {
  sim::Simulator simulator = SeededSimulator(Hall(), seed);
  Slam slam(config, simulator.true_position());
  const std::vector<Vec2> corners = {Vec2(22, 2), Vec2(22, 6), Vec2(2, 6), Vec2(2, 10),
                                     Vec2(22, 10), Vec2(22, 2), Vec2(2, 2)};
  std::vector<float> ranges;
  std::vector<Vec2> observations;
  Vec2 last_odom = simulator.odom_position();
  int target = 0;
  double sum = 0.0;
  int n = 0;
  *max_error = 0.0;
  for (int k = 0; k < 2000 && target < static_cast<int>(corners.size()); ++k) {
    const Vec2 to = corners[target] - simulator.true_position();
    if (to.norm() < 0.3) {
      ++target;
      continue;
    }
    simulator.Step(to.norm() > 1.0 ? Vec2(to.normalized()) : to);
    FeedStep(simulator, &last_odom, &ranges, &slam);
    const double e = (slam.Mean() - simulator.true_position()).norm();
    sum += e;
    ++n;
    *max_error = std::max(*max_error, e);
  }
  return sum / n;
}

// Mean error of a LiDAR-only Slam driving the hall's loop with `lidar`.
double SlamMeanError(const LikelihoodFieldConfig& lidar, std::uint64_t seed, double* max_error) {
  return SlamMeanError(LidarOnly(lidar, seed), seed, max_error);
}

// Without beacons the filter has only its own map to hold on to. On a hall with two long
// shelves, the model the filter uses (endpoint-count obstacles, unknown endpoints scored as if
// 0.1 m from an obstacle) keeps the estimate far closer than the log-odds model with unknown
// endpoints at 0.2 m, with which the estimate drifted along the aisles (0.31-0.47 m mean error).
TEST(OwnMapLikelihoodFieldTest, HoldsTheEstimateOnABeaconlessHallBetterThanTheLogOddsModel) {
  const LikelihoodFieldConfig log_odds;  // obstacle_hits 0, unknown_distance_m 0.2
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    double max_before = 0.0, max_now = 0.0;
    const double before = SlamMeanError(log_odds, seed, &max_before);
    const double now = SlamMeanError(OwnMapLikelihoodField(), seed, &max_now);
    EXPECT_LT(now, 0.7 * before) << "seed " << seed;
    EXPECT_LT(now, 0.25) << "seed " << seed;
    EXPECT_LT(max_now, max_before) << "seed " << seed;
  }
}

// FastSLAM weighs its particles with the LiDAR as the particle filter does (it once weighed
// with its landmarks only, whatever `sensors` said): on the beaconless hall, with the LiDAR
// alone or with both sensors, it holds the estimate; with beacons alone it is dead reckoning.
TEST(OwnMapLikelihoodFieldTest, FastSlamWeighsWithTheLidarToo) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SlamConfig lidar = LidarOnly(OwnMapLikelihoodField(), seed);
    lidar.mapper.type = BeaconMapperType::kFastSlam;
    SlamConfig both = lidar;
    both.sensors = Sensors::kBoth;
    SlamConfig beacons = lidar;
    beacons.sensors = Sensors::kBeacons;
    double max_lidar = 0.0, max_both = 0.0, max_beacons = 0.0, max_pf = 0.0;
    const double e_lidar = SlamMeanError(lidar, seed, &max_lidar);
    const double e_both = SlamMeanError(both, seed, &max_both);
    const double e_beacons = SlamMeanError(beacons, seed, &max_beacons);
    const double e_pf = SlamMeanError(OwnMapLikelihoodField(), seed, &max_pf);
    // seeds 1-3: 0.071 / 0.112 / 0.038 m with the LiDAR (the particle filter's 0.072 / 0.110 /
    // 0.037 m), 0.194 / 0.162 / 0.147 m with beacons alone (dead reckoning here)
    EXPECT_LT(e_lidar, 0.75 * e_beacons) << "seed " << seed;
    EXPECT_LT(e_both, 0.75 * e_beacons) << "seed " << seed;
    EXPECT_LT(e_lidar, 1.25 * e_pf + 0.01) << "seed " << seed;
    EXPECT_LT(e_lidar, 0.25) << "seed " << seed;
    EXPECT_LT(max_lidar, max_beacons) << "seed " << seed;
  }
}

// One pass along a featureless 40 x 3 m corridor, from x = 1.5 to 38.5, LiDAR only: the walls
// hold y, nothing but odometry holds x. Returns the estimate's x error at the end of the pass
// and, in *odometry_error, the odometry's.
double CorridorLag(const LikelihoodFieldConfig& lidar, std::uint64_t seed,
                   double* odometry_error) {
  world::World w = BoxWorld(40.0, 3.0);
  w.start = Vec2(1.5, 1.5);
  sim::Simulator simulator = SeededSimulator(w, seed);
  Slam slam(LidarOnly(lidar, seed), simulator.true_position());
  std::vector<float> ranges;
  Vec2 last_odom = simulator.odom_position();
  while (simulator.true_position().x() < 38.5) {
    simulator.Step(Vec2(1.0, 1.5 - simulator.true_position().y()));
    FeedStep(simulator, &last_odom, &ranges, &slam);
  }
  *odometry_error = simulator.odom_position().x() - simulator.true_position().x();
  return slam.Mean().x() - simulator.true_position().x();
}

// At the edge of the map a particle lagging behind the robot puts its endpoints on wall cells
// drawn from several scans, one at the true pose on cells only begun: scoring those beams
// drags the estimate back. Measured in this setting: scoring every beam, the estimate fell
// 0.45-0.69 m behind (odometry: 0.06-0.11 m); without the beams near the frontier, 0.35-0.57 m.
// The lag left comes from wall cells with one endpoint, which the frontier test does not see
// (README, "Localization that holds").
TEST(OwnMapLikelihoodFieldTest, BeamsAtTheMapsFrontierDragTheEstimateBehindTheRobotLess) {
  LikelihoodFieldConfig all_beams = OwnMapLikelihoodField();
  all_beams.frontier_radius_m = 0.0;
  double sum_before = 0.0, sum_now = 0.0;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    double odometry = 0.0;
    const double before = CorridorLag(all_beams, seed, &odometry);
    const double now = CorridorLag(OwnMapLikelihoodField(), seed, &odometry);
    EXPECT_LT(before, 0.0) << "seed " << seed << ": the estimate lags";
    EXPECT_LT(std::abs(now), 0.9 * std::abs(before)) << "seed " << seed;
    sum_before += std::abs(before);
    sum_now += std::abs(now);
  }
  EXPECT_LT(sum_now, 0.85 * sum_before);
}

}  // namespace
}  // namespace entropy_explorer::localization
