#include "entropy_explorer/core/localization/beacon_association.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <memory>
#include <string>

#include "entropy_explorer/core/localization/beacon_mapper.h"
#include "entropy_explorer/core/localization/kalman_beacon_mapper.h"
#include "entropy_explorer/core/localization/particle_filter.h"

namespace entropy_explorer::localization {
namespace {

constexpr double kGate = 9.21;

BeaconEstimate Beacon(const Vec2& p, double var, int count = 5) {
  BeaconEstimate b;
  b.position = p;
  b.covariance = var * Mat2::Identity();
  b.observation_count = count;
  return b;
}

TEST(AssociationTest, ParseAndNameEveryMode) {
  EXPECT_EQ(ParseAssociation("radius"), Association::kRadius);
  EXPECT_EQ(ParseAssociation("mahalanobis"), Association::kMahalanobis);
  EXPECT_FALSE(ParseAssociation("nearest").has_value());
  EXPECT_STREQ(ToString(Association::kRadius), "radius");
  EXPECT_STREQ(ToString(Association::kMahalanobis), "mahalanobis");
}

TEST(AssociationTest, SquaredMahalanobisByHandAndSingularIsInfinite) {
  Mat2 s;
  s << 0.04, 0.0, 0.0, 0.01;
  EXPECT_NEAR(SquaredMahalanobis(Vec2(0.2, 0.1), s), 1.0 + 1.0, 1e-12);
  s << 0.02, 0.01, 0.01, 0.02;  // inverse (1 / 3e-4) [0.02 -0.01; -0.01 0.02]
  EXPECT_NEAR(SquaredMahalanobis(Vec2(0.1, 0.0), s), 0.02 * 0.01 / 3e-4, 1e-12);
  EXPECT_TRUE(std::isinf(SquaredMahalanobis(Vec2(0.1, 0.0), Mat2::Zero())));
}

TEST(AssociationTest, GreedyAssignsEachBeaconOnceNearestFirstAndBreaksTiesByIndex) {
  // Observations 0 and 1 both want beacon 0; 1 is nearer, so 0 falls back to beacon 1.
  std::vector<AssociationCandidate> c = {{0, 0, 2.0}, {1, 0, 1.0}, {0, 1, 3.0}, {2, 1, 5.0}};
  EXPECT_EQ(AssignGreedy(&c, 3), (std::vector<int>{1, 0, -1}));
  // Equal costs: the lower observation index, then the lower beacon index, wins.
  c = {{1, 0, 1.0}, {0, 1, 1.0}, {0, 0, 1.0}};
  EXPECT_EQ(AssignGreedy(&c, 2), (std::vector<int>{0, -1}));
}

TEST(AssociationTest, GateAcceptsAtTheChiSquareBoundaryAndRejectsJustBeyond) {
  // S = obs_cov + P_b = 0.02 I: d^2 = |d|^2 / 0.02 <= 9.21 <=> |d| <= 0.42918 m.
  const BeaconSet beacons = {Beacon(Vec2(5.0, 0.0), 0.01)};
  const Mat2 obs_cov = 0.01 * Mat2::Identity();
  const double edge = std::sqrt(kGate * 0.02);
  EXPECT_EQ(AssociateGated({Vec2(5.0 + edge * (1 - 1e-9), 0.0)}, obs_cov, beacons, kGate, kGate,
                           false),
            std::vector<int>{0});
  EXPECT_EQ(AssociateGated({Vec2(5.0, edge * (1 + 1e-9))}, obs_cov, beacons, kGate, kGate, false),
            std::vector<int>{kNewBeacon});
  // Between the gate and new_beacon_chi2: ambiguous.
  EXPECT_EQ(AssociateGated({Vec2(5.0, edge * 1.5)}, obs_cov, beacons, kGate, 40.0, false),
            std::vector<int>{kAmbiguous});
  // The gate widens with the observation's covariance: the same 0.6 m passes when C is large.
  EXPECT_EQ(AssociateGated({Vec2(5.6, 0.0)}, 0.1 * Mat2::Identity(), beacons, kGate, 40.0, false),
            std::vector<int>{0});
}

TEST(AssociationTest, TwoObservationsNearOneBeaconTakeItOnce) {
  // Both pass the gate of the only beacon; the nearer takes it, the other is a different beacon
  // (not ambiguous: its only candidate is taken).
  const BeaconSet beacons = {Beacon(Vec2(5.0, 0.0), 0.01)};
  const Mat2 obs_cov = 0.01 * Mat2::Identity();
  EXPECT_EQ(AssociateGated({Vec2(5.2, 0.0), Vec2(5.05, 0.0)}, obs_cov, beacons, kGate, 40.0, false),
            (std::vector<int>{kNewBeacon, 0}));
}

TEST(AssociationTest, TentativeBeaconsAreSkippedWhenAskedTo) {
  BeaconSet beacons = {Beacon(Vec2(5.0, 0.0), 0.01)};
  beacons[0].confirmed = false;
  const Mat2 obs_cov = 0.01 * Mat2::Identity();
  EXPECT_EQ(AssociateGated({Vec2(5.0, 0.0)}, obs_cov, beacons, kGate, kGate, true),
            std::vector<int>{kNewBeacon});
  EXPECT_EQ(AssociateGated({Vec2(5.0, 0.0)}, obs_cov, beacons, kGate, kGate, false),
            std::vector<int>{0});
}

TEST(AssociationTest, ConfirmedBeaconsKeepsOrderAndDropsTentativeOnes) {
  BeaconSet b = {Beacon(Vec2(0.0, 0.0), 0.01), Beacon(Vec2(1.0, 0.0), 0.01),
                 Beacon(Vec2(2.0, 0.0), 0.01)};
  b[1].confirmed = false;
  const BeaconSet c = ConfirmedBeacons(b);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].position, Vec2(0.0, 0.0));
  EXPECT_EQ(c[1].position, Vec2(2.0, 0.0));
}

