#include "entropy_explorer/core/metrics/coverage.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "entropy_explorer/core/world/world_raster.h"

namespace entropy_explorer::metrics {

CoverageEvaluator::CoverageEvaluator(world::World world, double robot_radius_m)
    : world_(std::move(world)), robot_radius_m_(robot_radius_m) {
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0.0) {
    throw std::invalid_argument("CoverageEvaluator: robot_radius_m must be finite and >= 0, got " +
                                std::to_string(robot_radius_m));
  }
}

double CoverageEvaluator::Coverage(const GridInfo& info, const std::vector<std::int8_t>& data) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (info.width <= 0 || info.height <= 0 || !(info.resolution_m > 0.0) ||
      !std::isfinite(info.resolution_m) || !info.origin.allFinite()) {
    return kNaN;
  }
  if (data.size() != static_cast<std::size_t>(info.NumCells())) return kNaN;
  if (!has_raster_ || !(info == info_)) {
    const std::vector<std::uint8_t> reachable =
        world::ReachableFreeCells(world_, info, robot_radius_m_);
    reachable_indices_.clear();
    for (int i = 0; i < static_cast<int>(reachable.size()); ++i) {
      if (reachable[i]) reachable_indices_.push_back(i);
    }
    reachable_count_ = static_cast<int>(reachable_indices_.size());
    info_ = info;
    has_raster_ = true;
    ++raster_builds_;
  }
  if (reachable_indices_.empty()) return kNaN;
  int observed = 0;
  for (int i : reachable_indices_) observed += data[i] != -1 ? 1 : 0;
  return static_cast<double>(observed) / static_cast<double>(reachable_indices_.size());
}

}  // namespace entropy_explorer::metrics
