#pragma once

#include <string>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::control {

/// Keys the holonomic teleop understands (decoded from the terminal by the tool).
enum class TeleopKey {
  kNone, kUp, kDown, kLeft, kRight, kUpLeft, kUpRight, kDownLeft, kDownRight,
  kStop, kFaster, kSlower, kQuit, kUnknown
};

struct TeleopConfig {
  double speed_mps = 0.5;        // initial speed
  double max_speed_mps = 1.0;    // the speed keys never go above this
  double speed_step = 1.1;       // factor per faster / slower key
  double key_timeout_s = 0.6;    // stop this long after the last key (terminals repeat held keys)

  ValidationErrors Validate() const;
};

/// Holonomic keyboard teleop in the manner of teleop_twist_keyboard: the direction keys set a
/// map-frame velocity (up = +y, right = +x; the robot does not rotate), the speed keys scale it,
/// and the command falls to zero `key_timeout_s` after the last key, which is how a key release
/// is seen through a terminal's auto-repeat. Not thread-safe.
class TeleopKeymap {
 public:
  explicit TeleopKeymap(const TeleopConfig& config);

  /// Applies a key pressed at time `now_s`.
  void Press(TeleopKey key, double now_s);
  /// The command at time `now_s`, m/s (zero after the key timeout).
  Vec2 Command(double now_s) const;
  double speed_mps() const { return speed_mps_; }
  bool quit() const { return quit_; }

  /// Decodes one key from terminal bytes: WASD / arrows (ESC [ A..D), QEZC diagonals,
  /// space or x = stop, + / - (or ] / [) = faster / slower, Ctrl-C = quit.
  static TeleopKey Decode(const std::string& bytes);
  static const char* HelpText();

 private:
  TeleopConfig config_;
  Vec2 direction_ = Vec2::Zero();
  double speed_mps_;
  double last_key_s_ = -1e300;
  bool quit_ = false;
};

}  // namespace entropy_explorer::control
