// Calls the exploration services of a running exploration and checks each one's answer and
// its effect on exploration/status: pause -> "paused" (no goal), resume -> "exploring",
// stop -> "stopped" with stop_reason "stopped_by_user", and a resume after the stop fails.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <mutex>
#include <string>

#include "entropy_explorer/ExplorationStatus.h"

namespace {

using entropy_explorer::ExplorationStatus;

class StatusWatch {
 public:
  explicit StatusWatch(ros::NodeHandle& nh)
      : sub_(nh.subscribe("exploration/status", 100, &StatusWatch::On, this)) {}
  // Waits (sim time runs in lockstep, so wall time bounds it) until a status in `state` arrives
  // after this call; returns it, or a null pointer after `wall_s` seconds.
  ExplorationStatus::ConstPtr WaitFor(const std::string& state, double wall_s) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_.reset();
      wanted_ = state;
    }
    const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(wall_s);
    while (ros::ok() && ros::WallTime::now() < give_up) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (last_) return last_;
      }
      ros::WallDuration(0.01).sleep();
    }
    return nullptr;
  }

 private:
  void On(const ExplorationStatus::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!last_ && msg->state == wanted_) last_ = msg;
  }
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::string wanted_;
  ExplorationStatus::ConstPtr last_;
};

std_srvs::Trigger::Response Call(ros::NodeHandle& nh, const std::string& name) {
  ros::ServiceClient client = nh.serviceClient<std_srvs::Trigger>(name);
  EXPECT_TRUE(client.waitForExistence(ros::Duration(30.0))) << name;
  std_srvs::Trigger call;
  EXPECT_TRUE(client.call(call)) << name;
  return call.response;
}

TEST(ExplorationServices, PauseResumeAndStopAnswerAndChangeTheState) {
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  StatusWatch watch(nh);
  ASSERT_TRUE(watch.WaitFor("exploring", 60.0)) << "exploration never reported 'exploring'";

  std_srvs::Trigger::Response r = Call(nh, "exploration/pause");
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.message, "exploration paused");
  const ExplorationStatus::ConstPtr paused = watch.WaitFor("paused", 30.0);
  ASSERT_TRUE(paused) << "no 'paused' status after exploration/pause";
  EXPECT_FALSE(paused->has_goal);

  r = Call(nh, "exploration/resume");
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.message, "exploration resumed");
  EXPECT_TRUE(watch.WaitFor("exploring", 30.0)) << "no 'exploring' status after resume";

  r = Call(nh, "exploration/stop");
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.message, "exploration stopped by the user");
  const ExplorationStatus::ConstPtr stopped = watch.WaitFor("stopped", 30.0);
  ASSERT_TRUE(stopped) << "no 'stopped' status after exploration/stop";
  EXPECT_EQ(stopped->stop_reason, "stopped_by_user");

  r = Call(nh, "exploration/resume");
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message, "exploration has stopped and cannot resume");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "exploration_services_checker");
  return RUN_ALL_TESTS();
}
