#include "entropy_explorer/core/localization/fast_slam.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <memory>

namespace entropy_explorer::localization {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

FastSlam::LandmarkMap OneLandmark(const Vec2& mean, double var) {
  FastSlam::Landmark l;
  l.mean = mean;
  l.covariance = var * Mat2::Identity();
  l.observation_count = 1;
  return {l};
}

FastSlam MakeFastSlam(double gate, double new_landmark) {
  BeaconMapperConfig config;
  config.type = BeaconMapperType::kFastSlam;
  config.fastslam_gate_chi2 = gate;
  config.fastslam_new_landmark_chi2 = new_landmark;
  config.confirm_observations = 1;
  config.merge_chi2 = 0.0;
  ParticleFilterConfig pf;
  pf.num_particles = 10;
  return FastSlam(pf, config);
}

TEST(FastSlamTest, GateAcceptsInsideAndRejectsOutsideTheChiSquareThreshold) {
  // Landmark (5, 0), Sigma = 0.01 I, R = 0.01 I: S = 0.02 I, so nu^T S^-1 nu <= 9.21 means
  // |nu| <= sqrt(9.21 * 0.02) = 0.4292 m.
  const FastSlam fs = MakeFastSlam(9.21, 9.21);  // single gate
  const Mat2 r = 0.01 * Mat2::Identity();
  int associated = 0, created = 0;
  auto map = std::make_shared<FastSlam::LandmarkMap>(OneLandmark(Vec2(5.0, 0.0), 0.01));
  const double ll = fs.UpdateMap(Vec2::Zero(), {Vec2(5.42, 0.0)}, r, &map, &associated, &created);
  EXPECT_EQ(associated, 1);
  EXPECT_EQ(created, 0);
  ASSERT_EQ(map->size(), 1u);
  // EKF with K = Sigma S^-1 = 0.5 I: mean 5 + 0.5 * 0.42, covariance 0.005 I.
  EXPECT_NEAR((*map)[0].mean.x(), 5.21, 1e-12);
  EXPECT_NEAR((*map)[0].covariance(0, 0), 0.005, 1e-12);
  EXPECT_EQ((*map)[0].observation_count, 2);
  // log N(nu; 0, S) with d^2 = 0.42^2 / 0.02 = 8.82 and det S = 4e-4.
  EXPECT_NEAR(ll, -0.5 * 8.82 - 0.5 * std::log(4e-4) - kLog2Pi, 1e-9);

  associated = created = 0;
  map = std::make_shared<FastSlam::LandmarkMap>(OneLandmark(Vec2(5.0, 0.0), 0.01));
  const double ll_new =
      fs.UpdateMap(Vec2::Zero(), {Vec2(5.44, 0.0)}, r, &map, &associated, &created);
  EXPECT_EQ(associated, 0);
  EXPECT_EQ(created, 1);
  ASSERT_EQ(map->size(), 2u);
  EXPECT_NEAR((*map)[1].mean.x(), 5.44, 1e-12);
  EXPECT_TRUE((*map)[1].covariance.isApprox(r));
  // p0: the density at the gate edge for S = 2 R.
  EXPECT_NEAR(ll_new, -0.5 * 9.21 - 0.5 * std::log((2.0 * r).determinant()) - kLog2Pi, 1e-9);
}

TEST(FastSlamTest, GateIsConfigurable) {
  // 5.99 (95 %) -> |nu| <= sqrt(5.99 * 0.02) = 0.3461 m: 0.34 associates, 0.35 does not.
  const FastSlam fs = MakeFastSlam(5.99, 5.99);
  const Mat2 r = 0.01 * Mat2::Identity();
  for (const auto& [offset, expect_associated] : {std::pair{0.34, 1}, std::pair{0.35, 0}}) {
    int associated = 0, created = 0;
    auto map = std::make_shared<FastSlam::LandmarkMap>(OneLandmark(Vec2(5.0, 0.0), 0.01));
    fs.UpdateMap(Vec2::Zero(), {Vec2(5.0, offset)}, r, &map, &associated, &created);
    EXPECT_EQ(associated, expect_associated) << offset;
    EXPECT_EQ(created, 1 - expect_associated) << offset;
  }
}

TEST(FastSlamTest, BetweenTheGateAndTheNewLandmarkThresholdIsIgnored) {
  // S = 0.02 I: gate 9.21 -> 0.4292 m, new-landmark 18.42 -> sqrt(18.42 * 0.02) = 0.6070 m.
  const FastSlam fs = MakeFastSlam(9.21, 18.42);
  const Mat2 r = 0.01 * Mat2::Identity();
  for (const auto& [offset, expect_created] : {std::pair{0.5, 0}, std::pair{0.61, 1}}) {
    int associated = 0, created = 0;
    auto map = std::make_shared<FastSlam::LandmarkMap>(OneLandmark(Vec2(5.0, 0.0), 0.01));
    const double ll =
        fs.UpdateMap(Vec2::Zero(), {Vec2(5.0 + offset, 0.0)}, r, &map, &associated, &created);
    EXPECT_EQ(associated, 0) << offset;
    EXPECT_EQ(created, expect_created) << offset;
    EXPECT_EQ(static_cast<int>(map->size()), 1 + expect_created) << offset;
    EXPECT_EQ((*map)[0].observation_count, 1) << offset;
    EXPECT_NEAR(ll, -0.5 * 9.21 - 0.5 * std::log((2.0 * r).determinant()) - kLog2Pi, 1e-9);
  }
}

TEST(FastSlamTest, MaximumLikelihoodAssociationPicksTheMahalanobisNearest) {
  const FastSlam fs = MakeFastSlam(9.21, 18.42);
  const Mat2 r = 0.01 * Mat2::Identity();
  FastSlam::LandmarkMap two = OneLandmark(Vec2(5.0, 0.0), 0.01);
  two.push_back(OneLandmark(Vec2(5.5, 0.0), 0.01)[0]);
  auto map = std::make_shared<FastSlam::LandmarkMap>(two);
  fs.UpdateMap(Vec2::Zero(), {Vec2(5.3, 0.0)}, r, &map, nullptr, nullptr);
  EXPECT_EQ((*map)[0].observation_count, 1);
  EXPECT_EQ((*map)[1].observation_count, 2);
}

TEST(FastSlamTest, MapsAreCopiedOnWrite) {
  const FastSlam fs = MakeFastSlam(9.21, 18.42);
  auto shared = std::make_shared<FastSlam::LandmarkMap>(OneLandmark(Vec2(5.0, 0.0), 0.01));
  auto copy = shared;
  fs.UpdateMap(Vec2::Zero(), {Vec2(5.1, 0.0)}, 0.01 * Mat2::Identity(), &copy, nullptr, nullptr);
  EXPECT_NE(copy.get(), shared.get());
  EXPECT_EQ((*shared)[0].mean.x(), 5.0);
  EXPECT_EQ((*shared)[0].observation_count, 1);
  EXPECT_EQ((*copy)[0].observation_count, 2);
  // An unshared map is updated in place.
  const FastSlam::LandmarkMap* before = copy.get();
  fs.UpdateMap(Vec2::Zero(), {Vec2(5.1, 0.0)}, 0.01 * Mat2::Identity(), &copy, nullptr, nullptr);
  EXPECT_EQ(copy.get(), before);
}

TEST(FastSlamTest, FullFilterMapsAndLocalizesAStaticScene) {
  // Robot still at the origin, two beacons: the published map converges to the beacons within
  // a few camera sigmas (0.1 m noise, 30 looks: the landmark EKF std is ~0.1 / sqrt(30)
  // plus the initial pose spread 0.05), and the particle mean stays at the start.
  BeaconMapperConfig config;
  config.type = BeaconMapperType::kFastSlam;
  ParticleFilterConfig pfc;
  pfc.num_particles = 300;
  pfc.seed = 2;
  FastSlam fs(pfc, config);
  fs.Initialize(Vec2::Zero());
  std::mt19937_64 rng(3);
  NormalSampler normal;
  const Mat2 r = 0.01 * Mat2::Identity();
  for (int k = 0; k < 30; ++k) {
    fs.Predict(Vec2::Zero());
    std::vector<Vec2> obs;
    for (const Vec2& b : {Vec2(3.0, 1.0), Vec2(-2.0, 2.0)})
      obs.push_back(b + 0.1 * Vec2(normal(rng), normal(rng)));
    fs.Correct(obs, r);
  }
  const BeaconSet map = fs.Beacons();
  ASSERT_EQ(map.size(), 2u);
  EXPECT_LT((map[0].position - Vec2(3.0, 1.0)).norm(), 0.2);
  EXPECT_LT((map[1].position - Vec2(-2.0, 2.0)).norm(), 0.2);
  // Each later look falls outside the 99 % gate with probability 1 % (then it is ignored):
  // P(more than 3 of 29 ignored) < 1e-3.
  EXPECT_GE(map[0].observation_count, 27);
  EXPECT_LE(map[0].observation_count, 30);
  EXPECT_LT(fs.Mean().norm(), 0.2);
}

TEST(FastSlamTest, AsAMapperItFollowsTheExternalFiltersResampling) {
  BeaconMapperConfig config;
  config.type = BeaconMapperType::kFastSlam;
  config.confirm_observations = 1;  // the filter weights against the one-look landmark
  std::unique_ptr<BeaconMapper> mapper = MakeBeaconMapper(config);
  auto* fs = dynamic_cast<FastSlam*>(mapper.get());
  ASSERT_NE(fs, nullptr);
  ParticleFilterConfig pfc;
  pfc.num_particles = 200;
  pfc.init_std_m = 0.3;
  pfc.resample = ParticleFilterConfig::Resample::kAlways;
  ParticleFilter pf(pfc);
  pf.Initialize(Vec2::Zero());
  const Mat2 r = 0.01 * Mat2::Identity();
  mapper->Update({Vec2(4.0, 0.0)}, pf, r);
  // Each particle's landmark sits at its own p_i + z.
  for (int i = 0; i < pf.NumParticles(); ++i)
    EXPECT_TRUE(fs->MapOf(i)[0].mean.isApprox(pf.Particle(i) + Vec2(4.0, 0.0)));
  std::vector<Vec2> landmark_of(pf.NumParticles());
  for (int i = 0; i < pf.NumParticles(); ++i) landmark_of[i] = fs->MapOf(i)[0].mean;
  BeaconSet one = mapper->Beacons();
  ASSERT_EQ(one.size(), 1u);
  one[0].covariance = 1e-4 * Mat2::Identity();
  ASSERT_EQ(pf.Correct({Vec2(4.0, 0.0)}, one, r).resampled, 1);
  mapper->Update({}, pf, r);  // no observation: only follows the resampling
  for (int i = 0; i < pf.NumParticles(); ++i)
    EXPECT_EQ(fs->MapOf(i)[0].mean, landmark_of[pf.Ancestors()[i]]);
}

TEST(FastSlamTest, TwoObservationsNearOneLandmarkTakeItOnceAndTheOtherStartsANewOne) {
  // Landmark (5, 0), S = 0.02 I; both observations pass the gate (0.02 and 0.1 m off). The more
  // likely (nearer) one takes the landmark; the other is a different beacon: a new landmark.
  const FastSlam fs = MakeFastSlam(9.21, 40.0);
  const Mat2 r = 0.01 * Mat2::Identity();
  int associated = 0, created = 0;
  auto map = std::make_shared<FastSlam::LandmarkMap>(OneLandmark(Vec2(5.0, 0.0), 0.01));
  fs.UpdateMap(Vec2::Zero(), {Vec2(5.1, 0.0), Vec2(5.02, 0.0)}, r, &map, &associated, &created);
  EXPECT_EQ(associated, 1);
  EXPECT_EQ(created, 1);
  ASSERT_EQ(map->size(), 2u);
  EXPECT_NEAR((*map)[0].mean.x(), 5.01, 1e-12);  // K = 0.5 I
  EXPECT_EQ((*map)[0].observation_count, 2);
  EXPECT_NEAR((*map)[1].mean.x(), 5.1, 1e-12);
}

TEST(FastSlamTest, TentativeLandmarksDoNotWeightTheParticle) {
  BeaconMapperConfig config;
  config.type = BeaconMapperType::kFastSlam;
  config.confirm_observations = 3;
  config.merge_chi2 = 0.0;
  ParticleFilterConfig pfc;
  pfc.num_particles = 10;
  const FastSlam fs(pfc, config);
  const Mat2 r = 0.01 * Mat2::Identity();
  const double log_p0 = -0.5 * 9.21 - 0.5 * std::log((2.0 * r).determinant()) - kLog2Pi;
  FastSlam::LandmarkMap one = OneLandmark(Vec2(5.0, 0.0), 0.01);
  for (int count : {1, 2, 3, 4}) {
    one[0].observation_count = count;
    auto map = std::make_shared<FastSlam::LandmarkMap>(one);
    const double ll = fs.UpdateMap(Vec2::Zero(), {Vec2(5.1, 0.0)}, r, &map, nullptr, nullptr);
    // d^2 = 0.1^2 / 0.02 = 0.5, det S = 4e-4.
    const double expected = count >= 3 ? -0.25 - 0.5 * std::log(4e-4) - kLog2Pi : log_p0;
    EXPECT_NEAR(ll, expected, 1e-9) << count;
    EXPECT_EQ((*map)[0].observation_count, count + 1);
  }
}

TEST(FastSlamTest, PublishedLandmarksAreConfirmedAfterNObservations) {
  BeaconMapperConfig config;
  config.type = BeaconMapperType::kFastSlam;
  config.confirm_observations = 3;
  ParticleFilterConfig pfc;
  pfc.num_particles = 50;
  FastSlam fs(pfc, config);
  fs.Initialize(Vec2::Zero());
  const Mat2 r = 0.01 * Mat2::Identity();
  for (int k = 1; k <= 4; ++k) {
    fs.Predict(Vec2::Zero());
    fs.Correct({Vec2(3.0, 0.0)}, r);
    const BeaconSet map = fs.Beacons();
    ASSERT_EQ(map.size(), 1u);
    EXPECT_EQ(map[0].confirmed, k >= 3) << k;
  }
}

TEST(FastSlamTest, ConfirmedDuplicatesThatAgreeAreMerged) {
  // Two landmarks 0.3 m apart with Sigma = 0.05 I: d^T (Sigma_a + Sigma_b)^-1 d = 0.9. A look
  // at the first updates it; it then agrees with the second within merge_chi2 and absorbs it.
  const Mat2 r = 0.01 * Mat2::Identity();
  FastSlam::LandmarkMap two = OneLandmark(Vec2(5.0, 0.0), 0.05);
  two.push_back(OneLandmark(Vec2(5.3, 0.0), 0.05)[0]);
  for (double merge : {0.0, 9.21}) {
    BeaconMapperConfig config;
    config.type = BeaconMapperType::kFastSlam;
    config.confirm_observations = 1;
    config.merge_chi2 = merge;
    ParticleFilterConfig pfc;
    pfc.num_particles = 10;
    const FastSlam fs(pfc, config);
    auto map = std::make_shared<FastSlam::LandmarkMap>(two);
    fs.UpdateMap(Vec2::Zero(), {Vec2(4.95, 0.0)}, r, &map, nullptr, nullptr);
    if (merge == 0.0) {
      EXPECT_EQ(map->size(), 2u);
      continue;
    }
    ASSERT_EQ(map->size(), 1u);
    EXPECT_EQ((*map)[0].observation_count, 3);
    EXPECT_GT((*map)[0].mean.x(), 4.95);
    EXPECT_LT((*map)[0].mean.x(), 5.3);
  }
}

}  // namespace
}  // namespace entropy_explorer::localization
