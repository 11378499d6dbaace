// Acks the simulator's steps on simulator/step_ack, for a listener off the lockstep ring (a
// checker in another process, the metrics nodelet). An unpaced simulator otherwise runs ahead of
// it: a publisher's queue (100 messages) drops the oldest messages of a remote link, and an
// in-process listener that is behind when the run ends never publishes what it had left. The
// simulator stays at most step_listeners/max_lag_steps ahead of each listener, waits for
// min_step_listeners of them before step 0, and at max_sim_time for those still at work.
#pragma once

#include <ros/ros.h>
#include <std_msgs/Header.h>

#include <string>

namespace entropy_explorer::ros_sim {

class StepAck {
 public:
  /// Joins as `name` (a latched ack with stamp 0: no step taken in yet).
  StepAck(ros::NodeHandle& nh, const std::string& name)
      : pub_(nh.advertise<std_msgs::Header>("simulator/step_ack", 100, /*latch=*/true)) {
    header_.frame_id = name;
    pub_.publish(header_);
  }

  /// Every message of the steps stamped up to `stamp` has been taken in.
  void Ack(const ros::Time& stamp) {
    if (stamp <= header_.stamp) return;
    header_.stamp = stamp;
    pub_.publish(header_);
  }

 private:
  ros::Publisher pub_;
  std_msgs::Header header_;
};

}  // namespace entropy_explorer::ros_sim
