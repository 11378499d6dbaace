#pragma once

#include <limits>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::metrics {

/// Quality of a beacon map against the true beacons (SPEC section 6, "Metrics").
struct BeaconMetrics {
  int true_count = 0;    ///< n, true beacons in the world
  int mapped_count = 0;  ///< m, beacons in the map
  /// (1/m) sum_j min_i |mu_j - b_i|^2 over the m mapped beacons mu_j and true beacons b_i, m^2.
  /// NaN when m = 0 or n = 0 (nothing to compare).
  double mse_m2 = std::numeric_limits<double>::quiet_NaN();
  /// True beacons with no mapped beacon within the association radius.
  int missed = 0;
  /// Mapped beacons with no true beacon within the association radius.
  int spurious = 0;
};

/// Compares `mapped` with `truth` (both map frame, metres). A pair is "within" the radius when
/// |mu - b| <= association_radius_m. O(n m), fine for the tens of beacons of a world.
/// Non-finite mapped positions count as spurious and contribute +Inf to the MSE.
BeaconMetrics EvaluateBeacons(const std::vector<Vec2>& truth, const std::vector<Vec2>& mapped,
                              double association_radius_m);

}  // namespace entropy_explorer::metrics
