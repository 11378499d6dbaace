#pragma once

#include <ros/publisher.h>
#include <ros/time.h>

#include <boost/shared_ptr.hpp>
#include <functional>
#include <utility>
#include <vector>

#include "entropy_explorer/ros/step_stamps.h"

namespace entropy_explorer::ros_ring {

/// What a ring nodelet keeps of the steps it answers: the stamps (StepStamps) and the
/// messages it published as the answer to the last step, in the order it published them.
/// A re-sent step (the simulator's watchdog) is answered with exactly those messages again,
/// in the same order, and nothing is computed; an older one is dropped.
///
///   if (!ring_.Admit(stamp, [&] { /* after the re-send */ }, [&] { /* dropped */ })) return;
///   const double dt = ring_.Answer(stamp);
///   ... compute ...
///   ring_.Publish(stamp, first_pub_, first_msg);   // kept for a re-send
///   ring_.Publish(stamp, second_pub_, second_msg);
///
/// Not thread-safe (each nodelet calls it from its own callback).
class StepRing {
 public:
  /// True for a new step, which the caller then computes. A re-sent step gets the kept
  /// answer, then `after_resend()` (e.g. a status with fresh counters); an old one gets
  /// `drop()`. Both are counted in stamps().
  template <typename AfterResend, typename Drop>
  bool Admit(const ros::Time& stamp, AfterResend after_resend, Drop drop) {
    return stamps_.Admit(
        stamp,
        [&] {
          Republish();
          after_resend();
        },
        drop);
  }
  bool Admit(const ros::Time& stamp) {
    return Admit(stamp, [] {}, [] {});
  }
  /// Records `stamp` as the last answered step (StepStamps::Answer).
  double Answer(const ros::Time& stamp, double first_dt_s = 0.0) {
    return stamps_.Answer(stamp, first_dt_s);
  }

  /// Sends one message of the answer to step `stamp` (`send()` publishes it) and keeps it for
  /// a re-send. The first message for a new stamp replaces the previous step's answer.
  void Keep(const ros::Time& stamp, std::function<void()> send) {
    if (kept_.empty() || stamp != kept_stamp_) {
      kept_.clear();
      kept_stamp_ = stamp;
    }
    send();
    kept_.push_back(std::move(send));
  }
  /// Keep() for `msg` on `pub`: the re-send publishes the very same message.
  template <typename M>
  void Publish(const ros::Time& stamp, const ros::Publisher& pub,
               const boost::shared_ptr<M>& msg) {
    const boost::shared_ptr<const M> kept = msg;
    Keep(stamp, [pub, kept] { pub.publish(kept); });
  }
  /// Sends the kept answer again, in its order.
  void Republish() const {
    for (const std::function<void()>& send : kept_) send();
  }
  /// How many messages the last answer holds.
  std::size_t kept() const { return kept_.size(); }

  const StepStamps& stamps() const { return stamps_; }
  StepArrival Classify(const ros::Time& stamp) const { return stamps_.Classify(stamp); }
  const ros::Time& last() const { return stamps_.last(); }

 private:
  StepStamps stamps_;
  ros::Time kept_stamp_;
  std::vector<std::function<void()>> kept_;
};

}  // namespace entropy_explorer::ros_ring
