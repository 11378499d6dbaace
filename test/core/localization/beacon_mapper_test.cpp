#include "entropy_explorer/core/localization/beacon_mapper.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "entropy_explorer/core/localization/fast_slam.h"
#include "entropy_explorer/core/localization/hybrid_beacon_mapper.h"
#include "entropy_explorer/core/localization/kalman_beacon_mapper.h"
#include "entropy_explorer/core/localization/particle_beacon_mapper.h"

namespace entropy_explorer::localization {
namespace {

Mat2 Diag(double a, double b) {
  Mat2 m = Mat2::Zero();
  m(0, 0) = a;
  m(1, 1) = b;
  return m;
}

// The report's mapper: radius association, every beacon confirmed at once, no merging.
BeaconMapperConfig ReportConfig() {
  BeaconMapperConfig config;
  config.association = Association::kRadius;
  config.confirm_observations = 1;
  config.tentative_timeout_steps = 0;
  config.merge_chi2 = 0.0;
  return config;
}

TEST(FuseGaussiansTest, DiagonalHandComputation) {
  // Information: diag(25, 100) + diag(50, 25) = diag(75, 125).
  // x = (25 * 1.0 + 50 * 1.3) / 75 = 1.2; y = (100 * 2.0 + 25 * 1.8) / 125 = 1.96.
  Vec2 p;
  Mat2 cov;
  FuseGaussians(Vec2(1.0, 2.0), Diag(0.04, 0.01), Vec2(1.3, 1.8), Diag(0.02, 0.04), &p, &cov);
  EXPECT_NEAR(p.x(), 1.2, 1e-12);
  EXPECT_NEAR(p.y(), 1.96, 1e-12);
  EXPECT_NEAR(cov(0, 0), 1.0 / 75.0, 1e-12);
  EXPECT_NEAR(cov(1, 1), 1.0 / 125.0, 1e-12);
  EXPECT_NEAR(cov(0, 1), 0.0, 1e-15);
}

TEST(FuseGaussiansTest, FullCovariancesMatchTheKalmanGainForm) {
  // The information form equals p1 + P1 (P1 + P2)^-1 (p2 - p1), P1 - P1 (P1 + P2)^-1 P1.
  Mat2 c1, c2;
  c1 << 0.05, 0.02, 0.02, 0.03;
  c2 << 0.02, -0.01, -0.01, 0.04;
  const Vec2 p1(3.0, -1.0), p2(3.4, -0.7);
  Vec2 p;
  Mat2 cov;
  FuseGaussians(p1, c1, p2, c2, &p, &cov);
  const Mat2 k = c1 * (c1 + c2).inverse();
  EXPECT_TRUE(p.isApprox(p1 + k * (p2 - p1), 1e-12));
  EXPECT_TRUE(cov.isApprox(c1 - k * c1, 1e-12));
}

TEST(KalmanBeaconMapperTest, NewBeaconThenFusionByHand) {
  BeaconMapperConfig config = ReportConfig();
  KalmanBeaconMapper mapper(config);
  const Mat2 r = Diag(0.01, 0.01);
  // New beacon at p̂ + z = (1, 2), P_o = C + R = diag(0.04, 0.01).
  mapper.UpdateFromEstimate({Vec2(1.0, 2.0)}, Vec2::Zero(), Diag(0.03, 0.0), r);
  ASSERT_EQ(mapper.Beacons().size(), 1u);
  EXPECT_TRUE(mapper.Beacons()[0].covariance.isApprox(Diag(0.04, 0.01)));
  // Second observation p_o = (1.3, 1.8), P_o = diag(0.02, 0.04): the hand computation above.
  mapper.UpdateFromEstimate({Vec2(1.3, 1.8)}, Vec2::Zero(), Diag(0.01, 0.03), r);
  const BeaconSet beacons = mapper.Beacons();
  ASSERT_EQ(beacons.size(), 1u);
  EXPECT_NEAR(beacons[0].position.x(), 1.2, 1e-12);
  EXPECT_NEAR(beacons[0].position.y(), 1.96, 1e-12);
  EXPECT_NEAR(beacons[0].covariance(0, 0), 1.0 / 75.0, 1e-12);
  EXPECT_NEAR(beacons[0].covariance(1, 1), 1.0 / 125.0, 1e-12);
  EXPECT_EQ(beacons[0].observation_count, 2);
}

TEST(KalmanBeaconMapperTest, FartherThanTheRadiusIsANewBeaconAndTheNearestIsFused) {
  BeaconMapperConfig config = ReportConfig();
  config.association_radius_m = 1.0;
  KalmanBeaconMapper mapper(config);
  const Mat2 r = Diag(0.01, 0.01);
  mapper.UpdateFromEstimate({Vec2(0.0, 0.0), Vec2(1.5, 0.0)}, Vec2::Zero(), Mat2::Zero(), r);
  ASSERT_EQ(mapper.Beacons().size(), 2u);
  // 0.9 from beacon 1, 0.6 from beacon 0 (both within r_b): the nearest takes it.
  mapper.UpdateFromEstimate({Vec2(0.6, 0.0)}, Vec2::Zero(), Mat2::Zero(), r);
  // 1.01 from beacon 1 and 2.51 from beacon 0: new.
  mapper.UpdateFromEstimate({Vec2(2.51, 0.0)}, Vec2::Zero(), Mat2::Zero(), r);
  const BeaconSet b = mapper.Beacons();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].observation_count, 2);
  EXPECT_NEAR(b[0].position.x(), 0.3, 1e-12);
  EXPECT_EQ(b[1].observation_count, 1);
  EXPECT_EQ(b[2].id, 2);
}

