#include "entropy_explorer/core/sim/step_listeners.h"

#include <algorithm>
#include <cmath>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::sim {

ValidationErrors StepListenerConfig::Validate() const {
  ValidationErrors errors;
  if (max_lag_steps < 1) {
    errors.push_back("step_listeners/max_lag_steps must be >= 1, got " +
                     std::to_string(max_lag_steps));
  }
  if (!std::isfinite(timeout_s) || timeout_s <= 0.0) {
    errors.push_back("step_listeners/timeout_s must be > 0, got " + std::to_string(timeout_s));
  }
  return errors;
}

StepListeners::StepListeners(const StepListenerConfig& config) : config_(config) {}

void StepListeners::OnAck(const std::string& name, std::int64_t step, double wall_s) {
  Listener& l = listeners_[name];
  if (step > l.acked || step < 0) l.holding = false;
  l.acked = std::max<std::int64_t>(step, -1);
  l.acked_at_s = wall_s;
}

bool StepListeners::Catching(std::int64_t step, double wall_s, double quiet_s) const {
  return std::any_of(listeners_.begin(), listeners_.end(), [&](const auto& entry) {
    const Listener& l = entry.second;
    return l.acked < step && wall_s - l.acked_at_s <= quiet_s;
  });
}

bool StepListeners::Holds(std::int64_t next_step, double wall_s,
                          std::vector<std::string>* dropped) {
  bool holds = false;
  for (auto it = listeners_.begin(); it != listeners_.end();) {
    Listener& l = it->second;
    if (next_step - l.acked <= config_.max_lag_steps) {
      l.holding = false;
      ++it;
      continue;
    }
    if (!l.holding) {
      l.holding = true;
      l.holding_since_s = wall_s;
    }
    if (wall_s - l.holding_since_s > config_.timeout_s) {
      if (dropped) dropped->push_back(it->first);
      ++dropped_total_;
      it = listeners_.erase(it);
      continue;
    }
    holds = true;
    ++it;
  }
  return holds;
}

void StepListeners::Restart() {
  for (auto& [name, l] : listeners_) {
    l.acked = -1;
    l.holding = false;
  }
}

}  // namespace entropy_explorer::sim
