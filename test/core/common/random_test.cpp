#include "entropy_explorer/core/common/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace entropy_explorer {
namespace {

// Every statistical check allows 5 standard errors of its estimator for the sample size used
// (a false failure has probability below 1e-6 per check; the seeds are fixed anyway).
constexpr double kSigmas = 5.0;

double NormalCdf(double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); }

TEST(BlockMt19937Test, SameSequenceAsStdMt19937_64) {
  for (std::uint64_t seed :
       {std::uint64_t{0}, std::uint64_t{5489}, DeriveSeed(7, "pf"), ~std::uint64_t{0}}) {
    std::mt19937_64 reference(seed);
    BlockMt19937_64 block(seed);
    // 5000 draws cross 16 block refills.
    for (int k = 0; k < 5000; ++k)
      ASSERT_EQ(block(), reference()) << "seed " << seed << " draw " << k;
  }
  std::mt19937_64 reference;
  BlockMt19937_64 block;
  reference.discard(1000);
  block.discard(1000);
  EXPECT_EQ(block(), reference());
  reference.seed(3);
  block.seed(3);
  EXPECT_EQ(block(), reference());
  EXPECT_EQ(BlockMt19937_64::min(), std::mt19937_64::min());
  EXPECT_EQ(BlockMt19937_64::max(), std::mt19937_64::max());
}

TEST(ZigguratNormalSamplerTest, LayersHaveEqualArea) {
  using Z = ZigguratNormalSampler;
  const double v = Z::kLayerArea;
  auto f = [](double x) { return std::exp(-0.5 * x * x); };
  EXPECT_EQ(Z::Edge(1), Z::kTailStart);
  EXPECT_EQ(Z::Edge(Z::kLayers), 0.0);
  // Base layer: rectangle [0, R] x [0, f(R)] plus the tail, i.e. x_0 f(R) = v by construction;
  // and v itself is R f(R) + integral_R^inf f = R f(R) + sqrt(pi / 2) erfc(R / sqrt 2).
  EXPECT_NEAR(Z::Edge(0) * f(Z::kTailStart), v, 1e-15);
  const double r = Z::kTailStart;
  EXPECT_NEAR(r * f(r) + std::sqrt(M_PI / 2.0) * std::erfc(r / std::sqrt(2.0)), v, 1e-15);
  for (int i = 1; i < Z::kLayers; ++i) {
    ASSERT_GT(Z::Edge(i), Z::Edge(i + 1)) << "layer " << i;
    // Layer i is [0, x_i] x [f(x_i), f(x_{i+1})]. The recursion defines every layer but the top
    // one to have area v; the top one (x_256 = 0) has it when R and v are consistent, up to the
    // rounding carried through the 255 steps of the recursion (~1e-13 relative here).
    EXPECT_NEAR(Z::Edge(i) * (f(Z::Edge(i + 1)) - f(Z::Edge(i))), v, 1e-12 * v) << "layer " << i;
  }
}

TEST(ZigguratNormalSamplerTest, MomentsCdfAndTailsMatchTheStandardNormal) {
  constexpr int kN = 1 << 22;
  BlockMt19937_64 rng(DeriveSeed(11, "ziggurat_test"));
  std::vector<double> x(kN);
  ZigguratNormalSampler().Fill(rng, x.data(), kN);
  double m1 = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (double v : x) {
    const double v2 = v * v;
    m1 += v;
    m2 += v2;
    m3 += v2 * v;
    m4 += v2 * v2;
  }
  m1 /= kN;
  m2 /= kN;
  m3 /= kN;
  m4 /= kN;
  // Var of the estimator of E x^k is (E x^2k - (E x^k)^2) / n: 1, 2, 15, 96 for k = 1..4.
  const double n = kN;
  EXPECT_NEAR(m1, 0.0, kSigmas * std::sqrt(1.0 / n));
  EXPECT_NEAR(m2, 1.0, kSigmas * std::sqrt(2.0 / n));
  EXPECT_NEAR(m3, 0.0, kSigmas * std::sqrt(15.0 / n));
  EXPECT_NEAR(m4, 3.0, kSigmas * std::sqrt(96.0 / n));

  // Empirical CDF at fixed points, binomial standard error sqrt(p (1 - p) / n); the points
  // include the tail start R, where the base layer meets the tail algorithm.
  for (double t : {-4.0, -ZigguratNormalSampler::kTailStart, -3.0, -2.0, -1.0, -0.5, -0.1, 0.0, 0.1,
                   0.5, 1.0, 2.0, 3.0, ZigguratNormalSampler::kTailStart, 4.0}) {
    int below = 0;
    for (double v : x) below += v <= t;
    const double p = NormalCdf(t);
    EXPECT_NEAR(below / n, p, kSigmas * std::sqrt(p * (1.0 - p) / n)) << "t = " << t;
  }
  // Two-sided tails beyond R (sampled by the tail algorithm only) and beyond 4.5.
  for (double t : {ZigguratNormalSampler::kTailStart, 4.5}) {
    int beyond = 0;
    for (double v : x) beyond += std::abs(v) > t;
    const double p = std::erfc(t / std::sqrt(2.0));
    EXPECT_GT(beyond, 0) << "t = " << t;
    EXPECT_NEAR(beyond, n * p, kSigmas * std::sqrt(n * p * (1.0 - p))) << "t = " << t;
  }
}

TEST(ZigguratNormalSamplerTest, ReproducibleFromTheSeedWithEitherEngine) {
  const ZigguratNormalSampler normal;
  std::mt19937_64 a(42);
  BlockMt19937_64 b(42);
  std::vector<double> filled(1000);
  BlockMt19937_64 c(42);
  normal.Fill(c, filled.data(), 1000);
  for (int k = 0; k < 1000; ++k) {
    const double va = normal(a);
    ASSERT_EQ(va, normal(b)) << "sample " << k;
    ASSERT_EQ(va, filled[k]) << "sample " << k;
  }
  // The stream is a fixed function of the generator's draws: these are the first samples for
  // seed 42, so a change to the bit layout or the tables shows here. (The tolerance only allows
  // for a last-bit difference of a foreign libm in the tables.)
  std::mt19937_64 d(42);
  const std::vector<double> expected = {0.69391104760486366, 0.80924270127270548,
                                        -2.1767992608591502, -0.2593040515614039,
                                        -1.667486766394092,  -0.14698695486643587};
  for (double e : expected) EXPECT_NEAR(normal(d), e, 1e-14 * std::max(1.0, std::abs(e)));
}

}  // namespace
}  // namespace entropy_explorer
