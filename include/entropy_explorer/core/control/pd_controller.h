#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::control {

/// When the PD controller moves on to the next waypoint.
enum class WaypointAdvance {
  /// When the robot's projection on the segment that ends at the waypoint has reached the
  /// waypoint, or |e| < waypoint_tolerance_m. The robot drives to every corner of the path.
  kProgress,
  /// Only when |e| < waypoint_tolerance_m (the report's rule with 0.2 m): the robot turns
  /// towards the next waypoint early and cuts the corner by up to that distance.
  kTolerance,
};

/// "progress", "tolerance".
const char* ToString(WaypointAdvance advance);
/// The rule named `name` ("progress", "tolerance"); nullopt for any other string.
std::optional<WaypointAdvance> ParseWaypointAdvance(const std::string& name);

struct PdControllerConfig {
  double kp = 1.0;                    ///< proportional gain, 1/s
  double kd = 0.1;                    ///< derivative gain, dimensionless (m/s per m/s)
  double max_speed_mps = 1.0;         ///< |u| is clamped to this, m/s
  WaypointAdvance advance = WaypointAdvance::kProgress;
  double waypoint_tolerance_m = 0.05; ///< also advance when |e| < this, m
  /// Without a path (none yet, an empty one, or the last waypoint reached): true = hold the
  /// position where the robot became idle (u = kp e towards it, clamped); false = command zero
  /// (the report's rule). The simulated plant's control noise acts on a zero command too, so a
  /// robot left at zero random-walks, about 0.1 m in 10 s: into a wall when it waits next to
  /// one for a goal (intel_lab, entropy_gain, seed 2: 4 collisions in 19 s without a goal).
  bool hold_position = true;

  ValidationErrors Validate() const;
};

/// PD waypoint follower for a holonomic point robot (SPEC section 6 "PD controller"):
/// target = current waypoint, e = target - p, advance by the rule of `advance`,
/// u = kp e + kd de/dt, |u| clamped to max_speed_mps. Once the last waypoint is reached (and
/// before any path), hold_position keeps the robot where it became idle: u = kp (h - p), h the
/// estimated position of the first idle call, clamped likewise; zero with hold_position false.
///
/// Progress: the segment of waypoint i > 0 runs from waypoint i - 1 to i; once
/// (p - w_i) . (w_i - w_{i-1}) >= 0 the robot has passed the end of it. The first waypoint
/// (the path's start, normally the robot's position when the path was planned) and a waypoint
/// equal to its predecessor have no segment and advance on |e| < tolerance only. Several
/// waypoints may be passed in one call.
///
/// de/dt is a backward difference of e over dt. It is taken as zero on the first Compute() for a
/// target (after SetPath() or an advance): the error jumps when the target changes, and
/// differentiating that jump would kick the command.
///
/// For the plant p' = u sampled at dt, the unsaturated error obeys
/// e[k+1] = (1 - kp dt - kd) e[k] + kd e[k-1], so with kp dt + kd <= 1 the response to a step
/// never overshoots the target; saturation only shortens steps and keeps that property.
///
/// Not thread-safe.
class PdController {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit PdController(const PdControllerConfig& config);

  /// Replaces the path (map frame, metres) and starts at its first waypoint. An empty path
  /// means Done() at once. Non-finite waypoints are a broken contract (std::invalid_argument).
  void SetPath(const std::vector<Vec2>& waypoints);

  /// Velocity command, m/s, map frame, for the estimated `position` after `dt_s` seconds since
  /// the previous call. When Done(): the hold command (zero on the first idle call, or always
  /// with hold_position false). Zero when `position` is not finite; a dt_s that is not finite
  /// or not positive drops the derivative term for this call.
  Vec2 Compute(const Vec2& position, double dt_s);

  /// After commands were withheld (a hold while the localization recovered): the estimate may
  /// have jumped meanwhile, so the next Compute() takes no derivative and an idle robot holds
  /// where it is then, not where it became idle. The path and its waypoint stay.
  void Resume();

  bool Done() const { return index_ >= waypoints_.size(); }
  /// Index of the waypoint being driven to; equals the path size when Done().
  std::size_t waypoint_index() const { return index_; }
  const PdControllerConfig& config() const { return config_; }

 private:
  PdControllerConfig config_;
  std::vector<Vec2> waypoints_;
  std::size_t index_ = 0;
  Vec2 previous_error_ = Vec2::Zero();
  bool has_previous_error_ = false;
  bool holding_ = false;        ///< hold_ is set (idle since then)
  Vec2 hold_ = Vec2::Zero();    ///< where the robot became idle

  /// True when the robot at `position` is done with waypoint index_ under config_.advance.
  bool Reached(const Vec2& position) const;
  /// The idle command (hold_position), setting the hold point on the first idle call.
  Vec2 Hold(const Vec2& position);
  /// `u` shortened to max_speed_mps when longer.
  Vec2 Clamped(Vec2 u) const;
};

}  // namespace entropy_explorer::control
