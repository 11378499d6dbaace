#include "entropy_explorer/core/localization/particle_filter.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace entropy_explorer::localization {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool HasErrorAbout(const ValidationErrors& errors, const std::string& field) {
  for (const std::string& e : errors) {
    if (e.find(field) != std::string::npos) return true;
  }
  return false;
}

BeaconEstimate MakeBeacon(const Vec2& p, double var) {
  BeaconEstimate b;
  b.position = p;
  b.covariance = var * Mat2::Identity();
  b.observation_count = 1;
  return b;
}

TEST(LogSumExpTest, KnownValues) {
  EXPECT_NEAR(LogSumExp({std::log(1.0), std::log(2.0), std::log(3.0)}), std::log(6.0), 1e-12);
  EXPECT_NEAR(LogSumExp({1000.0, 1000.0}), 1000.0 + std::log(2.0), 1e-9);
  EXPECT_NEAR(LogSumExp({-1000.0, -1000.0}), -1000.0 + std::log(2.0), 1e-9);
}

TEST(LogSumExpTest, MinusInfinityEntriesContributeNothing) {
  EXPECT_NEAR(LogSumExp({-kInf, std::log(2.0), -kInf, std::log(3.0)}), std::log(5.0), 1e-12);
}

TEST(LogSumExpTest, AllMinusInfinityOrEmptyIsMinusInfinity) {
  EXPECT_EQ(LogSumExp({-kInf, -kInf}), -kInf);
  EXPECT_EQ(LogSumExp({}), -kInf);
}

TEST(LogSumExpTest, NanAndPlusInfinityPropagate) {
  EXPECT_TRUE(std::isnan(LogSumExp({0.0, std::nan("")})));
  EXPECT_EQ(LogSumExp({0.0, kInf}), kInf);
}

std::vector<double> RandomWeights(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> w(n);
  for (double& v : w) v = NormalSampler::Uniform(rng) * NormalSampler::Uniform(rng);
  w[3] = 0.0;  // zero weights must never be picked
  w[n - 1] = 0.0;
  double sum = 0.0;
  for (double v : w) sum += v;
  for (double& v : w) v /= sum;
  return w;
}

// LogMeanLikelihood is what Reweight reports as log_mean_likelihood, without changing the
// filter; uneven weights first (a Reweight that does not resample), then a NaN term.
TEST(ParticleFilterTest, LogMeanLikelihoodIsReweightsWithoutChangingAnything) {
  ParticleFilterConfig config;
  config.num_particles = 50;
  config.kld.enabled = false;
  config.resample_threshold = 1e-6;  // no resampling here: the weights stay uneven
  ParticleFilter pf(config);
  pf.Initialize(Vec2(1.0, 2.0));
  std::vector<double> first(50), second(50);
  for (int i = 0; i < 50; ++i) {
    first[i] = -0.1 * i;
    second[i] = -0.5 * std::abs(pf.x()[i] - 1.0) * 100.0 - 3.0;
  }
  pf.Reweight(first);
  const std::vector<double> weights = pf.log_weights();
  const double predicted = pf.LogMeanLikelihood(second);
  EXPECT_EQ(pf.log_weights(), weights);
  EXPECT_DOUBLE_EQ(pf.Reweight(second).log_mean_likelihood, predicted);
  second[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(pf.LogMeanLikelihood(second)));
}

TEST(SystematicResampleTest, EveryParticleIsAtMostOneCopyOffItsExpectation) {
  const int n = 1000;
  const std::vector<double> w = RandomWeights(n, 11);
  for (double u0 : {0.0, 0.25, 0.5, 0.999999}) {
    const std::vector<int> idx = SystematicResample(w, u0);
    ASSERT_EQ(static_cast<int>(idx.size()), n);
    std::vector<int> copies(n, 0);
    for (int i : idx) {
      ASSERT_GE(i, 0);
      ASSERT_LT(i, n);
      ++copies[i];
    }
    for (int i = 0; i < n; ++i) {
      // Systematic resampling puts floor(N w_i) or ceil(N w_i) pointers in particle i's interval.
      EXPECT_LT(std::abs(copies[i] - n * w[i]), 1.0) << "particle " << i << " u0 " << u0;
    }
    EXPECT_EQ(copies[3], 0);
    EXPECT_EQ(copies[n - 1], 0);
  }
}