TEST(AssociationTest, FindMergesPairsAgreeingConfirmedBeaconsButNotOnesSeenTogether) {
  // 0 and 1: d^2 = 0.09 / 0.04 = 2.25; 2 is far; 3 agrees with 0 but is tentative.
  BeaconSet b = {Beacon(Vec2(0.0, 0.0), 0.02, 3), Beacon(Vec2(0.3, 0.0), 0.02, 7),
                 Beacon(Vec2(3.0, 0.0), 0.02), Beacon(Vec2(0.0, 0.1), 0.02, 1)};
  b[3].confirmed = false;
  using Pairs = std::vector<std::pair<int, int>>;
  EXPECT_EQ(FindMerges(b, {0}, 4.0), (Pairs{{1, 0}}));  // the one with more looks is kept
  EXPECT_EQ(FindMerges(b, {0}, 2.0), Pairs{});
  EXPECT_EQ(FindMerges(b, {0, 1}, 4.0), Pairs{});  // observed in the same step
  EXPECT_EQ(FindMerges(b, {2}, 4.0), Pairs{});
  EXPECT_EQ(FindMerges(b, {0}, 0.0), Pairs{});  // merging off
}

ParticleFilter Cloud(double std_m, std::uint64_t seed) {
  ParticleFilterConfig c;
  c.num_particles = 1000;
  c.init_std_m = std_m;
  c.seed = seed;
  ParticleFilter pf(c);
  pf.Initialize(Vec2::Zero());
  return pf;
}

// The mappers with a particle filter behind them, checked through the BeaconMapper interface.
class MapperAssociationTest : public ::testing::TestWithParam<BeaconMapperType> {
 protected:
  BeaconMapperConfig Config() const {
    BeaconMapperConfig c;
    c.type = GetParam();
    return c;
  }
  const Mat2 r_ = 0.01 * Mat2::Identity();
};

TEST_P(MapperAssociationTest, NewBeaconIsTentativeUntilConfirmObservations) {
  BeaconMapperConfig config = Config();
  config.confirm_observations = 3;
  auto mapper = MakeBeaconMapper(config);
  const ParticleFilter pf = Cloud(0.05, 1);
  for (int k = 1; k <= 4; ++k) {
    mapper->Update({Vec2(3.0, 0.0)}, pf, r_);
    const BeaconSet b = mapper->Beacons();
    ASSERT_EQ(b.size(), 1u) << k;
    EXPECT_EQ(b[0].observation_count, k);
    EXPECT_EQ(b[0].confirmed, k >= 3) << k;
  }
}

