#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::sim {

/// Listeners outside the lockstep ring (a checker in another process, a recorder) that take in
/// every step's messages. ROS drops the oldest message of a link whose queue is full, and an
/// unpaced simulator outruns a listener the ring does not wait for; a listener that acks the
/// steps it has taken in keeps the simulator at most `max_lag_steps` ahead of it.
struct StepListenerConfig {
  int max_lag_steps = 20;   // newest published step minus the listener's acked step, at most
  double timeout_s = 5.0;   // wall seconds a listener may hold the simulator; then it is dropped

  ValidationErrors Validate() const;
};

/// Tracks the listeners' acks and decides whether the next step must wait. Free of ROS and of
/// clocks: the caller passes the wall time. Not thread-safe.
class StepListeners {
 public:
  explicit StepListeners(const StepListenerConfig& config);

  /// `name` has taken in every message of the steps up to `step` (-1: none yet, it is joining).
  /// A listener is known from its first ack on; a dropped listener that acks again rejoins.
  void OnAck(const std::string& name, std::int64_t step, double wall_s = 0.0);
  /// Whether publishing `next_step` must wait for a listener more than `max_lag_steps` behind.
  /// A listener that has held the simulator for longer than `timeout_s` is dropped (it stopped
  /// or hung): its name is appended to `*dropped`, and it holds nothing any more.
  bool Holds(std::int64_t next_step, double wall_s, std::vector<std::string>* dropped);
  /// Forgets the listeners' acks after the simulator restarted from step 0 (a reset); they stay
  /// known and start again from "none yet".
  void Restart();
  /// Whether a listener that has acked less than `step` acked something within the last
  /// `quiet_s` wall seconds: at the end of a run, the simulator waits while this holds, so a
  /// listener still at work (the metrics nodelet) takes in the last steps, and one that has
  /// stopped (a checker that is done) holds nothing.
  bool Catching(std::int64_t step, double wall_s, double quiet_s) const;

  std::size_t size() const { return listeners_.size(); }
  unsigned dropped_total() const { return dropped_total_; }

 private:
  struct Listener {
    std::int64_t acked = -1;
    double acked_at_s = 0.0;
    bool holding = false;
    double holding_since_s = 0.0;
  };
  StepListenerConfig config_;
  std::map<std::string, Listener> listeners_;
  unsigned dropped_total_ = 0;
};

}  // namespace entropy_explorer::sim