TEST(SystematicResampleTest, UnbiasedOverRandomOffsets) {
  const int n = 200;
  const int trials = 4000;
  const std::vector<double> w = RandomWeights(n, 12);
  std::mt19937_64 rng(13);
  std::vector<double> mean_copies(n, 0.0);
  for (int t = 0; t < trials; ++t) {
    for (int i : SystematicResample(w, NormalSampler::Uniform(rng))) mean_copies[i] += 1.0 / trials;
  }
  // Each count is floor(N w_i) + Bernoulli(frac(N w_i)): variance <= 1/4, so the mean of `trials`
  // counts has standard deviation <= 0.5 / sqrt(trials); allow 5 of them.
  const double tolerance = 5.0 * 0.5 / std::sqrt(static_cast<double>(trials));
  for (int i = 0; i < n; ++i) EXPECT_NEAR(mean_copies[i], n * w[i], tolerance) << "particle " << i;
}

TEST(SystematicResampleTest, UnnormalisedWeightsAndSingleParticle) {
  EXPECT_EQ(SystematicResample({2.0, 0.0, 2.0}, 0.5), (std::vector<int>{0, 2, 2}));
  EXPECT_EQ(SystematicResample({5.0}, 0.3), (std::vector<int>{0}));
}

TEST(ParticleFilterConfigTest, DefaultsAreValid) {
  EXPECT_TRUE(ParticleFilterConfig{}.Validate().empty());
}

TEST(ParticleFilterConfigTest, EveryBadFieldIsReported) {
  ParticleFilterConfig c;
  c.num_particles = 0;
  c.init_std_m = -1.0;
  c.process_noise_std_m = -0.01;
  c.association_radius_m = 0.0;
  c.resample_threshold = 1.5;
  const ValidationErrors errors = c.Validate();
  EXPECT_EQ(errors.size(), 5u);
  EXPECT_TRUE(HasErrorAbout(errors, "num_particles = 0"));
  EXPECT_TRUE(HasErrorAbout(errors, "init_std_m = -1"));
  EXPECT_TRUE(HasErrorAbout(errors, "process_noise_std_m = -0.01"));
  EXPECT_TRUE(HasErrorAbout(errors, "association_radius_m = 0"));
  EXPECT_TRUE(HasErrorAbout(errors, "resample_threshold = 1.5"));
  c = ParticleFilterConfig{};
  c.process_noise_std_m = std::nan("");
  EXPECT_TRUE(HasErrorAbout(c.Validate(), "process_noise_std_m"));
}

TEST(ParticleFilterConfigTest, ConstructorRejectsInvalidConfig) {
  ParticleFilterConfig c;
  c.num_particles = 0;
  c.init_std_m = -1.0;
  const ValidationErrors errors = c.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("num_particles = 0"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("init_std_m = -1"), std::string::npos) << errors[1];
  try {
    ParticleFilter pf(c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "invalid ParticleFilterConfig:\n  " + errors[0] + "\n  " + errors[1]);
  }
}