ParticleFilter Cloud(int n, double std_m, std::uint64_t seed) {
  ParticleFilterConfig c;
  c.num_particles = n;
  c.init_std_m = std_m;
  c.seed = seed;
  ParticleFilter pf(c);
  pf.Initialize(Vec2::Zero());
  return pf;
}

TEST(ParticleBeaconMapperTest, ClusterVotingPicksTheRightBeaconAndCreatesNewOnes) {
  const ParticleFilter pf = Cloud(1000, 0.05, 1);
  ParticleBeaconMapper mapper(ReportConfig());
  const Mat2 r = Diag(0.01, 0.01);
  mapper.Update({Vec2(3.0, 0.0), Vec2(3.0, 1.6)}, pf, r);
  ASSERT_EQ(mapper.Beacons().size(), 2u);
  // The cluster's mean and (1/n) covariance are the cloud's, shifted by z.
  const BeaconSet first = mapper.Beacons();
  EXPECT_TRUE(first[0].position.isApprox(pf.Mean() + Vec2(3.0, 0.0), 1e-9));
  EXPECT_TRUE(first[0].covariance.isApprox(pf.Covariance(), 1e-6));
  EXPECT_EQ(mapper.StoredPoints(0), 1000);

  // Cluster centred at (3, 0.7): a point votes for beacon 1 only when its y > 0.8 (a 2-sigma
  // tail of the cloud, ~2 %), so beacon 0 wins with ~98 % of the votes.
  mapper.Update({Vec2(3.0, 0.7)}, pf, r);
  BeaconSet b = mapper.Beacons();
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].observation_count, 2);
  EXPECT_EQ(b[1].observation_count, 1);
  EXPECT_EQ(mapper.StoredPoints(0), 2000);
  EXPECT_NEAR(b[0].position.y(), 0.35, 0.01);

  // Centred 1.15 m (3 cloud sigmas beyond r_b) from every beacon: almost no votes -> new beacon.
  mapper.Update({Vec2(3.0 + 0.35, -1.15)}, pf, r);
  b = mapper.Beacons();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[2].id, 2);
  EXPECT_NEAR(b[2].position.y(), -1.15, 0.01);
}

