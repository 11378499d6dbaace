#include "entropy_explorer/core/metrics/beacon_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace entropy_explorer::metrics {
namespace {

const std::vector<Vec2> kTruth = {Vec2(0.0, 0.0), Vec2(10.0, 0.0), Vec2(0.0, 10.0)};

TEST(BeaconMetrics, MseMissedSpurious) {
  // Squared distances to the nearest true beacon: 0.25, 0.01 and 50 (the stray beacon at (5,5)
  // is sqrt(50) from every beacon) -> MSE 50.26 / 3; (0,10) has no mapped beacon near it.
  const std::vector<Vec2> mapped = {Vec2(0.3, 0.4), Vec2(10.0, 0.1), Vec2(5.0, 5.0)};
  const BeaconMetrics m = EvaluateBeacons(kTruth, mapped, 1.0);
  EXPECT_EQ(m.true_count, 3);
  EXPECT_EQ(m.mapped_count, 3);
  EXPECT_DOUBLE_EQ(m.mse_m2, (0.25 + 0.01 + 50.0) / 3.0);
  EXPECT_EQ(m.missed, 1);
  EXPECT_EQ(m.spurious, 1);
}

TEST(BeaconMetrics, MinimumIsOverTrueBeaconsPerMappedBeacon) {
  // Two mapped beacons on one true beacon: both count (m = 2), neither is spurious.
  const BeaconMetrics m = EvaluateBeacons(kTruth, {Vec2(0.0, 0.6), Vec2(0.0, -0.8)}, 1.0);
  EXPECT_DOUBLE_EQ(m.mse_m2, (0.36 + 0.64) / 2.0);
  EXPECT_EQ(m.spurious, 0);
  EXPECT_EQ(m.missed, 2);
}

TEST(BeaconMetrics, RadiusBoundaryIsInclusive) {
  const BeaconMetrics m = EvaluateBeacons({Vec2(0.0, 0.0)}, {Vec2(0.0, 0.5)}, 0.5);
  EXPECT_EQ(m.missed, 0);
  EXPECT_EQ(m.spurious, 0);
  const BeaconMetrics far = EvaluateBeacons({Vec2(0.0, 0.0)}, {Vec2(0.0, 0.5001)}, 0.5);
  EXPECT_EQ(far.missed, 1);
  EXPECT_EQ(far.spurious, 1);
}

TEST(BeaconMetrics, EmptyMapMissesEverythingAndHasNoMse) {
  const BeaconMetrics m = EvaluateBeacons(kTruth, {}, 1.0);
  EXPECT_EQ(m.mapped_count, 0);
  EXPECT_TRUE(std::isnan(m.mse_m2));
  EXPECT_EQ(m.missed, 3);
  EXPECT_EQ(m.spurious, 0);
}

TEST(BeaconMetrics, NoTrueBeaconsMakesEveryMappedBeaconSpurious) {
  const BeaconMetrics m = EvaluateBeacons({}, {Vec2(1.0, 1.0), Vec2(2.0, 2.0)}, 1.0);
  EXPECT_TRUE(std::isnan(m.mse_m2));
  EXPECT_EQ(m.spurious, 2);
  EXPECT_EQ(m.missed, 0);
}

TEST(BeaconMetrics, NonFiniteMappedBeaconIsSpuriousWithInfiniteError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const BeaconMetrics m = EvaluateBeacons(kTruth, {Vec2(nan, 0.0), Vec2(0.0, 0.0)}, 1.0);
  EXPECT_EQ(m.spurious, 1);
  EXPECT_EQ(m.missed, 2);
  EXPECT_TRUE(std::isinf(m.mse_m2));
}

}  // namespace
}  // namespace entropy_explorer::metrics
