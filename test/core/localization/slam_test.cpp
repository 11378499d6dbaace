#include "entropy_explorer/core/localization/slam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/random.h"

namespace entropy_explorer::localization {
namespace {

const std::vector<BeaconMapperType> kMapperTypes = {
    BeaconMapperType::kKalman, BeaconMapperType::kParticle, BeaconMapperType::kHybrid,
    BeaconMapperType::kFastSlam};

std::string ConstructionError(const SlamConfig& config) {
  try {
    Slam slam(config, Vec2::Zero());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SlamConfigTest, EachInvalidFieldGivesAClearMessage) {
  SlamConfig c;
  c.pf.num_particles = 0;
  EXPECT_NE(ConstructionError(c).find("particle_filter.num_particles = 0: must be >= 1"),
            std::string::npos);
  c = SlamConfig{};
  c.pf.process_noise_std_m = -0.5;
  EXPECT_NE(ConstructionError(c).find("particle_filter.process_noise_std_m = -0.5: must be "
                                      "finite and >= 0"),
            std::string::npos);
  c = SlamConfig{};
  c.pf.association_radius_m = 0.0;
  EXPECT_NE(ConstructionError(c).find("particle_filter.association_radius_m = 0: must be finite "
                                      "and > 0"),
            std::string::npos);
  c = SlamConfig{};
  c.mapper.association_radius_m = -1.0;
  EXPECT_NE(ConstructionError(c).find("beacon_mapper.association_radius_m = -1"),
            std::string::npos);
}

TEST(SlamConfigTest, AllProblemsAreListedTogether) {
  SlamConfig c;
  c.pf.num_particles = -3;
  c.pf.init_std_m = -1.0;
  c.mapper.reservoir_size = 0;
  EXPECT_EQ(c.Validate().size(), 3u);
  const std::string message = ConstructionError(c);
  EXPECT_NE(message.find("num_particles"), std::string::npos);
  EXPECT_NE(message.find("init_std_m"), std::string::npos);
  EXPECT_NE(message.find("beacon_mapper.reservoir_size"), std::string::npos);
  for (BeaconMapperType type : kMapperTypes) {
    SlamConfig ok;
    ok.mapper.type = type;
    EXPECT_TRUE(ok.Validate().empty()) << ToString(type);
  }
}

TEST(SlamTest, NonFiniteOrInvalidInputIsRefusedWithoutChangingState) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Mat2 r = 0.01 * Mat2::Identity();
  Mat2 asymmetric = r;
  asymmetric(0, 1) = 0.005;
  Mat2 indefinite;
  indefinite << 0.01, 0.02, 0.02, 0.01;
  for (BeaconMapperType type : kMapperTypes) {
    SlamConfig c;
    c.mapper.type = type;
    c.pf.num_particles = 200;
    Slam slam(c, Vec2(1.0, 1.0));
    ASSERT_EQ(slam.Step(Vec2(0.1, 0.0), {Vec2(2.0, 0.0)}, r), StepStatus::kOk);
    const std::vector<Vec2> particles = slam.Particles();
    const BeaconSet beacons = slam.Beacons();
    EXPECT_EQ(slam.Step(Vec2(nan, 0.0), {}, r), StepStatus::kNonFiniteOdometry);
    EXPECT_EQ(slam.Step(Vec2(0.0, inf), {}, r), StepStatus::kNonFiniteOdometry);
    EXPECT_EQ(slam.Step(Vec2(0.1, 0.0), {Vec2(2.0, 0.0), Vec2(inf, 0.0)}, r),
              StepStatus::kNonFiniteObservation);
    EXPECT_EQ(slam.Step(Vec2(0.1, 0.0), {Vec2(nan, nan)}, r), StepStatus::kNonFiniteObservation);
    EXPECT_EQ(slam.Step(Vec2(0.1, 0.0), {Vec2(2.0, 0.0)}, Mat2::Constant(nan)),
              StepStatus::kInvalidCameraCovariance);
    EXPECT_EQ(slam.Step(Vec2(0.1, 0.0), {Vec2(2.0, 0.0)}, asymmetric),
              StepStatus::kInvalidCameraCovariance);
    EXPECT_EQ(slam.Step(Vec2(0.1, 0.0), {Vec2(2.0, 0.0)}, indefinite),
              StepStatus::kInvalidCameraCovariance);
    EXPECT_EQ(slam.Step(Vec2(0.1, 0.0), {Vec2(2.0, 0.0)}, Mat2::Zero()),
              StepStatus::kInvalidCameraCovariance);
    EXPECT_EQ(slam.Particles(), particles) << ToString(type);
    ASSERT_EQ(slam.Beacons().size(), beacons.size());
    EXPECT_EQ(slam.Beacons()[0].position, beacons[0].position);
    EXPECT_EQ(slam.stats().steps, 1);
    EXPECT_EQ(slam.stats().rejected_steps, 8);
  }
  EXPECT_STREQ(ToString(StepStatus::kNonFiniteObservation), "non-finite beacon observation");
}

TEST(SlamTest, WithNothingInViewTheCovarianceGrowsAsARandomWalk) {
  for (BeaconMapperType type : kMapperTypes) {
    SlamConfig c;
    c.mapper.type = type;
    c.pf.num_particles = 1000;
    c.pf.init_std_m = 0.05;
    c.pf.process_noise_std_m = 0.01;
    Slam slam(c, Vec2::Zero());
    for (int k = 0; k < 100; ++k)
      ASSERT_EQ(slam.Step(Vec2(0.05, 0.0), {}, 0.01 * Mat2::Identity()), StepStatus::kOk);
    // Per axis: 0.05^2 + 100 * 0.01^2 = 0.0125 m^2; a sample variance of 1000 particles has
    // relative std sqrt(2 / 1000) = 4.5 %; allow 5 of them.
    const Mat2 cov = slam.Covariance();
    EXPECT_NEAR(cov(0, 0), 0.0125, 0.22 * 0.0125) << ToString(type);
    EXPECT_NEAR(cov(1, 1), 0.0125, 0.22 * 0.0125) << ToString(type);
    EXPECT_NEAR(slam.Mean().x(), 5.0, 5.0 * std::sqrt(0.0125 / 1000)) << ToString(type);
    EXPECT_TRUE(slam.Beacons().empty());
    EXPECT_EQ(slam.stats().resamples, 0);
  }
}

/// A tiny ground truth for robustness tests: p += u dt + N(0, sigma_step^2 I); the camera reports
/// b - p + N(0, sigma_c^2 I) for every beacon within range (no walls).
struct TinyWorld {
  std::vector<Vec2> beacons;
  double range_m = 5.0;
  double sigma_c = 0.1;
  double sigma_step = 0.02;
  Vec2 truth = Vec2::Zero();
  std::mt19937_64 rng;
  NormalSampler normal;

