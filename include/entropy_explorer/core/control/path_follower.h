#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/control/clearance_map.h"
#include "entropy_explorer/core/control/open_loop_controller.h"
#include "entropy_explorer/core/control/pd_controller.h"
#include "entropy_explorer/core/control/safety_guard.h"
#include "entropy_explorer/core/control/scan_guard.h"

namespace entropy_explorer::control {

enum class ControllerType { kPd, kOpenLoop };

/// "pd", "open_loop".
const char* ToString(ControllerType type);
/// The type named `name` ("pd", "open_loop"); nullopt for any other string.
std::optional<ControllerType> ParseControllerType(const std::string& name);

struct PathFollowerConfig {
  ControllerType controller = ControllerType::kPd;
  PdControllerConfig pd;
  OpenLoopControllerConfig open_loop;
  /// Clearance speed limit and guard of the PD controller's commands (the open-loop controller
  /// drives by timing alone and is not guarded).
  SafetyConfig safety;
  /// The same guard against the step's own LiDAR returns, after the map's (PD, with safety
  /// enabled only).
  ScanGuardConfig scan_guard;

  /// Every problem of the selected controller's config, prefixed "pd/" or "open_loop/", and of
  /// the safety and scan guard configs (PD only), prefixed "safety/" and "scan_guard/".
  ValidationErrors Validate() const;
};

/// Counts of the guard's interventions since construction.
struct GuardStats {
  std::uint64_t commands = 0;  ///< guarded commands (PD, with a map)
  std::uint64_t slowed = 0;
  std::uint64_t slid = 0;
  std::uint64_t stopped = 0;
  std::uint64_t backed_off = 0;  ///< commands given an outward component (inside the margin)
  std::uint64_t speed_limited = 0;  ///< commands shortened by the clearance speed limit

  /// Commands the guard changed: slowed, slid, stopped or backed off (each counted once).
  std::uint64_t interventions = 0;
  /// The scan guard (after the map's): commands checked against a scan, and of those changed
  /// (slowed, slid, stopped or backed off), and stopped.
  std::uint64_t scan_commands = 0;
  std::uint64_t scan_interventions = 0;
  std::uint64_t scan_stopped = 0;
};

/// The controller stage of the step ring: one PD or open-loop controller (SPEC section 6) that
/// is handed a path only when the path's content changes, so a plan re-emitted every step does
/// not restart the controller. PD commands then pass the SafetyGuard against the latest map
/// (SetMap()); without a map they pass unchanged. Not thread-safe.
class PathFollower {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit PathFollower(const PathFollowerConfig& config);

  /// Hands `waypoints` (map frame, metres) to the controller when they differ from the path it
  /// follows (exact comparison); returns true when it did. An empty path stops the robot.
  /// Returns false and keeps the old path when a waypoint is not finite.
  bool UpdatePath(const std::vector<Vec2>& waypoints);

  /// Replaces the map the PD commands are guarded against: occupancy probabilities row-major as
  /// `info`, `known` empty = all known (see ClearanceMap::SetProbabilities). Returns false and
  /// keeps the previous map when the sizes do not match.
  bool SetMap(const GridInfo& info, const std::vector<float>& probability,
              const std::vector<std::uint8_t>& known);

  /// The LiDAR returns of the step (base_link) that the next Compute() is guarded against
  /// (ScanGuard); false when the scan's geometry is not finite (then, as after ClearScan(), no
  /// scan guards until the next good one).
  bool SetScan(const mapping::ScanView& scan);
  void ClearScan();

  /// Velocity command, m/s, map frame (= base_link axes, the robot does not rotate); zero when
  /// Done(). `dt_s` as the selected controller takes it, and the guard's step.
  Vec2 Compute(const Vec2& position, double dt_s);

  /// After steps without Compute() (commands withheld while the localization recovered): the
  /// PD controller forgets its derivative and idle point (PdController::Resume). The open-loop
  /// controller's clock simply did not run meanwhile.
  void Resume();

  bool Done() const;
  const std::vector<Vec2>& path() const { return path_; }
  const PathFollowerConfig& config() const { return config_; }
  /// Index of the waypoint being driven to (path size when Done()).
  std::size_t waypoint_index() const;
  bool has_map() const { return clearance_.has_map(); }
  const ClearanceMap& clearance_map() const { return clearance_; }
  /// What the guard did in the last Compute() (action kNone, clearance +inf before a map).
  const SafeCommand& last_safety() const { return last_safety_; }
  /// What the scan guard did in the last Compute() (action kNone, clearance +inf without a
  /// scan).
  const SafeCommand& last_scan_safety() const { return last_scan_safety_; }
  bool has_scan() const { return scan_guard_.has_scan(); }
  const GuardStats& guard_stats() const { return stats_; }

 private:
  PathFollowerConfig config_;
  std::unique_ptr<PdController> pd_;
  std::unique_ptr<OpenLoopController> open_loop_;
  std::vector<Vec2> path_;
  SafetyGuard guard_;
  ClearanceMap clearance_;
  SafeCommand last_safety_;
  ScanGuard scan_guard_;
  SafeCommand last_scan_safety_;
  GuardStats stats_;

  /// The scan guard's version of the map-guarded command `u` (counted in stats_).
  Vec2 ScanGuarded(const Vec2& u, double dt_s);
};

}  // namespace entropy_explorer::control
