#include "entropy_explorer/core/sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "test_worlds.h"

namespace entropy_explorer::sim {
namespace {

using testing::BoxWorld;

SimulatorConfig NoiseFree() {
  SimulatorConfig c;
  c.control_noise_std_mps = 0.0;
  c.lidar.range_noise_std_m = 0.0;
  c.camera.noise_std_m = 0.0;
  return c;
}

world::World BeaconWorld() {
  world::World w = testing::RandomPolygonWorld(21, 80);
  std::mt19937_64 rng(99);
  w.start = testing::RandomFreePoint(w, rng, 0.3);
  for (int i = 0; i < 10; ++i) w.beacons.push_back(testing::RandomFreePoint(w, rng, 0.05));
  return w;
}

// A deterministic, wandering command sequence (no randomness involved).
Vec2 Command(int k) { return Vec2(std::cos(0.05 * k) + 0.3, std::sin(0.031 * k)); }

TEST(SimulatorTest, StartsAtTheWorldStart) {
  const world::World w = BoxWorld(10, 10);
  const Simulator sim(w, SimulatorConfig{});
  EXPECT_EQ(sim.step(), 0);
  EXPECT_EQ(sim.time_s(), 0.0);
  EXPECT_EQ(sim.true_position(), w.start);
  EXPECT_EQ(sim.odom_position(), w.start);
  EXPECT_EQ(sim.collisions(), 0);
  EXPECT_EQ(sim.path_length_m(), 0.0);
  EXPECT_EQ(sim.lidar().num_rays, 120);
  EXPECT_TRUE(sim.camera_covariance().isApprox(0.01 * Mat2::Identity()));
}

TEST(SimulatorTest, NoiseFreeMotionIsTheCommandIntegral) {
  Simulator sim(BoxWorld(20, 20), NoiseFree());
  for (int k = 0; k < 50; ++k) EXPECT_FALSE(sim.Step(Vec2(1.0, 0.5)).collided);
  EXPECT_EQ(sim.step(), 50);
  EXPECT_NEAR(sim.time_s(), 5.0, 1e-12);
  EXPECT_NEAR((sim.true_position() - Vec2(15.0, 12.5)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((sim.odom_position() - Vec2(15.0, 12.5)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(sim.path_length_m(), 5.0 * std::hypot(1.0, 0.5), 1e-9);
}

TEST(SimulatorTest, MotionNoiseHasTheConfiguredMeanAndStd) {
  SimulatorConfig c;
  const double sigma = c.control_noise_std_mps;
  // A 200 m box: the random walk (sd 0.01 m * sqrt(20000) ~ 1.4 m) never reaches a wall.
  Simulator sim(BoxWorld(200, 200), c);
  const int n = 20000;
  Vec2 sum = Vec2::Zero(), sum2 = Vec2::Zero();
  for (int k = 0; k < n; ++k) {
    const Vec2 before = sim.true_position();
    const Vec2 u(k % 2 == 0 ? 0.2 : -0.2, 0.0);
    ASSERT_FALSE(sim.Step(u).collided);
    const Vec2 w = (sim.true_position() - before) / c.dt_s - u;  // recovered noise
    sum += w;
    sum2 += w.cwiseProduct(w);
  }
  // Each component of w is N(0, sigma^2): sample mean sd sigma / sqrt(n), sample std sd
  // sigma / sqrt(2 n) for large n; 4 sd bounds. Recovering w from positions (~100 m) loses
  // ~1e-13 m / 0.1 s = 1e-12 m/s, negligible against sigma / sqrt(n) = 7e-4 m/s.
  for (int k = 0; k < 2; ++k) {
    const double mean = sum[k] / n;
    EXPECT_LT(std::abs(mean), 4.0 * sigma / std::sqrt(n));
    EXPECT_LT(std::abs(std::sqrt(sum2[k] / n - mean * mean) - sigma),
              4.0 * sigma / std::sqrt(2.0 * n));
  }
  // Odometry knows only the commands.
  EXPECT_NEAR(sim.odom_position().x(), 100.0, 1e-9);
  EXPECT_NEAR(sim.odom_position().y(), 100.0, 1e-12);
  EXPECT_EQ(sim.collisions(), 0);
}

TEST(SimulatorTest, DrivingIntoAWallStopsAtRadiusAndCountsCollisions) {
  SimulatorConfig c = NoiseFree();
  world::World w = BoxWorld(10, 10);
  w.start = Vec2(9.05, 5.0);
  Simulator sim(w, c);
  int collided = 0;
  for (int k = 0; k < 30; ++k) {
    collided += sim.Step(Vec2(1.0, 0.0)).collided;
    ASSERT_LE(sim.true_position().x(), 10.0 - c.robot_radius_m);
  }
  // 0.95 m - 0.1 m radius = 0.85 m of free travel: 8 free steps, the rest collide.
  EXPECT_EQ(collided, 22);
  EXPECT_EQ(sim.collisions(), 22);
  EXPECT_NEAR(sim.true_position().x(), 9.9 - 1e-6, 1e-9);
  EXPECT_NEAR(sim.path_length_m(), 0.85 - 1e-6, 1e-9);
  EXPECT_NEAR(sim.odom_position().x(), 12.05, 1e-9);  // odometry does not know about walls
  // Backing out works again immediately.
  EXPECT_FALSE(sim.Step(Vec2(-1.0, 0.0)).collided);
  EXPECT_NEAR(sim.true_position().x(), 9.8 - 1e-6, 1e-9);
}

TEST(SimulatorTest, NeverInsideAWallOverManyRandomSteps) {
  const world::World w = BeaconWorld();
  const std::vector<Segment> walls = w.WallSegments();
  SimulatorConfig c;
  c.control_noise_std_mps = 0.3;
  Simulator sim(w, c);
  std::mt19937_64 rng(17);
  double path = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double angle = 2.0 * M_PI * NormalSampler::Uniform(rng);
    const Vec2 before = sim.true_position();
    sim.Step(2.0 * Vec2(std::cos(angle), std::sin(angle)));
    path += (sim.true_position() - before).norm();
    const Vec2& p = sim.true_position();
    ASSERT_TRUE(w.IsFree(p)) << "step " << k;
    double clearance = 1e9;
    for (const Segment& s : walls)
      clearance = std::min(clearance, world::PointSegmentDistance(p, s));
    ASSERT_GT(clearance, c.robot_radius_m) << "step " << k;
  }
  EXPECT_GT(sim.collisions(), 0);  // the walk did meet walls
  EXPECT_NEAR(sim.path_length_m(), path, 1e-9);
}

struct Trace {
  std::vector<Vec2> positions;
  std::vector<Vec2> odometry;
  std::vector<std::vector<float>> scans;
  std::vector<std::vector<Vec2>> observations;
  int collisions = 0;
};

Trace RunScripted(Simulator* sim, int steps) {
  Trace t;
  std::vector<float> scan;
  std::vector<Vec2> obs;
  for (int k = 0; k < steps; ++k) {
    sim->Scan(&scan);
    sim->ObserveBeacons(&obs);
    t.scans.push_back(scan);
    t.observations.push_back(obs);
    sim->Step(Command(k));
    t.positions.push_back(sim->true_position());
    t.odometry.push_back(sim->odom_position());
  }
  t.collisions = sim->collisions();
  return t;
}

void ExpectIdentical(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t k = 0; k < a.positions.size(); ++k) {
    // Bit-identical: exact comparison, no tolerance.
    ASSERT_EQ(a.positions[k], b.positions[k]) << "step " << k;
    ASSERT_EQ(a.odometry[k], b.odometry[k]) << "step " << k;
    ASSERT_EQ(a.scans[k], b.scans[k]) << "step " << k;
    ASSERT_EQ(a.observations[k], b.observations[k]) << "step " << k;
  }
  EXPECT_EQ(a.collisions, b.collisions);
}

TEST(SimulatorTest, SameSeedGivesBitIdenticalRunsAndResetReproduces) {
  SimulatorConfig c;
  c.seed = 7;
  Simulator a(BeaconWorld(), c);
  Simulator b(BeaconWorld(), c);
  const Trace ta = RunScripted(&a, 1000);
  const Trace tb = RunScripted(&b, 1000);
  ExpectIdentical(ta, tb);
  size_t seen = 0;
  for (const auto& o : ta.observations) seen += o.size();
  EXPECT_GT(seen, 0u);
  a.Reset();
  EXPECT_EQ(a.step(), 0);
  EXPECT_EQ(a.collisions(), 0);
  EXPECT_EQ(a.path_length_m(), 0.0);
  EXPECT_EQ(a.true_position(), a.world().start);
  ExpectIdentical(RunScripted(&a, 1000), ta);
}

TEST(SimulatorTest, DifferentSeedsGiveDifferentRuns) {
  SimulatorConfig c;
  c.seed = 7;
  Simulator a(BeaconWorld(), c);
  c.seed = 8;
  Simulator b(BeaconWorld(), c);
  const Trace ta = RunScripted(&a, 100);
  const Trace tb = RunScripted(&b, 100);
  EXPECT_NE(ta.positions.back(), tb.positions.back());
  EXPECT_NE(ta.scans.front(), tb.scans.front());
  EXPECT_EQ(ta.odometry.back(), tb.odometry.back());  // odometry has no noise
}

TEST(SimulatorTest, SensingDoesNotChangeTheTrajectory) {
  SimulatorConfig c;
  c.seed = 3;
  Simulator a(BeaconWorld(), c);
  Simulator b(BeaconWorld(), c);
  std::vector<float> scan;
  std::vector<Vec2> obs;
  for (int k = 0; k < 300; ++k) {
    if (k % 3 == 0) a.Scan(&scan);
    if (k % 2 == 0) a.ObserveBeacons(&obs);
    a.Step(Command(k));
    b.Step(Command(k));
    ASSERT_EQ(a.true_position(), b.true_position()) << "step " << k;
  }
}

TEST(SimulatorTest, ScanMatchesTheNoiseFreeGeometry) {
  SimulatorConfig c = NoiseFree();
  world::World w = BoxWorld(6, 4);
  w.start = Vec2(2, 1);
  Simulator sim(w, c);
  std::vector<float> scan;
  sim.Scan(&scan);
  ASSERT_EQ(scan.size(), 120u);
  EXPECT_NEAR(scan[0], 2.0, 1e-6);   // -x
  EXPECT_NEAR(scan[30], 1.0, 1e-6);  // -y
  EXPECT_NEAR(scan[60], 4.0, 1e-6);  // +x
  EXPECT_NEAR(scan[90], 3.0, 1e-6);  // +y
}

TEST(SimulatorTest, RejectedCommandsMoveOnlyByNoise) {
  Simulator sim(BoxWorld(10, 10), NoiseFree());
  const Vec2 start = sim.true_position();
  EXPECT_TRUE(sim.Step(Vec2(NAN, 0.0)).command_rejected);
  EXPECT_TRUE(sim.Step(Vec2(10.0, 0.0)).command_rejected);  // > 5 m/s
  EXPECT_FALSE(sim.Step(Vec2(1.0, 0.0)).command_rejected);
  EXPECT_EQ(sim.step(), 3);
  EXPECT_NEAR(sim.true_position().x(), start.x() + 0.1, 1e-12);
  EXPECT_NEAR(sim.odom_position().x(), start.x() + 0.1, 1e-12);
}

TEST(SimulatorTest, EachInvalidFieldGivesOneMessage) {
  struct Case {
    const char* field;
    void (*mutate)(SimulatorConfig&);
  };
  const Case cases[] = {
      {"dt_s", [](SimulatorConfig& c) { c.dt_s = 0.0; }},
      {"dt_s", [](SimulatorConfig& c) { c.dt_s = -0.1; }},
      {"dt_s", [](SimulatorConfig& c) { c.dt_s = NAN; }},
      {"control_noise_std_mps", [](SimulatorConfig& c) { c.control_noise_std_mps = -0.1; }},
      {"robot_radius_m", [](SimulatorConfig& c) { c.robot_radius_m = -0.1; }},
      {"max_command_speed_mps", [](SimulatorConfig& c) { c.max_command_speed_mps = 0.0; }},
      {"lidar.num_rays", [](SimulatorConfig& c) { c.lidar.num_rays = 0; }},
      {"lidar.min_range_m", [](SimulatorConfig& c) { c.lidar.min_range_m = 6.0; }},
      {"lidar.range_noise_std_m", [](SimulatorConfig& c) { c.lidar.range_noise_std_m = -1.0; }},
      {"camera.range_m", [](SimulatorConfig& c) { c.camera.range_m = 0.0; }},
      {"camera.noise_std_m", [](SimulatorConfig& c) { c.camera.noise_std_m = -0.1; }},
  };
  EXPECT_TRUE(SimulatorConfig{}.Validate().empty());
  for (const Case& k : cases) {
    SimulatorConfig c;
    k.mutate(c);
    const ValidationErrors errors = c.Validate();
    ASSERT_EQ(errors.size(), 1u) << k.field;
    EXPECT_EQ(errors[0].rfind(k.field, 0), 0u) << errors[0];  // message starts with the field
    try {
      Simulator sim(BoxWorld(10, 10), c);
      FAIL() << "expected std::invalid_argument for " << k.field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(k.field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace entropy_explorer::sim
