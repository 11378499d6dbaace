#pragma once

#include <ros/time.h>

#include <cstdint>

namespace entropy_explorer::ros_ring {

/// How a step's stamp compares with the last step a ring nodelet answered. In lockstep the
/// simulator re-sends a step it got no answer to (its watchdog), so the same stamp can arrive
/// twice; a stamp older than the last answered one is stale.
enum class StepArrival {
  kNew,     ///< later than the last answered step (or the first): compute it
  kResent,  ///< the last answered step again: answer with the stored output, compute nothing
  kOld,     ///< older than the last answered step: drop it
};

/// The ring's per-nodelet stamp bookkeeping, shared by every nodelet that answers steps:
/// Arrive() classifies (and counts) an incoming step, Answer() records the step that was
/// answered. Not thread-safe (each nodelet calls it from its own callback).
class StepStamps {
 public:
  /// Classifies `stamp` and counts re-sent and old arrivals. Records nothing.
  StepArrival Arrive(const ros::Time& stamp) {
    const StepArrival a = Classify(stamp);
    if (a == StepArrival::kResent) ++resent_;
    if (a == StepArrival::kOld) ++old_;
    return a;
  }
  /// Arrive() with the two answers every ring nodelet gives: `resend()` for a re-sent step,
  /// `drop()` for an old one. True only for a new step, which the caller then computes.
  template <typename Resend, typename Drop>
  bool Admit(const ros::Time& stamp, Resend resend, Drop drop) {
    switch (Arrive(stamp)) {
      case StepArrival::kResent:
        resend();
        return false;
      case StepArrival::kOld:
        drop();
        return false;
      case StepArrival::kNew:
        break;
    }
    return true;
  }
  /// The same classification without counting (for a second look at one step's stamp).
  StepArrival Classify(const ros::Time& stamp) const {
    if (!has_last_ || stamp > last_) return StepArrival::kNew;
    return stamp == last_ ? StepArrival::kResent : StepArrival::kOld;
  }
  /// Records `stamp` as the last answered step; returns the seconds since the previous one,
  /// or `first_dt_s` for the first step.
  double Answer(const ros::Time& stamp, double first_dt_s = 0.0) {
    const double dt = has_last_ ? (stamp - last_).toSec() : first_dt_s;
    last_ = stamp;
    has_last_ = true;
    return dt;
  }
  bool has_last() const { return has_last_; }
  /// The last answered step's stamp (zero before the first).
  const ros::Time& last() const { return last_; }
  std::uint32_t resent() const { return resent_; }
  std::uint32_t old() const { return old_; }

 private:
  bool has_last_ = false;
  ros::Time last_;
  std::uint32_t resent_ = 0;
  std::uint32_t old_ = 0;
};

}  // namespace entropy_explorer::ros_ring