  explicit TinyWorld(std::uint64_t seed) : rng(seed) {}
  void Move(const Vec2& displacement) {
    truth += displacement + sigma_step * Vec2(normal(rng), normal(rng));
  }
  std::vector<Vec2> Observe() {
    std::vector<Vec2> out;
    for (const Vec2& b : beacons) {
      if ((b - truth).norm() <= range_m)
        out.push_back(b - truth + sigma_c * Vec2(normal(rng), normal(rng)));
    }
    return out;
  }
  Mat2 CameraCov() const { return sigma_c * sigma_c * Mat2::Identity(); }
};

SlamConfig TinyConfig(BeaconMapperType type, std::uint64_t seed) {
  SlamConfig c;
  c.mapper.type = type;
  c.pf.process_noise_std_m = 0.02;  // = TinyWorld::sigma_step
  c.pf.seed = seed;
  c.mapper.seed = seed;
  return c;
}

TEST(SlamRobustnessTest, LongBlindStretchThenRecoveryWhenBeaconsReturn) {
  for (BeaconMapperType type : kMapperTypes) {
    TinyWorld world(21);
    world.beacons = {Vec2(0.0, 2.0), Vec2(2.0, -2.0), Vec2(-2.0, -1.0), Vec2(1.0, 3.0)};
    Slam slam(TinyConfig(type, 1), Vec2::Zero());
    const Vec2 step(0.1, 0.0);
    Mat2 cov_at_blind_start = Mat2::Zero();
    int blind_steps = 0;
    for (int k = 0; k < 300; ++k) {  // out to x = 30 m: beacons out of view after ~x = 7 m
      world.Move(step);
      const std::vector<Vec2> obs = world.Observe();
      if (obs.empty() && blind_steps++ == 0) cov_at_blind_start = slam.Covariance();
      ASSERT_EQ(slam.Step(step, obs, world.CameraCov()), StepStatus::kOk);
    }
    ASSERT_GT(blind_steps, 200);
    // Without corrections the cloud is a random walk: each blind step adds 0.02^2 per axis. The
    // sample variance of 1000 particles has relative std ~4.5 %; allow 5 of them.
    const double expected = cov_at_blind_start(0, 0) + blind_steps * 0.02 * 0.02;
    EXPECT_NEAR(slam.Covariance()(0, 0), expected, 0.22 * expected) << ToString(type);
    for (int k = 0; k < 300; ++k) {  // back to the start
      world.Move(-step);
      ASSERT_EQ(slam.Step(-step, world.Observe(), world.CameraCov()), StepStatus::kOk);
    }
    double error_sum = 0.0;
    for (int k = 0; k < 50; ++k) {
      world.Move(Vec2::Zero());
      ASSERT_EQ(slam.Step(Vec2::Zero(), world.Observe(), world.CameraCov()), StepStatus::kOk);
      error_sum += (slam.Mean() - world.truth).norm();
    }
    // Back among beacons mapped from the start (pose spread 0.05 m, camera 0.1 m), the error
    // returns to the map's accuracy, ~0.1 m; 0.3 m is 3x that, while the blind drift had a
    // per-axis std of sqrt(~460) * 0.02 = 0.43 m.
    EXPECT_LT(error_sum / 50.0, 0.3) << ToString(type);
    EXPECT_LT(slam.Covariance().trace(), 0.1 * expected) << ToString(type);
  }
}

TEST(SlamRobustnessTest, ObservationBetweenTwoBeaconsDoesNotBreakTheFilter) {
  for (BeaconMapperType type : kMapperTypes) {
    TinyWorld world(22);
    world.beacons = {Vec2(4.0, 0.0), Vec2(6.0, 0.0)};
    world.range_m = 10.0;
    Slam slam(TinyConfig(type, 2), Vec2::Zero());
    for (int k = 0; k < 20; ++k) {
      world.Move(Vec2::Zero());
      ASSERT_EQ(slam.Step(Vec2::Zero(), world.Observe(), world.CameraCov()), StepStatus::kOk);
    }
    ASSERT_EQ(slam.Beacons().size(), 2u) << ToString(type);
    // A spurious detection exactly between them (1 m from each, = r_b).
    ASSERT_EQ(slam.Step(Vec2::Zero(), {Vec2(5.0, 0.0) - world.truth}, world.CameraCov()),
              StepStatus::kOk);
    for (const Vec2& p : slam.Particles()) ASSERT_TRUE(p.allFinite()) << ToString(type);
    EXPECT_TRUE(slam.Mean().allFinite());
    EXPECT_LE(slam.Beacons().size(), 3u) << ToString(type);
    for (int k = 0; k < 20; ++k) {
      world.Move(Vec2::Zero());
      ASSERT_EQ(slam.Step(Vec2::Zero(), world.Observe(), world.CameraCov()), StepStatus::kOk);
    }
    // One bad look among 40 shifts a beacon by at most ~1 m / 21 (fused with 20 good ones);
    // the estimate returns within 2 camera sigmas.
    EXPECT_LT((slam.Mean() - world.truth).norm(), 0.2) << ToString(type);
  }
}

TEST(SlamRobustnessTest, BeaconSeenOnceIsNeverConfirmedAndHarmless) {
  // The report's mapper (radius association, confirmed at once) keeps the one-off look as a
  // beacon; the default one keeps it tentative, and drops it unless it is FastSLAM's.
  for (const bool report : {true, false}) {
    for (BeaconMapperType type : kMapperTypes) {
      TinyWorld world(23);
      world.beacons = {Vec2(2.0, 2.0), Vec2(-2.0, 1.0)};
      SlamConfig config = TinyConfig(type, 3);
      if (report) {
        config.pf.association = config.mapper.association = Association::kRadius;
        config.mapper.confirm_observations = 1;
        config.mapper.merge_chi2 = 0.0;
      }
      Slam slam(config, Vec2::Zero());
      for (int k = 0; k < 100; ++k) {
        const Vec2 u(k < 50 ? 0.02 : -0.02, 0.0);
        world.Move(u);
        std::vector<Vec2> obs = world.Observe();
        if (k == 10) obs.push_back(Vec2(0.0, -4.0) - world.truth);  // seen once, never again
        ASSERT_EQ(slam.Step(u, obs, world.CameraCov()), StepStatus::kOk);
      }
      int seen_once = 0;
      int confirmed = 0;
      for (const BeaconEstimate& b : slam.Beacons()) {
        if ((b.position - Vec2(0.0, -4.0)).norm() < 0.5) {
          ++seen_once;
          confirmed += b.confirmed;
          EXPECT_EQ(b.observation_count, 1) << ToString(type);
        }
      }
      const int kept = report || type == BeaconMapperType::kFastSlam ? 1 : 0;
      EXPECT_EQ(seen_once, kept) << ToString(type) << (report ? " report" : "");
      EXPECT_EQ(confirmed, report ? 1 : 0) << ToString(type) << (report ? " report" : "");
      // Two beacons in view all the time: error of the order of the camera noise.
      EXPECT_LT((slam.Mean() - world.truth).norm(), 0.3) << ToString(type);
    }
  }
}

}  // namespace
}  // namespace entropy_explorer::localization