TEST(ParticleFilterTest, InitializeAndPredictMatchTheNoiseModel) {
  ParticleFilterConfig c;
  c.num_particles = 10000;
  c.init_std_m = 0.05;
  c.process_noise_std_m = 0.1;
  c.seed = 3;
  ParticleFilter pf(c);
  pf.Initialize(Vec2(1.0, -2.0));
  pf.Predict(Vec2(0.5, 0.25));
  // Particles ~ N((1.5, -1.75), (0.05^2 + 0.1^2) I). Mean error std = sigma / sqrt(N); a sample
  // variance has relative std sqrt(2 / N) = 1.4 %; allow 5 standard deviations of each.
  const double var = 0.05 * 0.05 + 0.1 * 0.1;
  const Vec2 mean = pf.Mean();
  EXPECT_NEAR(mean.x(), 1.5, 5.0 * std::sqrt(var / c.num_particles));
  EXPECT_NEAR(mean.y(), -1.75, 5.0 * std::sqrt(var / c.num_particles));
  const Mat2 cov = pf.Covariance();
  EXPECT_NEAR(cov(0, 0), var, 5.0 * std::sqrt(2.0 / c.num_particles) * var);
  EXPECT_NEAR(cov(1, 1), var, 5.0 * std::sqrt(2.0 / c.num_particles) * var);
  EXPECT_NEAR(cov(0, 1), 0.0, 5.0 * var / std::sqrt(static_cast<double>(c.num_particles)));
}

TEST(ParticleFilterTest, SameSeedSameParticles) {
  ParticleFilterConfig c;
  c.seed = 9;
  ParticleFilter a(c), b(c);
  a.Initialize(Vec2(1, 1));
  b.Initialize(Vec2(1, 1));
  a.Predict(Vec2(0.1, 0));
  b.Predict(Vec2(0.1, 0));
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.y(), b.y());
}

ParticleFilterConfig NoResampling(int n, double init_std, std::uint64_t seed) {
  ParticleFilterConfig c;
  c.num_particles = n;
  c.init_std_m = init_std;
  c.resample_threshold = 1e-12;  // N_eff is never below 1e-12 N: weights are kept
  c.seed = seed;
  return c;
}

TEST(ParticleFilterTest, LogWeightsFollowTheMahalanobisTerm) {
  ParticleFilterConfig c = NoResampling(50, 0.2, 4);
  c.association = Association::kRadius;
  c.association_radius_m = 5.0;
  ParticleFilter pf(c);
  pf.Initialize(Vec2::Zero());
  Mat2 beacon_cov;
  beacon_cov << 0.02, 0.005, 0.005, 0.03;
  BeaconEstimate b = MakeBeacon(Vec2(5.0, 1.0), 0.0);
  b.covariance = beacon_cov;
  const Mat2 r = 0.01 * Mat2::Identity();
  const Vec2 z(5.05, 0.9);
  const CorrectionStats s = pf.Correct({z}, {b}, r);
  EXPECT_EQ(s.associated_observations, 1);
  EXPECT_EQ(s.new_beacon_observations, 0);
  EXPECT_EQ(s.resampled, 0);
  const Mat2 s_inv = (beacon_cov + r).inverse();
  for (int i = 1; i < pf.NumParticles(); ++i) {
    const Vec2 d0 = pf.Particle(0) + z - b.position;
    const Vec2 di = pf.Particle(i) + z - b.position;
    const double expected = -0.5 * di.dot(s_inv * di) + 0.5 * d0.dot(s_inv * d0);
    EXPECT_NEAR(pf.log_weights()[i] - pf.log_weights()[0], expected, 1e-9);
  }
  EXPECT_NEAR(LogSumExp(pf.log_weights()), 0.0, 1e-12);
  // N_eff = 1 / sum w^2 of the reported weights.
  double sum_w2 = 0.0;
  for (double w : pf.Weights()) sum_w2 += w * w;
  EXPECT_NEAR(s.n_eff, 1.0 / sum_w2, 1e-9);
}

