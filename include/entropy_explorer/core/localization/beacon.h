#pragma once

#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::localization {

/// One mapped beacon: map frame position (m), its 2x2 covariance (m^2) and how many observations
/// have been fused into it. A tentative beacon (`confirmed` false) has been seen fewer than
/// BeaconMapperConfig::confirm_observations times: the particle filter does not weight against it
/// and the metrics and the goal selector do not count it.
struct BeaconEstimate {
  int id = 0;
  Vec2 position = Vec2::Zero();
  Mat2 covariance = Mat2::Identity();
  int observation_count = 0;
  bool confirmed = true;
};

/// A beacon map, as published and as weighted against by the particle filter.
using BeaconSet = std::vector<BeaconEstimate>;

/// Indices of the beacons whose position lies in the axis-aligned box [box_min, box_max] grown by
/// `radius_m` on every side: the only beacons that a point in the box can reach within
/// `radius_m`. Used to shorten nearest-beacon searches to a few candidates.
std::vector<int> BeaconsNearBox(const BeaconSet& beacons, const Vec2& box_min, const Vec2& box_max,
                                double radius_m);

/// The confirmed beacons of `beacons`, in order: the map that metrics count.
BeaconSet ConfirmedBeacons(const BeaconSet& beacons);

/// True when `m` is finite, symmetric (to 1e-9 relative) and positive definite.
bool IsValidCovariance(const Mat2& m);

}  // namespace entropy_explorer::localization
