#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

// Mean error of a LiDAR-only Slam driving the hall's loop with `lidar`.
double SlamMeanError(const LikelihoodFieldConfig& lidar, std::uint64_t seed, double* max_error) {
  sim::SimulatorConfig sc;
  sc.seed = seed;
  sim::Simulator simulator(Hall(), sc);
  SlamConfig config;
  config.sensors = Sensors::kLidar;
  config.lidar = lidar;
  config.pf.seed = seed;
  config.mapper.seed = seed;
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
    const Vec2 odom = simulator.odom_position();
    const Vec2 displacement = odom - last_odom;
    last_odom = odom;
    simulator.Scan(&ranges);
    const mapping::ScanView scan = LidarView(ranges, simulator.lidar());
    slam.Step(displacement, {}, simulator.camera_covariance(), &scan);
    const double e = (slam.Mean() - simulator.true_position()).norm();
    sum += e;
    ++n;
    *max_error = std::max(*max_error, e);
  }
  return sum / n;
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

}  // namespace
}  // namespace entropy_explorer::localization
