#include "entropy_explorer/core/sim/lidar_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "test_worlds.h"

namespace entropy_explorer::sim {
namespace {

using testing::BoxWorld;

LidarConfig NoiseFree() {
  LidarConfig c;
  c.range_noise_std_m = 0.0;
  return c;
}

TEST(LidarModelTest, DefaultConfigIsValidAndCoversOneTurn) {
  const LidarConfig c;
  EXPECT_TRUE(c.Validate().empty());
  const LidarModel lidar(c);
  ASSERT_EQ(lidar.directions().size(), 120u);
  EXPECT_NEAR(lidar.config().angle_increment_rad, 2.0 * M_PI / 120.0, 1e-15);
  EXPECT_NEAR(lidar.directions()[0].x(), -1.0, 1e-12);  // ray 0 at -pi points along -x
  EXPECT_NEAR(lidar.directions()[60].x(), 1.0, 1e-12);  // ray 60 at 0
}

TEST(LidarModelTest, ZeroIncrementIsDerivedFromNumRays) {
  LidarConfig c;
  c.num_rays = 360;
  c.angle_increment_rad = 0.0;
  EXPECT_TRUE(c.Validate().empty());
  EXPECT_DOUBLE_EQ(LidarModel(c).config().angle_increment_rad, 2.0 * M_PI / 360.0);
}

TEST(LidarModelTest, KnownRangesInABox) {
  LidarConfig c = NoiseFree();
  c.num_rays = 4;
  c.angle_min_rad = 0.0;
  c.angle_increment_rad = M_PI / 2.0;
  c.max_range_m = 20.0;
  const LidarModel lidar(c);
  const SegmentIndex index(BoxWorld(10.0, 5.0).WallSegments());
  std::mt19937_64 rng(1);
  NormalSampler normal;
  std::vector<float> ranges;
  lidar.Scan(index, Vec2(2, 1), rng, normal, &ranges);
  ASSERT_EQ(ranges.size(), 4u);
  EXPECT_NEAR(ranges[0], 8.0, 1e-6);  // +x
  EXPECT_NEAR(ranges[1], 4.0, 1e-6);  // +y
  EXPECT_NEAR(ranges[2], 2.0, 1e-6);  // -x
  EXPECT_NEAR(ranges[3], 1.0, 1e-6);  // -y
}

TEST(LidarModelTest, Rep117SpecialValues) {
  LidarConfig c = NoiseFree();
  c.num_rays = 4;
  c.angle_min_rad = 0.0;
  c.angle_increment_rad = M_PI / 2.0;
  const LidarModel lidar(c);  // range [0.1, 5]
  const SegmentIndex index(BoxWorld(20.0, 20.0).WallSegments());
  std::mt19937_64 rng(1);
  NormalSampler normal;
  std::vector<float> ranges;
  // 0.05 m from the left wall, 10 m from the others.
  lidar.Scan(index, Vec2(0.05, 10), rng, normal, &ranges);
  EXPECT_EQ(ranges[0], std::numeric_limits<float>::infinity());  // no return within 5 m
  EXPECT_EQ(ranges[1], std::numeric_limits<float>::infinity());
  EXPECT_EQ(ranges[2], -std::numeric_limits<float>::infinity());  // too close
  EXPECT_EQ(ranges[3], std::numeric_limits<float>::infinity());
}

TEST(LidarModelTest, NoisyReturnsNearMaxRangeClampToMaxRange) {
  LidarConfig c;  // sigma 0.02
  const LidarModel lidar(c);
  // Circle-like check with one wall: robot 4.995 m from the right wall, rays near +x.
  const SegmentIndex index(BoxWorld(30.0, 30.0).WallSegments());
  std::mt19937_64 rng(2);
  NormalSampler normal;
  std::vector<float> ranges;
  int clamped = 0;
  for (int scan = 0; scan < 50; ++scan) {
    lidar.Scan(index, Vec2(30.0 - 4.995, 15.0), rng, normal, &ranges);
    const float r = ranges[60];  // angle 0, true range 4.995
    ASSERT_LE(r, 5.0f);
    ASSERT_GT(r, 4.8f);
    clamped += r == 5.0f;
  }
  // P(noise > 0.005) = P(z > 0.25) = 0.40, so all 50 unclamped has probability 0.6^50 ~ 1e-11.
  EXPECT_GT(clamped, 0);
}

TEST(LidarModelTest, RangeNoiseHasTheConfiguredMeanAndStd) {
  LidarConfig c;
  const double sigma = c.range_noise_std_m;
  const LidarModel lidar(c);
  const LidarModel truth(NoiseFree());
  // A 6 m box seen from its centre: true ranges 3 .. 4.24 m, far from min and max range, so
  // nothing is clamped and every residual is pure noise.
  const SegmentIndex index(BoxWorld(6.0, 6.0).WallSegments());
  const Vec2 pos(3.0, 3.0);
  std::mt19937_64 rng(3);
  NormalSampler normal;
  std::vector<float> exact, noisy;
  truth.Scan(index, pos, rng, normal, &exact);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int scan = 0; scan < 500; ++scan) {
    lidar.Scan(index, pos, rng, normal, &noisy);
    for (size_t i = 0; i < noisy.size(); ++i) {
      const double e = static_cast<double>(noisy[i]) - static_cast<double>(exact[i]);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum2 / n - mean * mean);
  // For n iid N(0, sigma^2) residuals the sample mean has standard deviation sigma / sqrt(n) and
  // the sample standard deviation has (large n) standard deviation sigma / sqrt(2 n). Four of
  // those is a false-alarm rate of ~6e-5 each. Float rounding of the ranges (< 5e-7 m) is
  // negligible against sigma / sqrt(n) = 8e-5 m.
  EXPECT_LT(std::abs(mean), 4.0 * sigma / std::sqrt(n));
  EXPECT_LT(std::abs(std_dev - sigma), 4.0 * sigma / std::sqrt(2.0 * n));
}

TEST(LidarModelTest, SameSeedSameScans) {
  const LidarModel lidar{LidarConfig{}};
  const world::World w = testing::RandomPolygonWorld(9, 60);
  const SegmentIndex index(w.WallSegments());
  std::mt19937_64 rng_a(5), rng_b(5);
  NormalSampler na, nb;
  std::vector<float> a, b;
  for (int i = 0; i < 20; ++i) {
    const Vec2 p(1.0 + 0.9 * i, 10.0);
    lidar.Scan(index, p, rng_a, na, &a);
    lidar.Scan(index, p, rng_b, nb, &b);
    ASSERT_EQ(a, b);
  }
}

TEST(LidarModelTest, EachInvalidFieldGivesOneMessage) {
  const auto errors_of = [](auto mutate) {
    LidarConfig c;
    mutate(c);
    return c.Validate();
  };
  struct Case {
    const char* field;
    ValidationErrors errors;
  };
  const Case cases[] = {
      {"num_rays", errors_of([](LidarConfig& c) { c.num_rays = 0; })},
      {"num_rays", errors_of([](LidarConfig& c) { c.num_rays = -5; })},
      {"angle_min_rad", errors_of([](LidarConfig& c) { c.angle_min_rad = std::nan(""); })},
      {"angle_increment_rad", errors_of([](LidarConfig& c) { c.angle_increment_rad = -0.1; })},
      {"angle_increment_rad", errors_of([](LidarConfig& c) { c.num_rays = 360; })},  // 3 turns
      {"min_range_m", errors_of([](LidarConfig& c) { c.min_range_m = -0.1; })},
      {"min_range_m", errors_of([](LidarConfig& c) { c.min_range_m = 5.0; })},  // >= max
      {"max_range_m", errors_of([](LidarConfig& c) { c.max_range_m = 0.0; })},
      {"max_range_m", errors_of([](LidarConfig& c) { c.max_range_m = INFINITY; })},
      {"range_noise_std_m", errors_of([](LidarConfig& c) { c.range_noise_std_m = -0.01; })},
      {"range_noise_std_m", errors_of([](LidarConfig& c) { c.range_noise_std_m = NAN; })},
  };
  for (const Case& c : cases) {
    ASSERT_EQ(c.errors.size(), 1u) << c.field;
    EXPECT_NE(c.errors[0].find(c.field), std::string::npos) << c.errors[0];
  }
  LidarConfig bad;
  bad.num_rays = 0;
  bad.range_noise_std_m = -1.0;
  EXPECT_EQ(bad.Validate().size(), 2u);
  try {
    LidarModel model(bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("num_rays"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("range_noise_std_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace entropy_explorer::sim
