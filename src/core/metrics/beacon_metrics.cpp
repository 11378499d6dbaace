#include "entropy_explorer/core/metrics/beacon_metrics.h"

#include <algorithm>
#include <cmath>

namespace entropy_explorer::metrics {

BeaconMetrics EvaluateBeacons(const std::vector<Vec2>& truth, const std::vector<Vec2>& mapped,
                              double association_radius_m) {
  BeaconMetrics m;
  m.true_count = static_cast<int>(truth.size());
  m.mapped_count = static_cast<int>(mapped.size());
  const double r2 = association_radius_m * association_radius_m;
  std::vector<char> true_matched(truth.size(), 0);
  double sum = 0.0;
  for (const Vec2& mu : mapped) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double d2 = (mu - truth[i]).squaredNorm();
      if (d2 <= r2) true_matched[i] = 1;
      if (d2 < best) best = d2;
    }
    if (!(best <= r2)) ++m.spurious;
    sum += std::isnan(best) ? std::numeric_limits<double>::infinity() : best;
  }
  m.missed = static_cast<int>(std::count(true_matched.begin(), true_matched.end(), 0));
  if (!mapped.empty() && !truth.empty()) m.mse_m2 = sum / static_cast<double>(mapped.size());
  return m;
}

}  // namespace entropy_explorer::metrics