TEST_P(MapperAssociationTest, OneOffOutlierIsNeverConfirmedAndIsDropped) {
  BeaconMapperConfig config = Config();
  config.confirm_observations = 3;
  config.tentative_timeout_steps = 5;
  auto mapper = MakeBeaconMapper(config);
  const ParticleFilter pf = Cloud(0.05, 2);
  mapper->Update({Vec2(3.0, 0.0), Vec2(-2.0, 4.0)}, pf, r_);  // the second is seen once only
  for (int k = 2; k <= 12; ++k) {
    mapper->Update(k % 3 ? std::vector<Vec2>{Vec2(3.0, 0.0)} : std::vector<Vec2>{}, pf, r_);
    const BeaconSet b = mapper->Beacons();
    for (const BeaconEstimate& e : b) {
      if ((e.position - Vec2(-2.0, 4.0)).norm() < 1.0) {
        EXPECT_FALSE(e.confirmed) << k;
      }
    }
    // Unseen in steps 2..6: dropped at step 6.
    EXPECT_EQ(b.size(), k < 6 ? 2u : 1u) << k;
  }
}

TEST_P(MapperAssociationTest, TwoObservationsNearOneBeaconInOneStepAreTwoBeacons) {
  BeaconMapperConfig config = Config();
  config.confirm_observations = 1;
  auto mapper = MakeBeaconMapper(config);
  const ParticleFilter pf = Cloud(0.05, 3);
  mapper->Update({Vec2(3.0, 0.0)}, pf, r_);
  mapper->Update({Vec2(3.0, 0.0)}, pf, r_);
  // Both within the gate of the beacon (S ~ 0.0175 I: 0.40 m); the nearer one takes it.
  mapper->Update({Vec2(3.25, 0.0), Vec2(3.05, 0.0)}, pf, r_);
  BeaconSet b = mapper->Beacons();
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].observation_count, 3);
  EXPECT_EQ(b[1].observation_count, 1);
  EXPECT_NEAR(b[1].position.x(), pf.Mean().x() + 3.25, 1e-9);

  // The report's radius rule fuses both into the one beacon.
  config.association = Association::kRadius;
  mapper = MakeBeaconMapper(config);
  mapper->Update({Vec2(3.0, 0.0)}, pf, r_);
  mapper->Update({Vec2(3.25, 0.0), Vec2(3.05, 0.0)}, pf, r_);
  b = mapper->Beacons();
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].observation_count, 3);
}

TEST_P(MapperAssociationTest, GateBoundaryDecidesFusionOrANewBeacon) {
  BeaconMapperConfig config = Config();
  config.new_beacon_chi2 = config.association_gate_chi2;
  const ParticleFilter pf = Cloud(0.05, 4);
  for (const double scale : {1.0 - 1e-6, 1.0 + 1e-6}) {
    auto mapper = MakeBeaconMapper(config);
    mapper->Update({Vec2(3.0, 0.0)}, pf, r_);
    const BeaconEstimate b = mapper->Beacons()[0];
    // S = P_o + P_b with P_o = C + R_cam; put the observation on S's first axis at the edge.
    const Mat2 s = pf.Covariance() + r_ + b.covariance;
    const Eigen::SelfAdjointEigenSolver<Mat2> eig(s);
    const Vec2 axis = eig.eigenvectors().col(0);
    const Vec2 d = std::sqrt(kGate * eig.eigenvalues()(0)) * scale * axis;
    ASSERT_NEAR(SquaredMahalanobis(d, s), kGate * scale * scale, 1e-9);
    mapper->Update({b.position + d - pf.Mean()}, pf, r_);
    EXPECT_EQ(mapper->Beacons().size(), scale < 1.0 ? 1u : 2u) << scale;
  }
}

