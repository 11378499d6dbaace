#include "entropy_explorer/core/localization/hybrid_beacon_mapper.h"

namespace entropy_explorer::localization {

HybridBeaconMapper::HybridBeaconMapper(const BeaconMapperConfig& config)
    : ParticleBeaconMapper(config, config.hybrid_switch_count) {}

}  // namespace entropy_explorer::localization