TEST(ParticleBeaconMapperTest, ReservoirIsBoundedAndUniform) {
  const ParticleFilter pf = Cloud(1000, 0.05, 2);
  BeaconMapperConfig config = ReportConfig();
  config.reservoir_size = 4096;
  ParticleBeaconMapper mapper(config);
  const Mat2 r = Diag(0.01, 0.01);
  for (int k = 0; k < 10; ++k) mapper.Update({Vec2(k % 2 ? 3.2 : 3.0, 0.0)}, pf, r);
  const BeaconSet b = mapper.Beacons();
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].observation_count, 10);
  EXPECT_EQ(mapper.StoredPoints(0), 4096);
  // All 10000 points have mean x = 3.1 + cloud mean; a uniform sample of 4096 of them without
  // replacement has std sqrt(var / 4096 * (1 - 4096 / 10000)), var = 0.1^2 + 0.05^2; allow 5.
  const double var = 0.01 + 0.0025;
  const double tol = 5.0 * std::sqrt(var / 4096.0 * (1.0 - 0.4096));
  EXPECT_NEAR(b[0].position.x(), 3.1 + pf.Mean().x(), tol);
  // Covariance of the mixture: 0.1^2 between clusters + the cloud's own variance.
  EXPECT_NEAR(b[0].covariance(0, 0), 0.01 + pf.Covariance()(0, 0), 0.1 * var);
}

TEST(ParticleBeaconMapperTest, SameSeedSameMap) {
  const ParticleFilter pf = Cloud(1000, 0.05, 3);
  BeaconMapperConfig config = ReportConfig();
  config.reservoir_size = 500;
  config.seed = 4;
  ParticleBeaconMapper a(config), b(config);
  for (int k = 0; k < 5; ++k) {
    a.Update({Vec2(1.0 + 0.01 * k, 0.0)}, pf, Diag(0.01, 0.01));
    b.Update({Vec2(1.0 + 0.01 * k, 0.0)}, pf, Diag(0.01, 0.01));
  }
  EXPECT_EQ(a.Beacons()[0].position, b.Beacons()[0].position);
  EXPECT_EQ(a.Beacons()[0].covariance, b.Beacons()[0].covariance);
}

TEST(HybridBeaconMapperTest, SwitchesToKalmanFusionAfterNSwitchObservations) {
  const ParticleFilter pf = Cloud(1000, 0.05, 5);
  BeaconMapperConfig config = ReportConfig();
  config.hybrid_switch_count = 3;
  HybridBeaconMapper mapper(config);
  const Mat2 r = Diag(0.01, 0.01);
  mapper.Update({Vec2(2.0, 0.0)}, pf, r);
  mapper.Update({Vec2(2.1, 0.0)}, pf, r);
  EXPECT_EQ(mapper.StoredPoints(0), 2000);
  mapper.Update({Vec2(2.05, 0.0)}, pf, r);  // third: the cluster is frozen, points dropped
  EXPECT_EQ(mapper.StoredPoints(0), 0);
  const BeaconEstimate frozen = mapper.Beacons()[0];
  EXPECT_EQ(frozen.observation_count, 3);
  EXPECT_NEAR(frozen.position.x(), 2.05 + pf.Mean().x(), 1e-9);

  mapper.Update({Vec2(2.3, 0.1)}, pf, r);  // fourth: Kalman fusion from the cluster estimate
  Vec2 p;
  Mat2 cov;
  FuseGaussians(frozen.position, frozen.covariance, pf.Mean() + Vec2(2.3, 0.1), pf.Covariance() + r,
                &p, &cov);
  const BeaconEstimate fused = mapper.Beacons()[0];
  EXPECT_TRUE(fused.position.isApprox(p, 1e-12));
  EXPECT_TRUE(fused.covariance.isApprox(cov, 1e-12));
  EXPECT_EQ(fused.observation_count, 4);
}

TEST(BeaconMapperTypeTest, EveryNameParsesToItsTypeAndBack) {
  const std::vector<std::pair<std::string, BeaconMapperType>> names = {
      {"kalman", BeaconMapperType::kKalman},
      {"particle", BeaconMapperType::kParticle},
      {"hybrid", BeaconMapperType::kHybrid},
      {"fastslam", BeaconMapperType::kFastSlam}};
  for (const auto& [name, type] : names) {
    EXPECT_EQ(ParseBeaconMapperType(name), type) << name;
    EXPECT_EQ(ToString(type), name);
  }
}

