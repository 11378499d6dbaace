#include "entropy_explorer/core/control/recovery_hold.h"

#include <cmath>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::control {

ValidationErrors RecoveryHoldConfig::Validate() const {
  ValidationErrors e;
  if (!FiniteAtLeast(max_hold_s, 0.0)) {
    e.push_back(Describe("recovery_hold/max_hold_s", max_hold_s, "finite and >= 0 (0 = no limit)"));
  }
  return e;
}

RecoveryHold::RecoveryHold(const RecoveryHoldConfig& config)
    : config_(Validated(config, "RecoveryHoldConfig")) {}

bool RecoveryHold::Step(bool recovering, bool tracking, double dt_s) {
  if (tracking) in_episode_ = false;
  if (recovering && !in_episode_) {
    in_episode_ = true;
    episode_held_s_ = 0.0;
    ++episodes_;
  }
  const bool budget_left = config_.max_hold_s <= 0.0 || episode_held_s_ < config_.max_hold_s;
  holding_ = config_.enabled && recovering && budget_left;
  if (holding_) {
    ++held_steps_;
    if (std::isfinite(dt_s) && dt_s > 0.0) episode_held_s_ += dt_s;
  }
  return holding_;
}

}  // namespace entropy_explorer::control