TEST(ParticleFilterTest, WeightedMeanMatchesTheGaussianPosterior) {
  // Prior N(0, 0.2^2 I); a beacon known exactly at (5, 0) seen at z = (5.1, 0) with
  // R = 0.1^2 I: the likelihood in p is N(p; (-0.1, 0), R), so the posterior mean is
  // 0.04 * (-0.1) / 0.05 = -0.08 and its variance 0.04 * 0.01 / 0.05 = 0.008 per axis.
  ParticleFilterConfig c = NoResampling(20000, 0.2, 5);
  c.association = Association::kRadius;
  c.association_radius_m = 10.0;  // no truncation of the likelihood
  ParticleFilter pf(c);
  pf.Initialize(Vec2::Zero());
  const CorrectionStats s =
      pf.Correct({Vec2(5.1, 0.0)}, {MakeBeacon(Vec2(5.0, 0.0), 0.0)}, 0.01 * Mat2::Identity());
  // Importance-sampling error of the mean ~ sqrt(var_post / N_eff); allow 5 of them.
  const double tol = 5.0 * std::sqrt(0.008 / s.n_eff);
  EXPECT_NEAR(pf.Mean().x(), -0.08, tol);
  EXPECT_NEAR(pf.Mean().y(), 0.0, tol);
  // Weighted variance: relative error ~ sqrt(2 / N_eff).
  EXPECT_NEAR(pf.Covariance()(0, 0), 0.008, 5.0 * std::sqrt(2.0 / s.n_eff) * 0.008);
}

TEST(ParticleFilterTest, ParticleThatCannotAssociateGetsMinusInfinity) {
  ParticleFilterConfig c = NoResampling(500, 0.5, 6);
  c.association = Association::kRadius;
  c.association_radius_m = 0.3;
  ParticleFilter pf(c);
  pf.Initialize(Vec2::Zero());
  const BeaconEstimate b = MakeBeacon(Vec2(3.0, 0.0), 0.01);
  const Vec2 z(3.0, 0.0);
  pf.Correct({z}, {b}, 0.01 * Mat2::Identity());
  int inside = 0;
  for (int i = 0; i < pf.NumParticles(); ++i) {
    const bool in_radius = (pf.Particle(i) + z - b.position).norm() <= 0.3;
    inside += in_radius;
    if (in_radius) {
      EXPECT_TRUE(std::isfinite(pf.log_weights()[i]));
    } else {
      EXPECT_EQ(pf.log_weights()[i], -kInf);
    }
  }
  EXPECT_GT(inside, 0);
  EXPECT_LT(inside, pf.NumParticles());
  EXPECT_TRUE(pf.Mean().allFinite());
}

TEST(ParticleFilterTest, ObservationNobodyCanAssociateIsANewBeaconAndDoesNotWeight) {
  ParticleFilter pf(NoResampling(100, 0.05, 7));
  pf.Initialize(Vec2::Zero());
  const std::vector<double> before = pf.log_weights();
  const CorrectionStats s = pf.Correct({Vec2(10.0, 0.0), Vec2(0.0, -7.0)},
                                       {MakeBeacon(Vec2(3.0, 3.0), 0.01)}, 0.01 * Mat2::Identity());
  EXPECT_EQ(s.associated_observations, 0);
  EXPECT_EQ(s.new_beacon_observations, 2);
  EXPECT_EQ(pf.log_weights(), before);
  // With no map at all every observation is new.
  EXPECT_EQ(pf.Correct({Vec2(1.0, 0.0)}, {}, 0.01 * Mat2::Identity()).new_beacon_observations, 1);
}

TEST(ParticleFilterTest, AllWeightsMinusInfinitySkipsTheCorrection) {
  // Observation 1 is associable only near p = (0, 0), observation 2 only near p = (1, 0): no
  // particle can associate both, so every particle gets -inf.
  ParticleFilterConfig c;
  c.num_particles = 400;
  c.init_std_m = 1.0;
  c.association = Association::kRadius;
  c.association_radius_m = 0.2;
  c.resample = ParticleFilterConfig::Resample::kAlways;
  c.seed = 8;
  ParticleFilter pf(c);
  pf.Initialize(Vec2(0.5, 0.0));
  const std::vector<double> x = pf.x();
  const std::vector<double> lw = pf.log_weights();
  const CorrectionStats s =
      pf.Correct({Vec2(5.0, 0.0), Vec2(-1.0, 5.0)},
                 {MakeBeacon(Vec2(5.0, 0.0), 0.01), MakeBeacon(Vec2(0.0, 5.0), 0.01)},
                 0.01 * Mat2::Identity());
  EXPECT_EQ(s.associated_observations, 2);
  EXPECT_EQ(s.degenerate_corrections, 1);
  EXPECT_EQ(s.resampled, 0);
  EXPECT_EQ(pf.x(), x);
  EXPECT_EQ(pf.log_weights(), lw);
}