TEST(BeaconMapperTypeTest, UnknownNamesAreRejected) {
  for (const std::string name : {"ekf", "magic", "", "Kalman", "fastslam ", "unknown"}) {
    EXPECT_EQ(ParseBeaconMapperType(name), std::nullopt) << "'" << name << "'";
  }
}

TEST(BeaconMapperFactoryTest, MakesEveryType) {
  BeaconMapperConfig config;
  config.type = BeaconMapperType::kKalman;
  EXPECT_NE(dynamic_cast<KalmanBeaconMapper*>(MakeBeaconMapper(config).get()), nullptr);
  config.type = BeaconMapperType::kParticle;
  auto particle = MakeBeaconMapper(config);
  EXPECT_NE(dynamic_cast<ParticleBeaconMapper*>(particle.get()), nullptr);
  EXPECT_EQ(dynamic_cast<HybridBeaconMapper*>(particle.get()), nullptr);
  config.type = BeaconMapperType::kHybrid;
  EXPECT_NE(dynamic_cast<HybridBeaconMapper*>(MakeBeaconMapper(config).get()), nullptr);
  config.type = BeaconMapperType::kFastSlam;
  EXPECT_NE(dynamic_cast<FastSlam*>(MakeBeaconMapper(config).get()), nullptr);
}

TEST(BeaconMapperFactoryTest, BadFieldsAreReported) {
  BeaconMapperConfig config;
  config.association_radius_m = -1.0;
  config.reservoir_size = 0;
  config.vote_fraction = 0.0;
  config.hybrid_switch_count = 0;
  config.fastslam_gate_chi2 = std::nan("");
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_NE(errors[0].find("association_radius_m = -1"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("reservoir_size = 0"), std::string::npos);
  EXPECT_NE(errors[2].find("vote_fraction = 0"), std::string::npos);
  EXPECT_NE(errors[3].find("hybrid_switch_count = 0"), std::string::npos);
  EXPECT_NE(errors[4].find("fastslam_gate_chi2"), std::string::npos);
  config = BeaconMapperConfig{};
  config.fastslam_new_landmark_chi2 = 5.0;
  ASSERT_EQ(config.Validate().size(), 1u);
  EXPECT_NE(config.Validate()[0].find("fastslam_new_landmark_chi2 = 5: must be finite and >= "
                                      "fastslam_gate_chi2"),
            std::string::npos);
}

// What `make()` throws as std::invalid_argument, or "" when it does not throw.
template <typename Make>
std::string ConstructionError(Make make) {
  try {
    make();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BeaconMapperFactoryTest, EveryMapperListsEveryErrorOnItsOwnLine) {
  BeaconMapperConfig config;
  config.reservoir_size = 0;
  config.fastslam_new_landmark_chi2 = 5.0;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 2u);
  const std::string expected = "invalid BeaconMapperConfig:\n  " + errors[0] + "\n  " + errors[1];
  EXPECT_NE(errors[0].find("reservoir_size = 0"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("fastslam_new_landmark_chi2 = 5"), std::string::npos) << errors[1];
  for (BeaconMapperType type : {BeaconMapperType::kKalman, BeaconMapperType::kParticle,
                                BeaconMapperType::kHybrid, BeaconMapperType::kFastSlam}) {
    config.type = type;
    EXPECT_EQ(ConstructionError([&] { MakeBeaconMapper(config); }), expected) << ToString(type);
  }
  EXPECT_EQ(ConstructionError([&] { KalmanBeaconMapper m(config); }), expected);
  EXPECT_EQ(ConstructionError([&] { ParticleBeaconMapper m(config); }), expected);
  EXPECT_EQ(ConstructionError([&] { HybridBeaconMapper m(config); }), expected);
  EXPECT_EQ(ConstructionError([&] { FastSlam m(ParticleFilterConfig{}, config); }),
            "invalid FastSlam config:\n  " + errors[0] + "\n  " + errors[1]);
}

}  // namespace
}  // namespace entropy_explorer::localization
