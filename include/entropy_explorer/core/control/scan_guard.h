#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/control/clearance_map.h"
#include "entropy_explorer/core/control/safety_guard.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::control {

struct ScanGuardConfig {
  /// Guard PD commands against the step's own LiDAR returns too (false: the map alone).
  bool enabled = true;
  /// Cell size of the local obstacle grid built from the returns, m; > 0.
  double resolution_m = 0.05;
  /// Half side of that grid around the robot, m; returns farther out are not obstacles to it.
  /// Must exceed the guard's reach (robot radius + margin + max speed x horizon).
  double radius_m = 1.5;
  /// The swept disc's radius beyond safety/robot_radius_m, m; >= 0. Smaller than the map
  /// guard's margin: this guard is the last resort against contact, and while the estimate is
  /// right the map's guard keeps the robot farther off, so this one changes nothing.
  double margin_m = 0.03;
  /// The command's straight motion is checked over this many steps of dt; in [1, 100].
  int horizon_steps = 2;
  /// Also apply the clearance speed limit (safety/slow_clearance_m ...) to the scan's
  /// clearance. false: the speed limit stays the map guard's.
  bool speed_limit = false;

  /// Every problem found, each naming its parameter ("scan_guard/...").
  ValidationErrors Validate() const;
};

/// The same guard as the map's (SafetyGuard: swept disc, halving, sliding, backing out; with
/// its own, smaller margin and horizon), against the returns of the robot's own scan of this
/// step instead of the mapped obstacles at the estimated position. The map guard trusts the estimate; a robot
/// whose estimate is off (a kidnap, a drift the filter has not caught) drives into walls the
/// map has elsewhere. The scan sees the walls where they are: in base_link, the robot at its
/// origin (the robot does not rotate, so a command in the map frame is one in base_link). Only
/// what the scan sees counts: an obstacle in a beam gap or beyond the grid is not there. Not
/// thread-safe.
class ScanGuard {
 public:
  /// Throws std::invalid_argument listing every problem when either config is invalid.
  ScanGuard(const ScanGuardConfig& config, const SafetyConfig& safety);

  /// Replaces the obstacles by the returns of `scan` (origin = the sensor in base_link; rays
  /// with a finite range in [range_min, range_max) are returns). Returns false, and guards
  /// nothing until the next good scan, when the scan's geometry is not finite.
  bool SetScan(const mapping::ScanView& scan);
  /// Forgets the scan (a step without one): Apply() then passes commands unchanged.
  void Clear();
  bool has_scan() const { return has_scan_; }
  /// Cells of the local grid holding a return of the last scan.
  int obstacle_points() const { return points_; }

  /// The safe version of `command` (m/s) for a step of `dt_s` s; unchanged without a scan.
  SafeCommand Apply(const Vec2& command, double dt_s, double max_speed_mps) const;

  const ScanGuardConfig& config() const { return config_; }

 private:
  ScanGuardConfig config_;
  SafetyGuard guard_;
  ClearanceMap clearance_;
  GridInfo info_;
  std::vector<std::uint8_t> mask_;
  bool has_scan_ = false;
  int points_ = 0;
};

}  // namespace entropy_explorer::control
