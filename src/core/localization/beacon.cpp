#include "entropy_explorer/core/localization/beacon.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace entropy_explorer::localization {

std::vector<int> BeaconsNearBox(const BeaconSet& beacons, const Vec2& box_min, const Vec2& box_max,
                                double radius_m) {
  std::vector<int> out;
  const double x0 = box_min.x() - radius_m;
  const double y0 = box_min.y() - radius_m;
  const double x1 = box_max.x() + radius_m;
  const double y1 = box_max.y() + radius_m;
  for (int j = 0; j < static_cast<int>(beacons.size()); ++j) {
    const Vec2& b = beacons[j].position;
    if (b.x() >= x0 && b.x() <= x1 && b.y() >= y0 && b.y() <= y1) out.push_back(j);
  }
  return out;
}

BeaconSet ConfirmedBeacons(const BeaconSet& beacons) {
  BeaconSet out;
  for (const BeaconEstimate& b : beacons) {
    if (b.confirmed) out.push_back(b);
  }
  return out;
}

bool IsValidCovariance(const Mat2& m) {
  if (!m.allFinite()) return false;
  const double scale = std::max(std::abs(m(0, 1)), std::max(std::abs(m(0, 0)), std::abs(m(1, 1))));
  if (std::abs(m(0, 1) - m(1, 0)) > 1e-9 * scale) return false;
  return m(0, 0) > 0.0 && m(1, 1) > 0.0 && m.determinant() > 0.0;
}

}  // namespace entropy_explorer::localization
