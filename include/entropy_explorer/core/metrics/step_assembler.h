#pragma once

#include <cstdint>
#include <optional>

#include "entropy_explorer/core/metrics/run_metrics.h"

namespace entropy_explorer::metrics {

/// Merges the per-topic messages of the lockstep ring into one StepRecord per step, for an
/// off-ring listener that receives them in publication order (one callback queue).
///
/// One step is open at a time. Within the ring every message of step k is published before the
/// simulator publishes step k + 1, so the open record is complete when the first message of a
/// newer step arrives: it is then returned, and the newer step opened. A step re-sent by the
/// simulator's watchdog merges into the same record again (later values win). Not thread-safe.
class StepAssembler {
 public:
  /// `dt_s` (at least 1 ns and at most 1e6 s; throws std::invalid_argument otherwise) gives
  /// time_s = step * dt in integer nanoseconds, divided by 1e9 once (as the simulator's stamps
  /// are computed), so step 38 at 0.1 s is 3.8 s, not 3.8000000000000003.
  explicit StepAssembler(double dt_s);

  /// A sample of step `step` (ground truth, odometry, pose, simulator status). Merged into the
  /// open step when it is that step; a newer step completes the open record (returned) and
  /// opens `step`; an older or negative step is dropped and counted.
  std::optional<StepRecord> AddMeasurement(std::int64_t step, const StepRecord& part);

  /// State valid until replaced (coverage of a map, entropy, beacon map, plan, stop reason).
  /// As AddMeasurement for the open step or a newer one; a state from an older step, or with
  /// no step (negative, e.g. an unstamped latched plan), is never lost: it merges into the open
  /// step, or into the first step opened when none is open yet.
  std::optional<StepRecord> AddState(std::int64_t step, const StepRecord& part);

  /// Completes and returns the open record (end of the run); nullopt when none is open.
  std::optional<StepRecord> Flush();

  /// The open step, or -1.
  std::int64_t open_step() const { return open_ ? open_->step : -1; }
  /// Measurements dropped because their step was older than the open one.
  int dropped() const { return dropped_; }

 private:
  std::optional<StepRecord> Open(std::int64_t step, const StepRecord& part);

  std::int64_t dt_ns_ = 0;
  std::optional<StepRecord> open_;
  std::optional<StepRecord> pending_state_;
  int dropped_ = 0;
};

}  // namespace entropy_explorer::metrics
