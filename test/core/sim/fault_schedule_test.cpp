#include "entropy_explorer/core/sim/fault_schedule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "entropy_explorer/core/sim/simulator.h"
#include "test_worlds.h"

namespace entropy_explorer::sim {
namespace {

Fault Window(FaultKind kind, double from_s, double to_s) {
  Fault f;
  f.kind = kind;
  f.from_s = from_s;
  f.to_s = to_s;
  return f;
}

Fault Kidnap(double at_s, const Vec2& to) {
  Fault f;
  f.kind = FaultKind::kKidnap;
  f.from_s = f.to_s = at_s;
  f.to = to;
  return f;
}

// A 6 x 6 m box with beacons all around the start (3, 3); every wall point is within the
// LiDAR's 5 m.
world::World BeaconBox() {
  world::World w = testing::BoxWorld(6.0, 6.0);
  for (const Vec2& b : {Vec2(1.5, 1.5), Vec2(4.5, 1.5), Vec2(4.5, 4.5), Vec2(1.5, 4.5)}) {
    w.beacons.push_back(b);
  }
  return w;
}

Simulator Make(std::vector<Fault> faults, std::uint64_t seed = 3) {
  SimulatorConfig c;
  c.seed = seed;
  return Simulator(BeaconBox(), c, FaultSchedule(std::move(faults)));
}

int CountInf(const std::vector<float>& r) {
  int n = 0;
  for (float v : r) n += std::isinf(v) && v > 0;
  return n;
}

TEST(FaultScheduleTest, WindowsAreHalfOpenInStepTime) {
  const Fault f = Window(FaultKind::kBeaconBlackout, 30.0, 60.0);
  EXPECT_FALSE(f.ActiveAt(299 * 0.1));
  EXPECT_TRUE(f.ActiveAt(300 * 0.1));
  EXPECT_TRUE(f.ActiveAt(599 * 0.1));
  EXPECT_FALSE(f.ActiveAt(600 * 0.1));  // 60.00000000000001
  EXPECT_FALSE(Kidnap(5.0, Vec2(1, 1)).ActiveAt(5.0));
  const FaultSchedule s({Window(FaultKind::kBeamNoise, 0, 1), f});
  EXPECT_EQ(s.ActiveAt(0.5), std::vector<std::size_t>{0});
  EXPECT_EQ(s.ActiveAt(45.0), std::vector<std::size_t>{1});
}

TEST(FaultScheduleTest, KidnapIsDueOnceAtTheStepReachingIt) {
  const FaultSchedule s({Kidnap(6.05, Vec2(1, 1)), Kidnap(0.0, Vec2(2, 2))});
  EXPECT_EQ(s.KidnapsBetween(-1.0, 0.0), std::vector<std::size_t>{1});
  EXPECT_TRUE(s.KidnapsBetween(5.9, 6.0).empty());
  EXPECT_EQ(s.KidnapsBetween(6.0, 6.1), std::vector<std::size_t>{0});
  EXPECT_TRUE(s.KidnapsBetween(6.1, 6.2).empty());
}

TEST(FaultScheduleTest, OverlappingFaultsCombine) {
  Fault d1 = Window(FaultKind::kLidarDropout, 0, 10);
  d1.fraction = 0.25;
  Fault d2 = Window(FaultKind::kLidarDropout, 5, 10);
  d2.fraction = 0.5;
  Fault n1 = Window(FaultKind::kBeamNoise, 0, 10);
  n1.std_m = 0.3;
  Fault n2 = Window(FaultKind::kBeamNoise, 5, 10);
  n2.std_m = 0.4;
  const FaultSchedule s({d1, d2, n1, n2});
  EXPECT_EQ(s.DropoutFraction(1.0), 0.25);
  EXPECT_EQ(s.DropoutFraction(6.0), 0.5);
  EXPECT_EQ(s.DropoutFraction(11.0), 0.0);
  EXPECT_DOUBLE_EQ(s.BeamNoiseStd(1.0), 0.3);
  EXPECT_DOUBLE_EQ(s.BeamNoiseStd(6.0), 0.5);
  EXPECT_EQ(s.BeamNoiseStd(11.0), 0.0);
}

TEST(FaultScheduleTest, OdometryIncrementIsScaleTimesUPlusOffset) {
  Fault b = Window(FaultKind::kOdometryBias, 1.0, 2.0);
  b.scale = Vec2(1.05, 0.97);
  b.offset_mps = Vec2(0.0, 0.02);
  const FaultSchedule s({b});
  const Vec2 u(1.0, -0.5);
  EXPECT_EQ(s.OdometryIncrement(0.5, u, 0.1), Vec2(u * 0.1));
  const Vec2 inc = s.OdometryIncrement(1.5, u, 0.1);
  EXPECT_NEAR(inc.x(), 1.05 * 1.0 * 0.1, 1e-15);
  EXPECT_NEAR(inc.y(), 0.97 * -0.5 * 0.1 + 0.02 * 0.1, 1e-15);
}

TEST(FaultScheduleTest, DropRaysLosesExactlyTheShare) {
  std::mt19937_64 rng(1);
  for (const double fraction : {0.001, 0.25, 0.5, 0.99, 1.0}) {
    std::vector<float> r(120, 2.0f);
    DropRays(fraction, rng, &r);
    EXPECT_EQ(CountInf(r), static_cast<int>(std::ceil(fraction * 120 - 1e-9))) << fraction;
    for (float v : r) EXPECT_TRUE(v == 2.0f || std::isinf(v));
  }
  // Different draws pick different rays.
  std::vector<float> a(120, 1.0f), b(120, 1.0f);
  DropRays(0.5, rng, &a);
  DropRays(0.5, rng, &b);
  EXPECT_NE(a, b);
}

TEST(FaultScheduleTest, AddBeamNoiseKeepsInfAndClampsLikeTheLidar) {
  LidarConfig lidar;
  std::mt19937_64 rng(4);
  NormalSampler normal;
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> r = {inf, -inf, 0.12f, 4.99f, 2.0f};
  AddBeamNoise(10.0, lidar, rng, normal, &r);
  EXPECT_EQ(r[0], inf);
  EXPECT_EQ(r[1], -inf);
  for (int i = 2; i < 5; ++i) {
    EXPECT_TRUE(r[i] == -inf || (r[i] >= lidar.min_range_m && r[i] <= lidar.max_range_m)) << r[i];
  }
}

TEST(SimulatorFaultsTest, KidnapMovesTheTruthButNotTheOdometry) {
  Simulator sim = Make({Kidnap(1.0, Vec2(5.0, 1.0))});
  for (int k = 0; k < 9; ++k) sim.Step(Vec2(0.1, 0.0));
  EXPECT_EQ(sim.kidnaps(), 0);
  EXPECT_LT((sim.true_position() - Vec2(3.0, 3.0)).norm(), 0.5);
  const Vec2 odom = sim.odom_position();
  const double path = sim.path_length_m();
  sim.Step(Vec2(0.1, 0.0));  // reaches t = 1.0
  EXPECT_EQ(sim.kidnaps(), 1);
  EXPECT_EQ(sim.true_position(), Vec2(5.0, 1.0));
  EXPECT_NEAR((sim.odom_position() - (odom + Vec2(0.01, 0.0))).norm(), 0.0, 1e-12);
  EXPECT_LT(sim.path_length_m() - path, 0.1);  // the teleport is not travelled
  EXPECT_EQ(sim.collisions(), 0);
  EXPECT_EQ(sim.active_faults(), std::vector<std::size_t>{0});
  sim.Step(Vec2::Zero());
  EXPECT_EQ(sim.kidnaps(), 1);
  EXPECT_TRUE(sim.active_faults().empty());
  EXPECT_LT((sim.true_position() - Vec2(5.0, 1.0)).norm(), 0.1);
  sim.Reset();
  EXPECT_EQ(sim.kidnaps(), 0);
  EXPECT_EQ(sim.true_position(), Vec2(3.0, 3.0));
}

TEST(SimulatorFaultsTest, KidnapAtZeroActsAtStepZero) {
  const Simulator sim = Make({Kidnap(0.0, Vec2(1.0, 5.0))});
  EXPECT_EQ(sim.true_position(), Vec2(1.0, 5.0));
  EXPECT_EQ(sim.odom_position(), Vec2(3.0, 3.0));
  EXPECT_EQ(sim.kidnaps(), 1);
}

TEST(SimulatorFaultsTest, BlackoutEmptiesTheObservationsOnlyInItsWindow) {
  Simulator sim = Make({Window(FaultKind::kBeaconBlackout, 0.5, 1.0)});
  Simulator clean = Make({});
  std::vector<Vec2> seen, seen_clean;
  for (int k = 0; k < 15; ++k) {
    sim.ObserveBeacons(&seen);
    clean.ObserveBeacons(&seen_clean);
    ASSERT_EQ(seen_clean.size(), 4u);
    const bool dark = k >= 5 && k < 10;
    if (dark) {
      EXPECT_TRUE(seen.empty()) << k;
      EXPECT_EQ(sim.active_faults(), std::vector<std::size_t>{0});
    } else {
      // The camera stream advanced as without the blackout: the same noisy observations.
      EXPECT_EQ(seen, seen_clean) << k;
      EXPECT_TRUE(sim.active_faults().empty());
    }
    sim.Step(Vec2::Zero());
    clean.Step(Vec2::Zero());
  }
}

TEST(SimulatorFaultsTest, DropoutLosesTheFractionOfRays) {
  Fault d = Window(FaultKind::kLidarDropout, 0.0, 0.3);
  d.fraction = 0.25;
  Simulator sim = Make({d});
  Simulator clean = Make({});
  std::vector<float> r, r_clean;
  for (int k = 0; k < 5; ++k) {
    sim.Scan(&r);
    clean.Scan(&r_clean);
    ASSERT_EQ(CountInf(r_clean), 0);  // every ray hits a wall within 5 m
    if (k < 3) {
      EXPECT_EQ(CountInf(r), 30) << k;
      for (std::size_t i = 0; i < r.size(); ++i) {
        if (!std::isinf(r[i])) {
          EXPECT_EQ(r[i], r_clean[i]);
        }
      }
    } else {
      EXPECT_EQ(r, r_clean) << k;
    }
    sim.Step(Vec2::Zero());
    clean.Step(Vec2::Zero());
  }
  Fault all = Window(FaultKind::kLidarDropout, 0.0, 1.0);
  Simulator blind = Make({all});
  blind.Scan(&r);
  EXPECT_EQ(CountInf(r), 120);
}

TEST(SimulatorFaultsTest, OdometryBiasChangesOdometryNotTruth) {
  Fault b = Window(FaultKind::kOdometryBias, 0.0, 1.0);
  b.scale = Vec2(2.0, 1.0);
  b.offset_mps = Vec2(0.0, 0.5);
  Simulator sim = Make({b});
  Simulator clean = Make({});
  for (int k = 0; k < 20; ++k) {
    sim.Step(Vec2(0.5, 0.0));
    clean.Step(Vec2(0.5, 0.0));
  }
  EXPECT_EQ(sim.true_position(), clean.true_position());
  // 10 biased steps of (2 * 0.5, 0.5) * 0.1, then 10 of (0.5, 0) * 0.1.
  EXPECT_NEAR((sim.odom_position() - Vec2(3.0 + 1.0 + 0.5, 3.0 + 0.5)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((clean.odom_position() - Vec2(4.0, 3.0)).norm(), 0.0, 1e-9);
}

TEST(SimulatorFaultsTest, BeamNoiseChangesTheRanges) {
  Fault n = Window(FaultKind::kBeamNoise, 0.0, 100.0);
  n.std_m = 0.2;
  Simulator sim = Make({n});
  Simulator clean = Make({});
  std::vector<float> r, r_clean;
  double sum_sq = 0.0;
  int count = 0;
  for (int k = 0; k < 20; ++k) {
    sim.Scan(&r);
    clean.Scan(&r_clean);
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (!std::isfinite(r[i]) || r_clean[i] <= 0.5f || r_clean[i] >= 4.5f) continue;
      const double d = static_cast<double>(r[i]) - r_clean[i];
      sum_sq += d * d;
      ++count;
    }
  }
  ASSERT_GT(count, 1000);
  // The extra noise alone (the lidar noise is the same draw in both): std 0.2 m; the sample
  // std of > 1000 draws lies within 10 % of it (about 4.5 standard errors).
  EXPECT_NEAR(std::sqrt(sum_sq / count), 0.2, 0.02);
}

TEST(SimulatorFaultsTest, SameSeedSameRunAndNoFaultsChangesNothing) {
  Fault d = Window(FaultKind::kLidarDropout, 0.0, 2.0);
  d.fraction = 0.5;
  Fault n = Window(FaultKind::kBeamNoise, 1.0, 3.0);
  n.std_m = 0.1;
  auto run = [&](std::vector<Fault> faults, std::uint64_t seed) {
    Simulator sim = Make(std::move(faults), seed);
    std::vector<float> all, r;
    for (int k = 0; k < 30; ++k) {
      sim.Scan(&r);
      all.insert(all.end(), r.begin(), r.end());
      sim.Step(Vec2(0.3, 0.2));
    }
    return all;
  };
  EXPECT_EQ(run({d, n}, 3), run({d, n}, 3));
  EXPECT_NE(run({d, n}, 3), run({d, n}, 4));
  EXPECT_NE(run({d, n}, 3), run({}, 3));
  // A window that never comes leaves the run as without faults.
  Fault later = n;
  later.from_s = 100.0;
  later.to_s = 200.0;
  EXPECT_EQ(run({later}, 3), run({}, 3));
}

TEST(SimulatorFaultsTest, InvalidScheduleIsRefused) {
  Fault d = Window(FaultKind::kLidarDropout, 0.0, 2.0);
  d.fraction = 2.0;
  try {
    Make({Kidnap(1.0, Vec2(0.05, 3.0)), d});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("faults[0].to"), std::string::npos) << what;
    EXPECT_NE(what.find("faults[1].fraction"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace entropy_explorer::sim
