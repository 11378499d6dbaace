#include "entropy_explorer/core/control/teleop_keymap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::control {

ValidationErrors TeleopConfig::Validate() const {
  ValidationErrors e;
  if (!(std::isfinite(max_speed_mps) && max_speed_mps > 0.0)) {
    e.push_back("max_speed_mps must be > 0, got " + std::to_string(max_speed_mps));
  }
  if (!(std::isfinite(speed_mps) && speed_mps > 0.0 && speed_mps <= max_speed_mps)) {
    e.push_back("speed_mps must be in (0, max_speed_mps], got " + std::to_string(speed_mps));
  }
  if (!(std::isfinite(speed_step) && speed_step > 1.0)) {
    e.push_back("speed_step must be > 1, got " + std::to_string(speed_step));
  }
  if (!(std::isfinite(key_timeout_s) && key_timeout_s > 0.0)) {
    e.push_back("key_timeout_s must be > 0, got " + std::to_string(key_timeout_s));
  }
  return e;
}

TeleopKeymap::TeleopKeymap(const TeleopConfig& config) : config_(config), speed_mps_(config.speed_mps) {
  ThrowIfErrors(config.Validate(), "invalid TeleopConfig:");
}

void TeleopKeymap::Press(TeleopKey key, double now_s) {
  const double d = 1.0 / std::sqrt(2.0);
  switch (key) {
    case TeleopKey::kUp: direction_ = Vec2(0, 1); break;
    case TeleopKey::kDown: direction_ = Vec2(0, -1); break;
    case TeleopKey::kLeft: direction_ = Vec2(-1, 0); break;
    case TeleopKey::kRight: direction_ = Vec2(1, 0); break;
    case TeleopKey::kUpLeft: direction_ = Vec2(-d, d); break;
    case TeleopKey::kUpRight: direction_ = Vec2(d, d); break;
    case TeleopKey::kDownLeft: direction_ = Vec2(-d, -d); break;
    case TeleopKey::kDownRight: direction_ = Vec2(d, -d); break;
    case TeleopKey::kStop: direction_ = Vec2::Zero(); break;
    case TeleopKey::kFaster:
      speed_mps_ = std::min(config_.max_speed_mps, speed_mps_ * config_.speed_step);
      return;  // changing speed keeps the current motion and its timeout
    case TeleopKey::kSlower:
      speed_mps_ = std::max(0.01, speed_mps_ / config_.speed_step);
      return;
    case TeleopKey::kQuit: quit_ = true; direction_ = Vec2::Zero(); break;
    case TeleopKey::kNone:
    case TeleopKey::kUnknown: return;
  }
  last_key_s_ = now_s;
}

Vec2 TeleopKeymap::Command(double now_s) const {
  if (now_s - last_key_s_ > config_.key_timeout_s) return Vec2::Zero();
  return direction_ * speed_mps_;
}

TeleopKey TeleopKeymap::Decode(const std::string& b) {
  if (b.empty()) return TeleopKey::kNone;
  if (b.size() >= 3 && b[0] == '\x1b' && b[1] == '[') {
    switch (b[2]) {
      case 'A': return TeleopKey::kUp;
      case 'B': return TeleopKey::kDown;
      case 'C': return TeleopKey::kRight;
      case 'D': return TeleopKey::kLeft;
      default: return TeleopKey::kUnknown;
    }
  }
  switch (b[0]) {
    case 'w': case 'W': return TeleopKey::kUp;
    case 's': case 'S': return TeleopKey::kDown;
    case 'a': case 'A': return TeleopKey::kLeft;
    case 'd': case 'D': return TeleopKey::kRight;
    case 'q': case 'Q': return TeleopKey::kUpLeft;
    case 'e': case 'E': return TeleopKey::kUpRight;
    case 'z': case 'Z': return TeleopKey::kDownLeft;
    case 'c': case 'C': return TeleopKey::kDownRight;
    case ' ': case 'x': case 'X': return TeleopKey::kStop;
    case '+': case '=': case ']': return TeleopKey::kFaster;
    case '-': case '_': case '[': return TeleopKey::kSlower;
    case '\x03': return TeleopKey::kQuit;
    default: return TeleopKey::kUnknown;
  }
}

const char* TeleopKeymap::HelpText() {
  return "entropy_explorer holonomic teleop (map-aligned: up = +y, right = +x)\n"
         "---------------------------------------------------------------\n"
         "   q  w  e        or the arrow keys\n"
         "   a     d        hold a key to move; release it and the robot stops\n"
         "   z  s  c\n"
         "space / x : stop        + / ] : faster        - / [ : slower\n"
         "Ctrl-C    : quit\n";
}

}  // namespace entropy_explorer::control
