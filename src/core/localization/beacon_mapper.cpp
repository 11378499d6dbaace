#include "entropy_explorer/core/localization/beacon_mapper.h"

#include <cmath>
#include <sstream>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/localization/fast_slam.h"
#include "entropy_explorer/core/localization/hybrid_beacon_mapper.h"
#include "entropy_explorer/core/localization/kalman_beacon_mapper.h"
#include "entropy_explorer/core/localization/particle_beacon_mapper.h"

namespace entropy_explorer::localization {

const char* ToString(BeaconMapperType type) {
  switch (type) {
    case BeaconMapperType::kKalman:
      return "kalman";
    case BeaconMapperType::kParticle:
      return "particle";
    case BeaconMapperType::kHybrid:
      return "hybrid";
    case BeaconMapperType::kFastSlam:
      return "fastslam";
  }
  return "unknown";
}

std::optional<BeaconMapperType> ParseBeaconMapperType(const std::string& name) {
  for (BeaconMapperType t : {BeaconMapperType::kKalman, BeaconMapperType::kParticle,
                             BeaconMapperType::kHybrid, BeaconMapperType::kFastSlam}) {
    if (name == ToString(t)) return t;
  }
  return std::nullopt;
}

ValidationErrors BeaconMapperConfig::Validate() const {
  ValidationErrors errors;
  auto bad = [&errors](const std::string& field, const auto& value, const std::string& rule) {
    std::ostringstream out;
    out << "beacon_mapper." << field << " = " << value << ": " << rule;
    errors.push_back(out.str());
  };
  if (!(std::isfinite(association_radius_m) && association_radius_m > 0.0))
    bad("association_radius_m", association_radius_m, "must be finite and > 0");
  if (association != Association::kRadius && association != Association::kMahalanobis)
    bad("association", static_cast<int>(association), "must be radius or mahalanobis");
  if (!(std::isfinite(association_gate_chi2) && association_gate_chi2 > 0.0))
    bad("association_gate_chi2", association_gate_chi2, "must be finite and > 0");
  if (!std::isfinite(new_beacon_chi2) ||
      (std::isfinite(association_gate_chi2) && new_beacon_chi2 < association_gate_chi2))
    bad("new_beacon_chi2", new_beacon_chi2, "must be finite and >= association_gate_chi2");
  if (confirm_observations < 1)
    bad("confirm_observations", confirm_observations, "must be >= 1");
  if (tentative_timeout_steps < 0)
    bad("tentative_timeout_steps", tentative_timeout_steps, "must be >= 0 (0 = never drop)");
  if (!(std::isfinite(merge_chi2) && merge_chi2 >= 0.0))
    bad("merge_chi2", merge_chi2, "must be finite and >= 0 (0 = never merge)");
  if (reservoir_size < 1) bad("reservoir_size", reservoir_size, "must be >= 1");
  if (!(vote_fraction > 0.0 && vote_fraction <= 1.0))
    bad("vote_fraction", vote_fraction, "must be in (0, 1]");
  if (hybrid_switch_count < 1) bad("hybrid_switch_count", hybrid_switch_count, "must be >= 1");
  if (!(std::isfinite(fastslam_gate_chi2) && fastslam_gate_chi2 > 0.0))
    bad("fastslam_gate_chi2", fastslam_gate_chi2, "must be finite and > 0");
  if (!std::isfinite(fastslam_new_landmark_chi2) ||
      (std::isfinite(fastslam_gate_chi2) && fastslam_new_landmark_chi2 < fastslam_gate_chi2))
    bad("fastslam_new_landmark_chi2", fastslam_new_landmark_chi2,
        "must be finite and >= fastslam_gate_chi2");
  return errors;
}

std::unique_ptr<BeaconMapper> MakeBeaconMapper(const BeaconMapperConfig& config) {
  ThrowIfErrors(config.Validate(), "invalid BeaconMapperConfig:");
  switch (config.type) {
    case BeaconMapperType::kKalman:
      return std::make_unique<KalmanBeaconMapper>(config);
    case BeaconMapperType::kParticle:
      return std::make_unique<ParticleBeaconMapper>(config);
    case BeaconMapperType::kHybrid:
      return std::make_unique<HybridBeaconMapper>(config);
    case BeaconMapperType::kFastSlam:
      break;
  }
  return std::make_unique<FastSlam>(ParticleFilterConfig{}, config);
}

}  // namespace entropy_explorer::localization
