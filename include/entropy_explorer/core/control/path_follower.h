#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/control/open_loop_controller.h"
#include "entropy_explorer/core/control/pd_controller.h"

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

  /// Every problem of the selected controller's config, prefixed "pd/" or "open_loop/".
  ValidationErrors Validate() const;
};

/// The controller stage of the step ring: one PD or open-loop controller (SPEC section 6) that
/// is handed a path only when the path's content changes, so a plan re-emitted every step does
/// not restart the controller. Not thread-safe.
class PathFollower {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit PathFollower(const PathFollowerConfig& config);

  /// Hands `waypoints` (map frame, metres) to the controller when they differ from the path it
  /// follows (exact comparison); returns true when it did. An empty path stops the robot.
  /// Returns false and keeps the old path when a waypoint is not finite.
  bool UpdatePath(const std::vector<Vec2>& waypoints);

  /// Velocity command, m/s, map frame (= base_link axes, the robot does not rotate); zero when
  /// Done(). `dt_s` as the selected controller takes it.
  Vec2 Compute(const Vec2& position, double dt_s);

  bool Done() const;
  const std::vector<Vec2>& path() const { return path_; }
  const PathFollowerConfig& config() const { return config_; }

 private:
  PathFollowerConfig config_;
  std::unique_ptr<PdController> pd_;
  std::unique_ptr<OpenLoopController> open_loop_;
  std::vector<Vec2> path_;
};

}  // namespace entropy_explorer::control
