#include "entropy_explorer/core/sim/lockstep_gate.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace entropy_explorer::sim {

ValidationErrors LockstepConfig::Validate() const {
  ValidationErrors e;
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) e.push_back("dt_s must be > 0, got " + std::to_string(dt_s));
  if (!(std::isfinite(real_time_factor) && real_time_factor >= 0.0)) {
    e.push_back("real_time_factor must be >= 0, got " + std::to_string(real_time_factor));
  }
  if (!(std::isfinite(watchdog_timeout_s) && watchdog_timeout_s > 0.0)) {
    e.push_back("watchdog_timeout_s must be > 0, got " + std::to_string(watchdog_timeout_s));
  }
  if (watchdog_max_resends < 0) {
    e.push_back("watchdog_max_resends must be >= 0, got " + std::to_string(watchdog_max_resends));
  }
  if (!lockstep && real_time_factor == 0.0) {
    e.push_back("lockstep=false needs real_time_factor > 0 (nothing else would pace the steps)");
  }
  return e;
}

LockstepGate::LockstepGate(const LockstepConfig& config) : config_(config) {}

void LockstepGate::OnPublished(std::int64_t step, double wall_s) {
  if (step != step_) {
    step_ = step;
    answered_ = false;
    resends_ = 0;
  } else {
    ++resends_;
  }
  if (!pacing_started_) Restart(step, wall_s);
  last_publish_wall_s_ = wall_s;
}

bool LockstepGate::OnCommand(std::int64_t for_step) {
  if (for_step != step_ || answered_) return false;
  answered_ = true;
  return true;
}

void LockstepGate::Restart(std::int64_t step, double wall_s) {
  pace_origin_step_ = step;
  pace_origin_wall_s_ = wall_s;
  pacing_started_ = true;
}

double LockstepGate::Deadline() const {
  if (config_.real_time_factor <= 0.0) return -INFINITY;
  return pace_origin_wall_s_ +
         static_cast<double>(step_ + 1 - pace_origin_step_) * config_.dt_s / config_.real_time_factor;
}

GateAction LockstepGate::Poll(double wall_s, double* wait_s) {
  const double deadline = Deadline();
  if (!config_.lockstep || answered_) {
    if (wall_s >= deadline) return GateAction::kAdvance;
    *wait_s = deadline - wall_s;
    return GateAction::kWait;
  }
  const double watchdog_at = last_publish_wall_s_ + config_.watchdog_timeout_s;
  if (wall_s >= watchdog_at) {
    if (resends_ >= config_.watchdog_max_resends) return GateAction::kAdvanceWithoutCommand;
    return GateAction::kResend;
  }
  *wait_s = watchdog_at - wall_s;
  return GateAction::kWait;
}

}  // namespace entropy_explorer::sim
