#pragma once

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/control/clearance_map.h"

namespace entropy_explorer::control {

struct SafetyConfig {
  /// false: commands pass unchanged (the report's controller).
  bool enabled = true;
  /// Radius of the robot's disc, metres.
  double robot_radius_m = 0.1;
  /// A cell is a mapped obstacle when known and P(occupied) > this.
  double occupied_threshold = 0.5;
  /// Speed limit by clearance c (distance, metres, from the estimated position to the nearest
  /// mapped obstacle): min_speed_mps at c <= slow_clearance_m, the controller's max speed at
  /// c >= full_speed_clearance_m, linear in between.
  double slow_clearance_m = 0.15;
  double full_speed_clearance_m = 0.35;
  double min_speed_mps = 0.4;
  /// The guard's swept disc has radius robot_radius_m + guard_margin_m, metres.
  double guard_margin_m = 0.1;
  /// The guard checks the straight motion of the command over this many steps of dt.
  int guard_horizon_steps = 5;
  /// Before giving up on a command the guard tries it at 1/2, 1/4, ... 1/2^guard_halvings of
  /// its speed.
  int guard_halvings = 3;

  /// Every problem found, each naming its field.
  ValidationErrors Validate() const;
};

/// What the guard did to a command.
enum class GuardAction {
  kNone,     ///< clear as it was (after the speed limit), or no map / safety disabled
  kSlowed,   ///< scaled down until the swept disc was clear
  kSlid,     ///< its component towards the nearest obstacle removed (and maybe scaled)
  kStopped,  ///< nothing was clear: zero command
};

/// "none", "slowed", "slid", "stopped".
const char* ToString(GuardAction action);

struct SafeCommand {
  Vec2 command = Vec2::Zero();  ///< m/s, map frame
  double clearance_m = 0.0;     ///< at the position; +inf without map or obstacles
  double speed_limit_mps = 0.0; ///< by clearance
  double scale = 1.0;           ///< |command| / |limited input| (1 when unchanged, 0 stopped)
  GuardAction action = GuardAction::kNone;
  /// The robot was inside the margin (clearance < robot_radius_m + guard_margin_m) and the
  /// command got an outward component (see SafetyGuard).
  bool backed_off = false;
};

/// Clearance speed limit and last guard for velocity commands of a holonomic disc robot, against
/// the mapped obstacles of a ClearanceMap (estimated map frame; unmapped walls are not seen):
/// 1. |u| is clamped to SpeedLimit(clearance at p).
/// 2. The disc swept by p + u t, t in [0, guard_horizon_steps dt], must keep the clearance
///    r = robot_radius_m + guard_margin_m at every sample (spacing a quarter cell); a robot
///    already closer than r only may not get any closer than it is. Otherwise the command is
///    halved up to guard_halvings times; then its component against the clearance gradient is
///    removed (sliding along the obstacle) and tried the same way; then it is zero.
/// 3. A robot inside the margin (clearance c < r) also gets (r - c) / (guard_horizon_steps dt)
///    along the clearance gradient: it backs out over the horizon instead of being walked into
///    the wall by the control noise while it stands or slides.
/// Stateless; the map is passed in (not owned).
class SafetyGuard {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit SafetyGuard(const SafetyConfig& config);

  /// Speed limit, m/s, at clearance `clearance_m` for a controller limited to `max_speed_mps`.
  double SpeedLimit(double clearance_m, double max_speed_mps) const;

  /// The safe version of `command` (m/s) at estimated `position` for steps of `dt_s` seconds.
  /// A non-finite or non-positive dt_s cannot be checked: the command is stopped (when a map
  /// is there and the command is not zero).
  SafeCommand Apply(const ClearanceMap& map, const Vec2& position, const Vec2& command,
                    double dt_s, double max_speed_mps) const;

  /// True when the disc centre moving straight from `from` to `to` keeps a clearance of at
  /// least min(required_m, clearance at `from`) at every sample.
  bool SweepClear(const ClearanceMap& map, const Vec2& from, const Vec2& to,
                  double required_m) const;

  const SafetyConfig& config() const { return config_; }

 private:
  /// The largest of u, u/2, ... u/2^halvings whose sweep over `horizon_s` is clear, with its
  /// scale; scale 0 when none is.
  double ClearScale(const ClearanceMap& map, const Vec2& position, const Vec2& u,
                    double horizon_s) const;
  /// Steps 2 of the class comment: fills command, scale and action of `out` for the limited
  /// command `u`.
  void Guard(const ClearanceMap& map, const Vec2& position, const Vec2& u, double horizon_s,
             SafeCommand* out) const;

  SafetyConfig config_;
};

}  // namespace entropy_explorer::control
