#include "entropy_explorer/core/sim/camera_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "test_worlds.h"

namespace entropy_explorer::sim {
namespace {

using testing::BoxWorld;
using testing::Rect;

TEST(CameraModelTest, SeesBeaconsInRangeWithLineOfSightInListOrder) {
  world::World w = BoxWorld(30.0, 20.0);
  w.obstacles.push_back(Rect(6, 4, 7, 6));
  const SegmentIndex index(w.WallSegments());
  CameraConfig c;
  c.noise_std_m = 0.0;
  const CameraModel camera(c);  // range 10
  const Vec2 pos(2, 5);
  const std::vector<Vec2> beacons = {
      Vec2(4, 8),    // visible
      Vec2(9, 5),    // behind the obstacle
      Vec2(12, 5),   // exactly at range 10 but hidden
      Vec2(12, 9),   // in sight, at 10.77 m: out of range
      Vec2(2, 1),    // visible
      Vec2(12, 2),   // in sight at sqrt(109) = 10.44 m: out of range
      Vec2(10, 11),  // in sight at exactly 10 m (6-8-10): at range, seen
      Vec2(6, 5),    // on the obstacle's face: the open line of sight is clear
  };
  std::mt19937_64 rng(1);
  NormalSampler normal;
  std::vector<Vec2> rel;
  camera.Observe(index, beacons, pos, rng, normal, &rel);
  ASSERT_EQ(rel.size(), 4u);
  EXPECT_EQ(rel[0], Vec2(2, 3));
  EXPECT_EQ(rel[1], Vec2(0, -4));
  EXPECT_EQ(rel[2], Vec2(8, 6));
  EXPECT_EQ(rel[3], Vec2(4, 0));
}

TEST(CameraModelTest, NoBeaconsNoObservations) {
  const SegmentIndex index(BoxWorld(10.0, 10.0).WallSegments());
  const CameraModel camera{CameraConfig{}};
  std::mt19937_64 rng(1);
  NormalSampler normal;
  std::vector<Vec2> rel = {Vec2(1, 1)};
  camera.Observe(index, {}, Vec2(5, 5), rng, normal, &rel);
  EXPECT_TRUE(rel.empty());
}

TEST(CameraModelTest, NoiseHasTheConfiguredMeanAndStdPerAxis) {
  const SegmentIndex index(BoxWorld(10.0, 10.0).WallSegments());
  const CameraConfig c;
  const double sigma = c.noise_std_m;
  const CameraModel camera(c);
  const Vec2 pos(5, 5);
  const std::vector<Vec2> beacons = {Vec2(2, 2), Vec2(8, 3), Vec2(5, 9)};
  std::mt19937_64 rng(4);
  NormalSampler normal;
  std::vector<Vec2> rel;
  Vec2 sum = Vec2::Zero(), sum2 = Vec2::Zero();
  double sum_xy = 0.0;
  int n = 0;
  for (int k = 0; k < 10000; ++k) {
    camera.Observe(index, beacons, pos, rng, normal, &rel);
    ASSERT_EQ(rel.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      const Vec2 e = rel[i] - (beacons[i] - pos);
      sum += e;
      sum2 += e.cwiseProduct(e);
      sum_xy += e.x() * e.y();
      ++n;
    }
  }
  // Per axis: sample mean ~ N(0, sigma^2 / n), sample std has sd ~ sigma / sqrt(2 n) (normal
  // residuals, large n); the x-y sample covariance has sd sigma^2 / sqrt(n). 4 sd bounds.
  for (int k = 0; k < 2; ++k) {
    const double mean = sum[k] / n;
    EXPECT_LT(std::abs(mean), 4.0 * sigma / std::sqrt(n));
    EXPECT_LT(std::abs(std::sqrt(sum2[k] / n - mean * mean) - sigma),
              4.0 * sigma / std::sqrt(2.0 * n));
  }
  EXPECT_LT(std::abs(sum_xy / n), 4.0 * sigma * sigma / std::sqrt(n));
  EXPECT_TRUE(camera.Covariance().isApprox(sigma * sigma * Mat2::Identity()));
}

TEST(CameraModelTest, EachInvalidFieldGivesOneMessage) {
  CameraConfig c;
  EXPECT_TRUE(c.Validate().empty());
  c.range_m = 0.0;
  ASSERT_EQ(c.Validate().size(), 1u);
  EXPECT_NE(c.Validate()[0].find("range_m"), std::string::npos);
  c.range_m = NAN;
  ASSERT_EQ(c.Validate().size(), 1u);
  c = CameraConfig{};
  c.noise_std_m = -0.1;
  ASSERT_EQ(c.Validate().size(), 1u);
  EXPECT_NE(c.Validate()[0].find("noise_std_m"), std::string::npos);
  c.range_m = -1.0;
  EXPECT_EQ(c.Validate().size(), 2u);
  EXPECT_THROW(CameraModel{c}, std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::sim
