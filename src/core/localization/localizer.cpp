#include "entropy_explorer/core/localization/localizer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::localization {

const char* ToString(LocalizationMode mode) {
  switch (mode) {
    case LocalizationMode::kParticleFilter:
      return "pf";
    case LocalizationMode::kOdometry:
      return "odometry";
    case LocalizationMode::kGroundTruth:
      return "ground_truth";
  }
  return "unknown";
}

std::optional<LocalizationMode> ParseLocalizationMode(const std::string& name) {
  if (name == "pf") return LocalizationMode::kParticleFilter;
  if (name == "odometry") return LocalizationMode::kOdometry;
  if (name == "ground_truth") return LocalizationMode::kGroundTruth;
  return std::nullopt;
}

ValidationErrors LocalizerConfig::Validate() const {
  ValidationErrors errors = slam.Validate();
  if (!(std::isfinite(ground_truth_std_m) && ground_truth_std_m > 0.0)) {
    std::ostringstream out;
    out << "localizer.ground_truth_std_m = " << ground_truth_std_m << ": must be finite and > 0";
    errors.push_back(out.str());
  }
  return errors;
}

Localizer::Localizer(const LocalizerConfig& config, const Vec2& start) : config_(config) {
  ThrowIfErrors(config.Validate(), "invalid LocalizerConfig:");
  if (!start.allFinite()) throw std::invalid_argument("Localizer: non-finite start position");
  if (config.mode == LocalizationMode::kParticleFilter) {
    slam_ = std::make_unique<Slam>(config.slam, start);
    return;
  }
  BeaconMapperConfig kalman = config.slam.mapper;
  kalman.type = BeaconMapperType::kKalman;
  oracle_mapper_ = std::make_unique<KalmanBeaconMapper>(kalman);
  mean_ = start;
  const double s0 = config.mode == LocalizationMode::kOdometry ? config.slam.pf.init_std_m
                                                               : config.ground_truth_std_m;
  cov_ = s0 * s0 * Mat2::Identity();
}

StepStatus Localizer::Step(const Vec2& odom_position_m,
                           const std::vector<Vec2>& relative_observations, const Mat2& camera_cov,
                           const Vec2& true_position_m,
                           const mapping::ScanView* scan) {
  // R_cam only matters with observations; an empty "nothing in view" step may carry any.
  const Mat2 cam = relative_observations.empty() ? Mat2::Identity() : camera_cov;
  if (slam_) {
    const Vec2 displacement = last_odom_ ? Vec2(odom_position_m - *last_odom_) : Vec2(Vec2::Zero());
    const StepStatus status = slam_->Step(displacement, relative_observations, cam, scan);
    if (status == StepStatus::kOk) last_odom_ = odom_position_m;
    return status;
  }

  StepStatus status = StepStatus::kOk;
  const Vec2& position =
      config_.mode == LocalizationMode::kOdometry ? odom_position_m : true_position_m;
  if (!position.allFinite()) {
    status = StepStatus::kNonFiniteOdometry;
  } else if (!IsValidCovariance(cam)) {
    status = StepStatus::kInvalidCameraCovariance;
  } else {
    for (const Vec2& z : relative_observations) {
      if (!z.allFinite()) status = StepStatus::kNonFiniteObservation;
    }
  }
  if (status != StepStatus::kOk) {
    ++oracle_stats_.rejected_steps;
    return status;
  }
  ++oracle_stats_.steps;
  ++accepted_steps_;
  mean_ = position;
  if (config_.mode == LocalizationMode::kOdometry) {
    const double s0 = config_.slam.pf.init_std_m;
    const double sp = config_.slam.pf.process_noise_std_m;
    // The first accepted step is step 0, at the start: no motion yet.
    cov_ = (s0 * s0 + (accepted_steps_ - 1) * sp * sp) * Mat2::Identity();
  }
  oracle_mapper_->UpdateFromEstimate(relative_observations, mean_, cov_, cam);
  return StepStatus::kOk;
}

Vec2 Localizer::Mean() const { return slam_ ? slam_->Mean() : mean_; }

Mat2 Localizer::Covariance() const { return slam_ ? slam_->Covariance() : cov_; }

std::vector<Vec2> Localizer::Particles() const {
  return slam_ ? slam_->Particles() : std::vector<Vec2>{mean_};
}

BeaconSet Localizer::Beacons() const {
  return slam_ ? slam_->Beacons() : oracle_mapper_->Beacons();
}

const SlamStats& Localizer::stats() const { return slam_ ? slam_->stats() : oracle_stats_; }

double Localizer::NEff() const { return slam_ ? slam_->stats().last.n_eff : 0.0; }

}  // namespace entropy_explorer::localization
