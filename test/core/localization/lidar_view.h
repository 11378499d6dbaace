#pragma once

#include <vector>

#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/sim/lidar_model.h"

namespace entropy_explorer::localization::testing {

/// A view of `ranges` with the simulated LiDAR's geometry (its beam angles and range limits),
/// from `origin` (Slam::Step takes the scan relative to the robot: origin 0).
inline mapping::ScanView LidarView(const std::vector<float>& ranges, const sim::LidarConfig& lidar,
                                   const Vec2& origin = Vec2::Zero()) {
  mapping::ScanView scan;
  scan.origin = origin;
  scan.ranges = ranges.data();
  scan.count = static_cast<int>(ranges.size());
  scan.angle_min_rad = lidar.angle_min_rad;
  scan.angle_increment_rad = lidar.angle_increment_rad;
  scan.range_min_m = lidar.min_range_m;
  scan.range_max_m = lidar.max_range_m;
  return scan;
}

}  // namespace entropy_explorer::localization::testing
