// Acks the simulator's steps on simulator/step_ack for a checker outside the lockstep ring. An
// unpaced simulator otherwise runs ahead of a checker in another process, and a publisher's
// queue (100 messages) then drops the oldest messages of that link: a step would arrive with its
// pose but without its odometry. With the ring's simulator at min_step_listeners 1 it waits for
// this checker's first ack before step 0 and stays at most step_listeners/max_lag_steps ahead.
#pragma once

#include <ros/ros.h>
#include <std_msgs/Header.h>

#include <string>

namespace entropy_explorer::test {

class StepAck {
 public:
  StepAck(ros::NodeHandle& nh, const std::string& name)
      : pub_(nh.advertise<std_msgs::Header>("simulator/step_ack", 100, /*latch=*/true)) {
    header_.frame_id = name;
    pub_.publish(header_);  // stamp 0: joining, no step taken in yet
  }

  /// Every message of the steps stamped up to `stamp` has arrived.
  void Ack(const ros::Time& stamp) {
    if (stamp <= header_.stamp) return;
    header_.stamp = stamp;
    pub_.publish(header_);
  }

 private:
  ros::Publisher pub_;
  std_msgs::Header header_;
};

}  // namespace entropy_explorer::test