TEST_P(MapperAssociationTest, ConvergingDuplicatesAreMerged) {
  // Beacons from an uncertain cloud (std 0.3 m): 1.6 m apart, beyond the gate of each other, so
  // the second look starts a second beacon. A look from a sharp cloud between them pulls one
  // toward the other until the two estimates agree within merge_chi2: they become one.
  BeaconMapperConfig config = Config();
  config.confirm_observations = 1;
  config.new_beacon_chi2 = config.association_gate_chi2;
  config.merge_chi2 = 9.21;
  auto mapper = MakeBeaconMapper(config);
  const ParticleFilter wide = Cloud(0.3, 5);
  const ParticleFilter sharp = Cloud(0.0, 6);
  mapper->Update({Vec2(3.0, 0.0)}, wide, r_);
  mapper->Update({Vec2(4.6, 0.0)}, wide, r_);
  ASSERT_EQ(mapper->Beacons().size(), 2u);
  mapper->Update({Vec2(3.8, 0.0)}, sharp, r_);
  const BeaconSet b = mapper->Beacons();
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].observation_count, 3);
  EXPECT_GT(b[0].position.x(), 3.0);
  EXPECT_LT(b[0].position.x(), 4.6);

  // Merging off: they stay two.
  config.merge_chi2 = 0.0;
  mapper = MakeBeaconMapper(config);
  mapper->Update({Vec2(3.0, 0.0)}, wide, r_);
  mapper->Update({Vec2(4.6, 0.0)}, wide, r_);
  mapper->Update({Vec2(3.8, 0.0)}, sharp, r_);
  EXPECT_EQ(mapper->Beacons().size(), 2u);
}

TEST_P(MapperAssociationTest, BeaconsSeenInTheSameStepAreNotMerged) {
  BeaconMapperConfig config = Config();
  config.confirm_observations = 1;
  config.merge_chi2 = 100.0;
  auto mapper = MakeBeaconMapper(config);
  const ParticleFilter wide = Cloud(0.3, 7);
  for (int k = 0; k < 3; ++k) mapper->Update({Vec2(3.0, 0.0), Vec2(3.5, 0.0)}, wide, r_);
  EXPECT_EQ(mapper->Beacons().size(), 2u);
}

INSTANTIATE_TEST_SUITE_P(Mappers, MapperAssociationTest,
                         ::testing::Values(BeaconMapperType::kKalman, BeaconMapperType::kParticle,
                                           BeaconMapperType::kHybrid),
                         [](const ::testing::TestParamInfo<BeaconMapperType>& p) {
                           return std::string(ToString(p.param));
                         });

TEST(BeaconMapperConfigTest, EveryBadAssociationFieldIsNamed) {
  BeaconMapperConfig c;
  c.association = static_cast<Association>(7);
  c.association_gate_chi2 = 0.0;
  c.confirm_observations = 0;
  c.tentative_timeout_steps = -1;
  c.merge_chi2 = -1.0;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 5u);
  EXPECT_NE(e[0].find("beacon_mapper.association = 7: must be radius or mahalanobis"),
            std::string::npos)
      << e[0];
  EXPECT_NE(e[1].find("association_gate_chi2 = 0: must be finite and > 0"), std::string::npos);
  EXPECT_NE(e[2].find("confirm_observations = 0: must be >= 1"), std::string::npos);
  EXPECT_NE(e[3].find("tentative_timeout_steps = -1"), std::string::npos);
  EXPECT_NE(e[4].find("merge_chi2 = -1"), std::string::npos);
  c = BeaconMapperConfig{};
  c.new_beacon_chi2 = 5.0;
  ASSERT_EQ(c.Validate().size(), 1u);
  EXPECT_NE(
      c.Validate()[0].find("new_beacon_chi2 = 5: must be finite and >= association_gate_chi2"),
      std::string::npos);
  c = BeaconMapperConfig{};
  c.association_gate_chi2 = std::nan("");
  c.merge_chi2 = std::nan("");
  EXPECT_EQ(c.Validate().size(), 2u);
}

TEST(ParticleFilterAssociationTest, BadGateAndModeAreNamed) {
  ParticleFilterConfig c;
  c.association = static_cast<Association>(9);
  c.association_gate_chi2 = -1.0;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("particle_filter.association = 9"), std::string::npos) << e[0];
  EXPECT_NE(e[1].find("particle_filter.association_gate_chi2 = -1"), std::string::npos) << e[1];
}

