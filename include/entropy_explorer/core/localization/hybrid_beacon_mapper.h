#pragma once

#include "entropy_explorer/core/localization/particle_beacon_mapper.h"

namespace entropy_explorer::localization {

/// The report's suggested future work: a beacon is a particle cluster (ParticleBeaconMapper)
/// while it has fewer than config.hybrid_switch_count observations, then continues with Kalman
/// fusion started from the cluster's mean and covariance. Association and the beacon life cycle
/// are ParticleBeaconMapper's.
class HybridBeaconMapper : public ParticleBeaconMapper {
 public:
  /// Throws std::invalid_argument when `config` does not validate.
  explicit HybridBeaconMapper(const BeaconMapperConfig& config);
};

}  // namespace entropy_explorer::localization
