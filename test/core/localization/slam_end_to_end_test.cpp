#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "entropy_explorer/core/localization/slam.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::localization {
namespace {

constexpr double kDt = 0.1;
constexpr double kControlNoise = 0.2;  // m/s, so sigma_step = 0.02 m
constexpr int kStepsPerLap = 400;      // 10 m square at 1 m/s
constexpr int kLaps = 6;

/// Open 30 x 30 m world; the robot drives a 10 m square loop from (10, 10) with beacons
/// 1 m outside its sides, 2.5 m apart; the camera sees 4 m, so beacons enter and leave view and
/// the map must be built as the robot goes.
world::World LoopWorld() {
  world::World w;
  w.name = "slam_loop";
  w.boundary_min = Vec2(0.0, 0.0);
  w.boundary_max = Vec2(30.0, 30.0);
  w.start = Vec2(10.0, 10.0);
  for (int i = 0; i <= 4; ++i) {
    const double t = 10.0 + 2.5 * i;
    w.beacons.push_back(Vec2(t, 9.0));
    w.beacons.push_back(Vec2(t, 21.0));
    if (i > 0 && i < 4) {
      w.beacons.push_back(Vec2(9.0, t));
      w.beacons.push_back(Vec2(21.0, t));
    }
  }
  return w;
}

Vec2 Command(int step) {
  switch ((step % kStepsPerLap) / 100) {
    case 0:
      return Vec2(1.0, 0.0);
    case 1:
      return Vec2(0.0, 1.0);
    case 2:
      return Vec2(-1.0, 0.0);
    default:
      return Vec2(0.0, -1.0);
  }
}

struct RunErrors {
  double slam_last_lap_mean = 0.0;
  double slam_max = 0.0;
  double odom_final = 0.0;
  int beacons = 0;
};

RunErrors RunLoop(BeaconMapperType type, std::uint64_t seed) {
  sim::SimulatorConfig sc;
  sc.dt_s = kDt;
  sc.control_noise_std_mps = kControlNoise;
  sc.camera.range_m = 4.0;
  sc.seed = seed;
  sim::Simulator sim(LoopWorld(), sc);
  SlamConfig c;
  c.mapper.type = type;
  c.pf.process_noise_std_m = kControlNoise * kDt;
  c.pf.seed = seed;
  c.mapper.seed = seed;
  Slam slam(c, sim.world().start);
  RunErrors out;
  std::vector<Vec2> obs;
  for (int k = 0; k < kLaps * kStepsPerLap; ++k) {
    const Vec2 odom_before = sim.odom_position();
    sim.Step(Command(k));
    sim.ObserveBeacons(&obs);
    EXPECT_EQ(slam.Step(sim.odom_position() - odom_before, obs, sim.camera_covariance()),
              StepStatus::kOk);
    const double e = (slam.Mean() - sim.true_position()).norm();
    out.slam_max = std::max(out.slam_max, e);
    if (k >= (kLaps - 1) * kStepsPerLap) out.slam_last_lap_mean += e / kStepsPerLap;
  }
  EXPECT_EQ(sim.collisions(), 0);
  out.odom_final = (sim.odom_position() - sim.true_position()).norm();
  out.beacons = static_cast<int>(slam.Beacons().size());
  return out;
}

class SlamEndToEndTest : public ::testing::TestWithParam<BeaconMapperType> {};

TEST_P(SlamEndToEndTest, ErrorStaysBoundedAndEndsWellBelowOdometry) {
  // Bounds from the noise: naive odometry is a random walk with sigma_step = 0.02 m per axis,
  // so after 6 laps (2400 steps) its error is Rayleigh with sigma = 0.02 sqrt(2400) = 0.98 m,
  // mean 1.23 m. SLAM maps every beacon within the first lap, whose dead-reckoning error is
  // Rayleigh with sigma = 0.02 sqrt(400) = 0.4 m (mean 0.5 m, 99.9 % quantile 3.7 sigma = 1.5 m);
  // afterwards re-observing the map ties the estimate to it, so its error must not grow with
  // the laps: the last-lap mean, averaged over seeds, stays below the one-lap mean 0.5 m, the
  // worst error of any run below the one-lap 99.9 % quantile 1.5 m, and the seed-averaged
  // final-lap error below half the seed-averaged odometry error.
  const std::vector<std::uint64_t> seeds = {1, 2, 3, 4};
  double slam_sum = 0.0, odom_sum = 0.0;
  for (std::uint64_t seed : seeds) {
    const RunErrors e = RunLoop(GetParam(), seed);
    EXPECT_LT(e.slam_max, 1.5) << "seed " << seed;
    // Every one of the 16 true beacons is mapped; an occasional spurious one from an outlier
    // look is tolerated, a duplicate per revisit (dozens) is not.
    EXPECT_GE(e.beacons, 16) << "seed " << seed;
    EXPECT_LE(e.beacons, 18) << "seed " << seed;
    slam_sum += e.slam_last_lap_mean;
    odom_sum += e.odom_final;
    std::printf(
        "[ %s seed %d ] slam last-lap mean %.3f m, max %.3f m; odometry final %.3f m; "
        "%d beacons\n",
        ToString(GetParam()), static_cast<int>(seed), e.slam_last_lap_mean, e.slam_max,
        e.odom_final, e.beacons);
  }
  const double slam_mean = slam_sum / seeds.size();
  const double odom_mean = odom_sum / seeds.size();
  EXPECT_LT(slam_mean, 0.5);
  EXPECT_LT(slam_mean, 0.5 * odom_mean);
}

INSTANTIATE_TEST_SUITE_P(AllMappers, SlamEndToEndTest,
                         ::testing::Values(BeaconMapperType::kKalman, BeaconMapperType::kParticle,
                                           BeaconMapperType::kHybrid, BeaconMapperType::kFastSlam),
                         [](const ::testing::TestParamInfo<BeaconMapperType>& p) {
                           return std::string(ToString(p.param));
                         });

}  // namespace
}  // namespace entropy_explorer::localization
