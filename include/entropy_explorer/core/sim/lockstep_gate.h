#pragma once

#include <cstdint>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::sim {

/// When the simulator may advance (SPEC section 5, "Timing and lockstep").
struct LockstepConfig {
  bool lockstep = true;             // wait for the command computed from the current step
  double dt_s = 0.1;                // sim seconds per step
  double real_time_factor = 0.0;    // sim seconds per wall second; 0 = unpaced
  double watchdog_timeout_s = 0.5;  // wall seconds without an answer before the watchdog acts
  int watchdog_max_resends = 20;    // re-sends of one step, then advance without a command

  ValidationErrors Validate() const;
};

/// What the simulator loop should do next.
enum class GateAction {
  kWait,                   // nothing yet; call Poll() again after `wait_s`
  kAdvance,                // step the plant with the accepted (or latest) command
  kResend,                 // re-publish the current step: its answer did not come
  kAdvanceWithoutCommand,  // watchdog: give up on the answer, step with a zero command
};

/// The lockstep state machine of one simulator, free of ROS and of clocks: the caller passes the
/// wall time. In lockstep mode the step advances once the command for the current step has
/// arrived and the pacing deadline (if any) has passed; when no answer comes for
/// `watchdog_timeout_s` the step is re-sent (the pipeline may not have been subscribed yet), and
/// after `watchdog_max_resends` re-sends it advances without one (e.g. under teleop). Without
/// lockstep it advances on the pacing deadline alone. Not thread-safe.
class LockstepGate {
 public:
  explicit LockstepGate(const LockstepConfig& config);

  /// The step `step` has just been published at wall time `wall_s` (a re-send included).
  void OnPublished(std::int64_t step, double wall_s);
  /// A command answering `for_step` arrived; returns false (ignored) for any other step.
  bool OnCommand(std::int64_t for_step);
  /// Decides the next action at wall time `wall_s`; `*wait_s` is how long to sleep on kWait.
  GateAction Poll(double wall_s, double* wait_s);

  std::int64_t step() const { return step_; }
  bool answered() const { return answered_; }
  int resends_of_step() const { return resends_; }
  /// Restarts pacing (after a reset or a pause) from step `step` at wall time `wall_s`.
  void Restart(std::int64_t step, double wall_s);

 private:
  double Deadline() const;

  LockstepConfig config_;
  std::int64_t step_ = -1;
  bool answered_ = false;
  int resends_ = 0;
  double last_publish_wall_s_ = 0.0;
  double pace_origin_wall_s_ = 0.0;
  std::int64_t pace_origin_step_ = 0;
  bool pacing_started_ = false;
};

}  // namespace entropy_explorer::sim
