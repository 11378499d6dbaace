#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "entropy_explorer/core/localization/particle_filter.h"

namespace entropy_explorer::localization {
namespace {

// Fox 2003, eq. (13) with the Wilson-Hilferty approximation, written out once more.
double Formula(int k, double epsilon, double z) {
  const double d = k - 1.0;
  return d / (2.0 * epsilon) * std::pow(1.0 - 2.0 / (9.0 * d) + std::sqrt(2.0 / (9.0 * d)) * z, 3);
}

TEST(KldSampleCountTest, MatchesFoxsBound) {
  EXPECT_EQ(KldSampleCount(0, 0.01, 2.33), 0);
  EXPECT_EQ(KldSampleCount(1, 0.01, 2.33), 0);
  for (int k : {2, 3, 5, 10, 50, 200, 1000}) {
    const double n = Formula(k, 0.01, 2.33);
    EXPECT_EQ(KldSampleCount(k, 0.01, 2.33), static_cast<int>(std::ceil(n))) << "k " << k;
  }
  // Worked by hand: k = 10, epsilon 0.05, z 2.33: 9 / 0.1 * (1 - 2/81 + sqrt(2/81) 2.33)^3
  // = 90 * 1.34142^3 = 90 * 2.4137 = 217.2, so 218 particles.
  EXPECT_EQ(KldSampleCount(10, 0.05, 2.33), 218);
  // The bound grows with k and with z, and falls with epsilon.
  EXPECT_LT(KldSampleCount(10, 0.01, 2.33), KldSampleCount(20, 0.01, 2.33));
  EXPECT_LT(KldSampleCount(10, 0.01, 1.28), KldSampleCount(10, 0.01, 2.33));
  EXPECT_GT(KldSampleCount(10, 0.01, 2.33), KldSampleCount(10, 0.05, 2.33));
}

TEST(KldConfigTest, BadValuesAreNamedOnlyWhenEnabled) {
  ParticleFilterConfig c;
  c.kld.epsilon = 0.0;
  c.kld.z = -1.0;
  c.kld.min_particles = 10;
  c.kld.max_particles = 5;
  c.kld.bin_size_m = 0.0;
  EXPECT_TRUE(c.Validate().empty());  // off: not used, not checked
  c.kld.enabled = true;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 4u);
  for (const char* f : {"kld.epsilon", "kld.z", "kld.max_particles", "kld.bin_size_m"}) {
    bool found = false;
    for (const std::string& m : e) found |= m.find(f) != std::string::npos;
    EXPECT_TRUE(found) << f;
  }
}

ParticleFilterConfig KldFilter(double init_std_m) {
  ParticleFilterConfig c;
  c.num_particles = 1000;
  c.init_std_m = init_std_m;
  c.resample = ParticleFilterConfig::Resample::kAlways;
  c.kld.enabled = true;
  c.seed = 3;
  return c;
}

int BinsOf(const ParticleFilter& pf, double bin) {
  std::vector<std::pair<long, long>> bins;
  for (int i = 0; i < pf.NumParticles(); ++i) {
    bins.emplace_back(static_cast<long>(std::floor(pf.x()[i] / bin)),
                      static_cast<long>(std::floor(pf.y()[i] / bin)));
  }
  std::sort(bins.begin(), bins.end());
  return static_cast<int>(std::unique(bins.begin(), bins.end()) - bins.begin());
}

TEST(KldSamplingTest, TheCountFollowsTheSpreadOfThePosterior) {
  // Uniform weights: the support is the bins the particles occupy.
  for (double spread : {0.01, 0.2, 1.0}) {
    ParticleFilter pf(KldFilter(spread));
    pf.Initialize(Vec2(0.3, -0.2));
    const int k = BinsOf(pf, 0.1);
    pf.Reweight(std::vector<double>(1000, 0.0));
    const int expected = std::clamp(KldSampleCount(k, 0.01, 2.33), 100, 5000);
    EXPECT_EQ(pf.NumParticles(), expected) << "spread " << spread << ", " << k << " bins";
    EXPECT_EQ(static_cast<int>(pf.log_weights().size()), expected);
    EXPECT_EQ(static_cast<int>(pf.Ancestors().size()), expected);
  }
  // A tight cloud shrinks to the minimum, a wide one grows to the maximum.
  ParticleFilter tight(KldFilter(0.005));
  tight.Initialize(Vec2(0.05, 0.05));
  tight.Reweight(std::vector<double>(1000, 0.0));
  EXPECT_EQ(tight.NumParticles(), 100);
  ParticleFilter wide(KldFilter(3.0));
  wide.Initialize(Vec2::Zero());
  wide.Reweight(std::vector<double>(1000, 0.0));
  EXPECT_EQ(wide.NumParticles(), 5000);
}

TEST(KldSamplingTest, ResampledParticlesFollowTheWeights) {
  ParticleFilter pf(KldFilter(0.5));
  pf.Initialize(Vec2::Zero());
  // Only particles right of x = 0 keep weight: every resampled particle is one of them.
  std::vector<double> ll(1000);
  for (int i = 0; i < 1000; ++i) ll[i] = pf.x()[i] > 0.0 ? 0.0 : -1e9;
  pf.Reweight(ll);
  ASSERT_GE(pf.NumParticles(), 100);
  for (int i = 0; i < pf.NumParticles(); ++i) EXPECT_GT(pf.x()[i], 0.0);
}

TEST(ParticleFilterTest, AppendParticlesKeepsTheWeightsNormalised) {
  ParticleFilterConfig c;
  c.num_particles = 100;
  ParticleFilter pf(c);
  pf.Initialize(Vec2::Zero());
  pf.AppendParticles({Vec2(5.0, 5.0), Vec2(6.0, 6.0)});
  EXPECT_EQ(pf.NumParticles(), 102);
  double sum = 0.0;
  for (double w : pf.Weights()) sum += w;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(pf.Ancestors()[101], 101);
  EXPECT_DOUBLE_EQ(pf.x()[100], 5.0);
}

}  // namespace
}  // namespace entropy_explorer::localization