TEST(ParticleFilterTest, AlwaysResampleGivesUniformWeightsAndRecordsAncestors) {
  ParticleFilterConfig c;
  c.num_particles = 300;
  c.init_std_m = 0.3;
  c.resample = ParticleFilterConfig::Resample::kAlways;
  c.seed = 10;
  ParticleFilter pf(c);
  pf.Initialize(Vec2::Zero());
  const std::vector<double> x_before = pf.x();
  const std::uint64_t count = pf.resample_count();
  const CorrectionStats s =
      pf.Correct({Vec2(2.0, 0.0)}, {MakeBeacon(Vec2(2.0, 0.0), 0.001)}, 0.001 * Mat2::Identity());
  EXPECT_EQ(s.resampled, 1);
  EXPECT_EQ(pf.resample_count(), count + 1);
  for (int i = 0; i < pf.NumParticles(); ++i) {
    EXPECT_NEAR(pf.log_weights()[i], -std::log(300.0), 1e-12);
    EXPECT_EQ(pf.x()[i], x_before[pf.Ancestors()[i]]);
  }
}

TEST(ParticleFilterTest, AdaptiveResamplesOnlyBelowThreshold) {
  ParticleFilterConfig c;
  c.num_particles = 500;
  c.init_std_m = 0.05;
  c.seed = 11;
  ParticleFilter pf(c);
  pf.Initialize(Vec2::Zero());
  // A weak observation (S large against the cloud spread) leaves N_eff near N: no resampling.
  CorrectionStats s =
      pf.Correct({Vec2(2.0, 0.0)}, {MakeBeacon(Vec2(2.0, 0.0), 1.0)}, Mat2::Identity());
  EXPECT_GT(s.n_eff, 0.5 * c.num_particles);
  EXPECT_EQ(s.resampled, 0);
  // A sharp one collapses the weights: resampled.
  s = pf.Correct({Vec2(2.0, 0.0)}, {MakeBeacon(Vec2(2.0, 0.0), 1e-5)}, 1e-5 * Mat2::Identity());
  EXPECT_LT(s.n_eff, 0.5 * c.num_particles);
  EXPECT_EQ(s.resampled, 1);
}

TEST(ParticleFilterTest, NearestOfSeveralCandidateBeaconsIsUsed) {
  ParticleFilterConfig c = NoResampling(20, 0.0, 12);  // all particles at the start
  c.association = Association::kRadius;
  c.association_radius_m = 2.0;
  ParticleFilter pf(c);
  pf.Initialize(Vec2::Zero());
  pf.Predict(Vec2::Zero());  // spread by process noise 0.01
  const BeaconSet beacons = {MakeBeacon(Vec2(4.0, 0.0), 0.01), MakeBeacon(Vec2(5.5, 0.0), 0.04)};
  const Vec2 z(5.2, 0.0);  // nearer to the second beacon for every particle
  pf.Correct({z}, beacons, 0.01 * Mat2::Identity());
  const Mat2 s_inv = (beacons[1].covariance + 0.01 * Mat2::Identity()).inverse();
  for (int i = 1; i < pf.NumParticles(); ++i) {
    const Vec2 d0 = pf.Particle(0) + z - beacons[1].position;
    const Vec2 di = pf.Particle(i) + z - beacons[1].position;
    EXPECT_NEAR(pf.log_weights()[i] - pf.log_weights()[0],
                -0.5 * di.dot(s_inv * di) + 0.5 * d0.dot(s_inv * d0), 1e-9);
  }
}

