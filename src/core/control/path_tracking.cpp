#include "entropy_explorer/core/control/path_tracking.h"

#include <algorithm>
#include <limits>

namespace entropy_explorer::control {

double CrossTrackError(const std::vector<Vec2>& path, const Vec2& p) {
  if (path.empty()) return std::numeric_limits<double>::infinity();
  if (path.size() == 1) return (p - path.front()).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec2& a = path[i - 1];
    const Vec2 ab = path[i] - a;
    const double length2 = ab.squaredNorm();
    const double s = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + s * ab)).norm());
  }
  return best;
}

}  // namespace entropy_explorer::control
