#include "entropy_explorer/core/localization/localizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace entropy_explorer::localization {
namespace {

const Mat2 kCam = 0.01 * Mat2::Identity();

TEST(LocalizerTest, ModeNamesRoundTrip) {
  for (LocalizationMode m : {LocalizationMode::kParticleFilter, LocalizationMode::kOdometry,
                             LocalizationMode::kGroundTruth}) {
    EXPECT_EQ(ParseLocalizationMode(ToString(m)), m);
  }
  EXPECT_FALSE(ParseLocalizationMode("amcl").has_value());
  EXPECT_FALSE(ParseLocalizationMode("").has_value());
}

TEST(LocalizerTest, InvalidConfigThrowsListingTheProblems) {
  LocalizerConfig c;
  c.slam.pf.num_particles = 0;
  c.ground_truth_std_m = 0.0;
  const ValidationErrors errors = c.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("num_particles"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("ground_truth_std_m"), std::string::npos) << errors[1];
  try {
    Localizer l(c, Vec2::Zero());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "invalid LocalizerConfig:\n  " + errors[0] + "\n  " + errors[1]);
  }
}

TEST(LocalizerTest, OdometryModeFollowsOdometryWithRandomWalkCovariance) {
  LocalizerConfig c;
  c.mode = LocalizationMode::kOdometry;
  Localizer l(c, Vec2(1.0, 1.0));
  const double s0 = c.slam.pf.init_std_m, sp = c.slam.pf.process_noise_std_m;
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(l.Step(Vec2(1.0 + 0.1 * k, 1.0), {Vec2(2.0, 0.0)}, kCam, Vec2(9.0, 9.0)),
              StepStatus::kOk);
    EXPECT_EQ(l.Mean(), Vec2(1.0 + 0.1 * k, 1.0));
    EXPECT_NEAR(l.Covariance()(0, 0), s0 * s0 + k * sp * sp, 1e-15);
    EXPECT_EQ(l.Covariance()(0, 1), 0.0);
  }
  // The Kalman map from the odometry pose: one beacon near (odom + z).
  const BeaconSet b = l.Beacons();
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].observation_count, 5);
  EXPECT_NEAR(b[0].position.x(), 3.2, 0.2);
  EXPECT_EQ(l.Particles().size(), 1u);
}

TEST(LocalizerTest, GroundTruthModeUsesTheTruthWithTinyCovariance) {
  LocalizerConfig c;
  c.mode = LocalizationMode::kGroundTruth;
  Localizer l(c, Vec2(0.0, 0.0));
  ASSERT_EQ(l.Step(Vec2(5.0, 5.0), {Vec2(1.0, 1.0)}, kCam, Vec2(0.3, -0.2)), StepStatus::kOk);
  EXPECT_EQ(l.Mean(), Vec2(0.3, -0.2));
  EXPECT_NEAR(l.Covariance()(1, 1), 1e-6, 1e-18);
  ASSERT_EQ(l.Beacons().size(), 1u);
  EXPECT_NEAR((l.Beacons()[0].position - Vec2(1.3, 0.8)).norm(), 0.0, 1e-12);
}

TEST(LocalizerTest, RefusedStepKeepsStateAndOdometryReference) {
  // A refused step must not eat the odometry increment: the next accepted step predicts with
  // the whole displacement since the last accepted one. With sigma_p = 0 and init_std = 0 the
  // particle filter is exact dead reckoning, so the mean is checkable to rounding.
  LocalizerConfig c;
  c.slam.pf.init_std_m = 0.0;
  c.slam.pf.process_noise_std_m = 0.0;
  c.slam.pf.num_particles = 10;
  Localizer l(c, Vec2(1.0, 2.0));
  ASSERT_EQ(l.Step(Vec2(0.0, 0.0), {}, kCam), StepStatus::kOk);
  ASSERT_EQ(l.Step(Vec2(0.1, 0.0), {}, kCam), StepStatus::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(l.Step(Vec2(0.2, 0.0), {Vec2(nan, 0.0)}, kCam), StepStatus::kNonFiniteObservation);
  EXPECT_EQ(l.Step(Vec2(0.3, 0.0), {Vec2(1.0, 0.0)}, Mat2::Zero()),
            StepStatus::kInvalidCameraCovariance);
  EXPECT_NEAR(l.Mean().x(), 1.1, 1e-12);
  EXPECT_EQ(l.stats().rejected_steps, 2);
  ASSERT_EQ(l.Step(Vec2(0.4, 0.0), {}, Mat2::Zero()), StepStatus::kOk);  // empty: any R_cam
  EXPECT_NEAR(l.Mean().x(), 1.4, 1e-12);
  EXPECT_NEAR(l.Mean().y(), 2.0, 1e-12);
  EXPECT_EQ(l.stats().steps, 3);
}

TEST(LocalizerTest, OracleModesRefuseNonFiniteInputToo) {
  LocalizerConfig c;
  c.mode = LocalizationMode::kOdometry;
  Localizer l(c, Vec2(0.0, 0.0));
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(l.Step(Vec2(inf, 0.0), {}, kCam), StepStatus::kNonFiniteOdometry);
  EXPECT_EQ(l.Step(Vec2(0.0, 0.0), {Vec2(inf, 0.0)}, kCam), StepStatus::kNonFiniteObservation);
  EXPECT_EQ(l.Mean(), Vec2(0.0, 0.0));
  EXPECT_TRUE(l.Beacons().empty());
  EXPECT_EQ(l.stats().rejected_steps, 2);
}

}  // namespace
}  // namespace entropy_explorer::localization
