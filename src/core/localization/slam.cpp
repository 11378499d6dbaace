#include "entropy_explorer/core/localization/slam.h"

#include <stdexcept>

namespace entropy_explorer::localization {

ValidationErrors SlamConfig::Validate() const {
  ValidationErrors errors = pf.Validate();
  for (const std::string& e : mapper.Validate()) errors.push_back(e);
  return errors;
}

const char* ToString(StepStatus status) {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kNonFiniteOdometry:
      return "non-finite odometry displacement";
    case StepStatus::kNonFiniteObservation:
      return "non-finite beacon observation";
    case StepStatus::kInvalidCameraCovariance:
      return "camera covariance not finite, symmetric and positive definite";
  }
  return "unknown";
}

Slam::Slam(const SlamConfig& config, const Vec2& start) : config_(config) {
  const ValidationErrors errors = config.Validate();
  if (!errors.empty()) {
    std::string joined;
    for (const std::string& e : errors) joined += (joined.empty() ? "" : "; ") + e;
    throw std::invalid_argument("invalid SlamConfig: " + joined);
  }
  if (!start.allFinite()) throw std::invalid_argument("Slam: non-finite start position");
  if (config.mapper.type == "fastslam") {
    fastslam_ = std::make_unique<FastSlam>(config.pf, config.mapper);
    fastslam_->Initialize(start);
  } else {
    pf_ = std::make_unique<ParticleFilter>(config.pf);
    pf_->Initialize(start);
    mapper_ = MakeBeaconMapper(config.mapper);
  }
}

StepStatus Slam::Step(const Vec2& odom_displacement_m,
                      const std::vector<Vec2>& relative_observations, const Mat2& camera_cov) {
  StepStatus status = StepStatus::kOk;
  if (!odom_displacement_m.allFinite()) {
    status = StepStatus::kNonFiniteOdometry;
  } else if (!IsValidCovariance(camera_cov)) {
    status = StepStatus::kInvalidCameraCovariance;
  } else {
    for (const Vec2& z : relative_observations) {
      if (!z.allFinite()) status = StepStatus::kNonFiniteObservation;
    }
  }
  if (status != StepStatus::kOk) {
    ++stats_.rejected_steps;
    return status;
  }

  CorrectionStats c;
  if (fastslam_) {
    fastslam_->Predict(odom_displacement_m);
    c = fastslam_->Correct(relative_observations, camera_cov);
  } else {
    pf_->Predict(odom_displacement_m);
    c = pf_->Correct(relative_observations, mapper_->Beacons(), camera_cov);
    mapper_->Update(relative_observations, *pf_, camera_cov);
  }
  ++stats_.steps;
  stats_.associated_observations += c.associated_observations;
  stats_.new_beacon_observations += c.new_beacon_observations;
  stats_.degenerate_corrections += c.degenerate_corrections;
  stats_.resamples += c.resampled;
  stats_.last = c;
  return StepStatus::kOk;
}

const ParticleFilter& Slam::filter() const { return fastslam_ ? fastslam_->particles() : *pf_; }

Vec2 Slam::Mean() const { return filter().Mean(); }

Mat2 Slam::Covariance() const { return filter().Covariance(); }

std::vector<Vec2> Slam::Particles() const {
  const ParticleFilter& f = filter();
  std::vector<Vec2> out(f.NumParticles());
  for (int i = 0; i < f.NumParticles(); ++i) out[i] = f.Particle(i);
  return out;
}

BeaconSet Slam::Beacons() const { return fastslam_ ? fastslam_->Beacons() : mapper_->Beacons(); }

}  // namespace entropy_explorer::localization