TEST(ParticleFilterTest, ManyObservationsMatchThePerParticleSum) {
  // Observations of five beacons: four reached by every particle (summed into one quadratic form
  // about the cloud centre), one within reach of some particles only (weighted per particle, -inf
  // for the others), one of a beacon nobody reaches (new). The log-weights must equal the direct
  // per-particle sum of -0.5 d^T S^-1 d over the associated observations.
  ParticleFilterConfig c = NoResampling(400, 0.3, 13);
  c.association = Association::kRadius;
  c.association_radius_m = 1.5;
  ParticleFilter pf(c);
  pf.Initialize(Vec2(10.0, -20.0));
  Mat2 tilted;
  tilted << 0.03, 0.01, 0.01, 0.02;
  BeaconSet beacons;
  for (int j = 0; j < 4; ++j)
    beacons.push_back(MakeBeacon(Vec2(10.0 + 3.0 * j, -15.0), 0.01 * (j + 1)));
  beacons[2].covariance = tilted;
  beacons.push_back(MakeBeacon(Vec2(30.0, -20.0), 0.02));
  std::vector<Vec2> obs;
  for (int j = 0; j < 4; ++j)
    obs.push_back(beacons[j].position - Vec2(10.0, -20.0) + Vec2(0.05 * j, -0.03));
  obs.push_back(Vec2(21.3, 0.0));  // beacon 4 lies 1.3 m beyond the mean prediction q = (31.3, -20)
  obs.push_back(Vec2(-40.0, 0.0));
  const Mat2 r = 0.01 * Mat2::Identity();
  const std::vector<double> before = pf.log_weights();
  const CorrectionStats s = pf.Correct(obs, beacons, r);
  EXPECT_EQ(s.associated_observations, 5);
  EXPECT_EQ(s.new_beacon_observations, 1);
  std::vector<double> expected(pf.NumParticles(), 0.0);
  int partial = 0;
  for (int i = 0; i < pf.NumParticles(); ++i) {
    for (int o = 0; o < 5; ++o) {
      const Vec2 d = pf.Particle(i) + obs[o] - beacons[o].position;
      if (d.norm() > c.association_radius_m) {
        expected[i] = -kInf;
        continue;
      }
      expected[i] += -0.5 * d.dot((beacons[o].covariance + r).inverse() * d);
    }
    partial += expected[i] == -kInf;
  }
  EXPECT_GT(partial, 0);
  EXPECT_LT(partial, pf.NumParticles());
  int ref = 0;
  while (expected[ref] == -kInf) ++ref;
  for (int i = 0; i < pf.NumParticles(); ++i) {
    if (expected[i] == -kInf) {
      EXPECT_EQ(pf.log_weights()[i], -kInf) << "particle " << i;
    } else {
      // Log-weights of order 100 here; the two sums round differently at ~1e-13 of that.
      EXPECT_NEAR(pf.log_weights()[i] - pf.log_weights()[ref],
                  (before[i] + expected[i]) - (before[ref] + expected[ref]), 1e-9)
          << "particle " << i;
    }
  }
}

TEST(SystematicResampleTest, IntoBufferMatchesAndZeroWeightsAreNeverPicked) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial * 37;
    std::vector<double> w(n);
    for (double& e : w) e = NormalSampler::Uniform(rng) < 0.3 ? 0.0 : NormalSampler::Uniform(rng);
    w[0] = 0.0;
    w[n - 1] = n > 1 ? 0.0 : 1.0;
    if (n > 2) w[n / 2] = 1.0;
    const double u0 = NormalSampler::Uniform(rng);
    std::vector<int> into(n + 1, -1);
    SystematicResampleInto(w.data(), n, u0, into.data());
    into.resize(n);
    const std::vector<int> vec = SystematicResample(w, u0);
    EXPECT_EQ(into, vec) << "n = " << n;
    for (int k = 0; k < n; ++k) {
      EXPECT_GT(w[vec[k]], 0.0) << "n = " << n << ", pointer " << k;
      if (k > 0) {
        EXPECT_GE(vec[k], vec[k - 1]);
      }
    }
  }
}

}  // namespace
}  // namespace entropy_explorer::localization