ParticleFilterConfig Kept(double std_m, std::uint64_t seed) {
  ParticleFilterConfig c;
  c.num_particles = 500;
  c.init_std_m = std_m;
  c.resample_threshold = 1e-12;  // weights are kept
  c.seed = seed;
  return c;
}

TEST(ParticleFilterAssociationTest, GateOnTheCloudDecidesWhetherAnObservationWeights) {
  const Mat2 r = 0.01 * Mat2::Identity();
  const BeaconSet beacons = {Beacon(Vec2(5.0, 0.0), 0.01)};
  for (const double scale : {1.0 - 1e-6, 1.0 + 1e-6}) {
    const ParticleFilterConfig c = Kept(0.05, 1);
    ParticleFilter pf(c);
    pf.Initialize(Vec2::Zero());
    const Mat2 s = pf.Covariance() + beacons[0].covariance + r;
    const Eigen::SelfAdjointEigenSolver<Mat2> eig(s);
    const double gate = c.association_gate_chi2;
    const Vec2 d = std::sqrt(gate * eig.eigenvalues()(0)) * scale * eig.eigenvectors().col(0);
    const std::vector<double> before = pf.log_weights();
    const CorrectionStats st = pf.Correct({beacons[0].position + d - pf.Mean()}, beacons, r);
    EXPECT_EQ(st.associated_observations, scale < 1.0 ? 1 : 0) << scale;
    EXPECT_EQ(st.new_beacon_observations, scale < 1.0 ? 0 : 1) << scale;
    EXPECT_EQ(pf.log_weights() == before, scale > 1.0) << scale;
  }
}

TEST(ParticleFilterAssociationTest, OneToOneAndEveryParticleWeightedAgainstItsBeacon) {
  // Two observations near the one beacon: the nearer weights, the other does not; no particle
  // gets -inf (the gate is on the cloud, not on each particle).
  const Mat2 r = 0.01 * Mat2::Identity();
  const BeaconSet beacons = {Beacon(Vec2(5.0, 0.0), 0.01)};
  ParticleFilter pf(Kept(0.2, 2));
  pf.Initialize(Vec2::Zero());
  const Vec2 near = Vec2(5.0, 0.0) - pf.Mean() + Vec2(0.05, 0.0);
  const Vec2 far = near + Vec2(0.2, 0.0);
  const std::vector<double> before = pf.log_weights();
  const CorrectionStats st = pf.Correct({far, near}, beacons, r);
  EXPECT_EQ(st.associated_observations, 1);
  EXPECT_EQ(st.new_beacon_observations, 1);
  const Mat2 s_inv = (beacons[0].covariance + r).inverse();
  for (int i = 1; i < pf.NumParticles(); ++i) {
    ASSERT_TRUE(std::isfinite(pf.log_weights()[i]));
    const Vec2 d0 = pf.Particle(0) + near - beacons[0].position;
    const Vec2 di = pf.Particle(i) + near - beacons[0].position;
    EXPECT_NEAR(pf.log_weights()[i] - pf.log_weights()[0],
                (before[i] - 0.5 * di.dot(s_inv * di)) - (before[0] - 0.5 * d0.dot(s_inv * d0)),
                1e-9);
  }
}

TEST(ParticleFilterAssociationTest, TentativeBeaconsDoNotWeightInEitherMode) {
  const Mat2 r = 0.01 * Mat2::Identity();
  BeaconSet beacons = {Beacon(Vec2(5.0, 0.0), 0.01, 1)};
  beacons[0].confirmed = false;
  for (const Association a : {Association::kMahalanobis, Association::kRadius}) {
    ParticleFilterConfig c = Kept(0.05, 3);
    c.association = a;
    ParticleFilter pf(c);
    pf.Initialize(Vec2::Zero());
    const std::vector<double> before = pf.log_weights();
    const CorrectionStats st = pf.Correct({Vec2(5.0, 0.0)}, beacons, r);
    EXPECT_EQ(st.associated_observations, 0) << ToString(a);
    EXPECT_EQ(st.new_beacon_observations, 1) << ToString(a);
    EXPECT_EQ(pf.log_weights(), before) << ToString(a);
  }
}

}  // namespace
}  // namespace entropy_explorer::localization
