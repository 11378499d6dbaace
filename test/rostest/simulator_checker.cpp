// Acts as the pipeline for the simulator in lockstep: answers every step with a constant
// command, sends bad commands in between, and checks what the simulator published.
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/SimulatorStatus.h"

namespace {

const double kUx = 0.2, kUy = 0.1;  // m/s, the command every step is answered with

struct Recorder {
  std::map<std::string, std::set<std::uint64_t>> stamps;  // topic -> distinct stamps (ns)
  std::map<std::string, int> counts;
  sensor_msgs::LaserScan::ConstPtr last_scan;
  nav_msgs::Odometry::ConstPtr last_odom, first_odom;
  entropy_explorer::SimulatorStatus::ConstPtr last_status;
  void Note(const std::string& topic, const ros::Time& t) {
    stamps[topic].insert(t.toNSec());
    ++counts[topic];
  }
};

TEST(Simulator, LockstepPublishesEveryTopicOncePerStepAndIgnoresBadCommands) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  int steps = 60;
  pnh.getParam("steps", steps);
  Recorder rec;
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  ros::Publisher stamped_pub = nh.advertise<geometry_msgs::TwistStamped>("cmd_vel_stamped", 10);
  ros::Publisher plain_pub = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);

  auto clock_sub = nh.subscribe<rosgraph_msgs::Clock>("/clock", 100, [&](const rosgraph_msgs::Clock::ConstPtr& m) {
    rec.Note("clock", m->clock);
  });
  auto odom_sub = nh.subscribe<nav_msgs::Odometry>("odom", 100, [&](const nav_msgs::Odometry::ConstPtr& m) {
    rec.Note("odom", m->header.stamp);
    if (!rec.first_odom) rec.first_odom = m;
    rec.last_odom = m;
  });
  auto truth_sub = nh.subscribe<nav_msgs::Odometry>("ground_truth", 100, [&](const nav_msgs::Odometry::ConstPtr& m) {
    rec.Note("ground_truth", m->header.stamp);
  });
  auto scan_sub = nh.subscribe<sensor_msgs::LaserScan>("scan", 100, [&](const sensor_msgs::LaserScan::ConstPtr& m) {
    rec.Note("scan", m->header.stamp);
    rec.last_scan = m;
  });
  auto beacon_sub = nh.subscribe<entropy_explorer::BeaconObservations>(
      "beacons/observed", 100, [&](const entropy_explorer::BeaconObservations::ConstPtr& m) {
        rec.Note("beacons/observed", m->header.stamp);
      });
  // simulator/status is the last message of a step: answer the step there.
  int answered = 0;
  auto status_sub = nh.subscribe<entropy_explorer::SimulatorStatus>(
      "simulator/status", 100, [&](const entropy_explorer::SimulatorStatus::ConstPtr& m) {
        rec.Note("simulator/status", m->header.stamp);
        rec.last_status = m;
        if (static_cast<int>(m->step) >= steps) return;
        if (m->step == 10) {
          geometry_msgs::Twist bad;
          bad.linear.x = std::numeric_limits<double>::quiet_NaN();
          plain_pub.publish(bad);
          geometry_msgs::Twist too_fast;
          too_fast.linear.x = 100.0;
          plain_pub.publish(too_fast);
          geometry_msgs::TwistStamped bad_stamped;
          bad_stamped.header.stamp = m->header.stamp;
          bad_stamped.twist.linear.y = std::numeric_limits<double>::infinity();
          stamped_pub.publish(bad_stamped);
        }
        geometry_msgs::TwistStamped u;
        u.header.stamp = m->header.stamp;
        u.twist.linear.x = kUx;
        u.twist.linear.y = kUy;
        stamped_pub.publish(u);
        ++answered;
      });

  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(90.0);
  while (ros::ok() && ros::WallTime::now() < give_up &&
         !(rec.last_status && static_cast<int>(rec.last_status->step) >= steps)) {
    ros::spinOnce();
    ros::WallDuration(0.001).sleep();
  }
  ros::WallDuration(0.3).sleep();
  ros::spinOnce();
  ASSERT_TRUE(rec.last_status) << "no simulator/status received";
  ASSERT_GE(static_cast<int>(rec.last_status->step), steps) << "the simulator did not reach the step";

  // Every topic carries every step 0..steps exactly (re-sends repeat a stamp, never skip one).
  const std::uint64_t first = *rec.stamps["simulator/status"].begin();
  const std::uint64_t dt_ns = 100000000;
  for (const std::string topic : {"clock", "odom", "ground_truth", "scan", "beacons/observed", "simulator/status"}) {
    const auto& s = rec.stamps[topic];
    ASSERT_GE(s.size(), static_cast<size_t>(steps + 1)) << topic;
    std::uint64_t expect = first;
    for (std::uint64_t t : s) {
      if (t > first + dt_ns * steps) break;
      EXPECT_EQ(t, expect) << topic << " skipped a step";
      expect += dt_ns;
    }
    EXPECT_LE(rec.counts[topic], static_cast<int>(s.size()) + static_cast<int>(rec.last_status->watchdog_resends))
        << topic << ": more messages than steps plus re-sends";
  }
  EXPECT_EQ(rec.last_status->watchdog_advances, 0u) << "lockstep must never advance without an answer here";

  // The scan is a REP 117 LaserScan in base_link.
  ASSERT_TRUE(rec.last_scan);
  EXPECT_EQ(rec.last_scan->header.frame_id, "base_link");
  EXPECT_EQ(rec.last_scan->ranges.size(), 120u);
  EXPECT_NEAR(rec.last_scan->angle_min, -M_PI, 1e-6);
  for (float r : rec.last_scan->ranges) {
    EXPECT_TRUE(std::isinf(r) || (r >= rec.last_scan->range_min && r <= rec.last_scan->range_max)) << r;
  }

  // Bad commands were rejected and counted, and changed nothing: naive odometry is the exact
  // integral of the accepted commands, so it sits at start + steps * u * dt.
  EXPECT_GE(rec.last_status->rejected_commands, 3u);
  ASSERT_TRUE(rec.last_odom && rec.first_odom);
  const double n = static_cast<double>(rec.last_odom->header.stamp.toNSec() - first) / dt_ns;
  EXPECT_NEAR(rec.last_odom->pose.pose.position.x, rec.first_odom->pose.pose.position.x + n * kUx * 0.1, 1e-9);
  EXPECT_NEAR(rec.last_odom->pose.pose.position.y, rec.first_odom->pose.pose.position.y + n * kUy * 0.1, 1e-9);

  // The tf tree map -> odom -> base_link and map -> base_link_truth is complete at a step stamp.
  ros::Time t;
  t.fromNSec(first + dt_ns * (steps - 2));
  std::string error;
  EXPECT_TRUE(tf_buffer.canTransform("map", "base_link", t, ros::Duration(0), &error)) << error;
  EXPECT_TRUE(tf_buffer.canTransform("map", "base_link_truth", t, ros::Duration(0), &error)) << error;
  EXPECT_TRUE(tf_buffer.canTransform("odom", "base_link", t, ros::Duration(0), &error)) << error;
}

// Drives `steps` steps with a step-dependent command and returns the true positions, bit for bit.
std::vector<std::pair<double, double>> DriveFromReset(ros::NodeHandle& nh, int steps) {
  std::vector<std::pair<double, double>> truth;
  std::int64_t last_answered = -1;
  ros::Publisher pub = nh.advertise<geometry_msgs::TwistStamped>("cmd_vel_stamped", 10);
  auto truth_sub = nh.subscribe<nav_msgs::Odometry>("ground_truth", 1000, [&](const nav_msgs::Odometry::ConstPtr& m) {
    const std::int64_t k = (static_cast<std::int64_t>(m->header.stamp.toNSec()) - 1000000000LL) / 100000000LL;
    if (k == static_cast<std::int64_t>(truth.size())) truth.emplace_back(m->pose.pose.position.x, m->pose.pose.position.y);
  });
  auto status_sub = nh.subscribe<entropy_explorer::SimulatorStatus>(
      "simulator/status", 1000, [&](const entropy_explorer::SimulatorStatus::ConstPtr& m) {
        const auto k = static_cast<std::int64_t>(m->step);
        if (k <= last_answered || k >= steps) return;
        last_answered = k;
        geometry_msgs::TwistStamped u;
        u.header.stamp = m->header.stamp;
        u.twist.linear.x = 0.6 * std::cos(0.05 * k);
        u.twist.linear.y = 0.6 * std::sin(0.05 * k);
        pub.publish(u);
      });
  while (pub.getNumSubscribers() == 0 && ros::ok()) ros::WallDuration(0.01).sleep();
  ros::ServiceClient reset = nh.serviceClient<std_srvs::Trigger>("simulator/reset");
  std_srvs::Trigger call;
  EXPECT_TRUE(reset.waitForExistence(ros::Duration(10.0)));
  EXPECT_TRUE(reset.call(call) && call.response.success);
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && static_cast<int>(truth.size()) < steps && ros::WallTime::now() < give_up) {
    ros::spinOnce();
    ros::WallDuration(0.0005).sleep();
  }
  return truth;
}

TEST(Simulator, ResetAndTheSameCommandsReproduceTheTrajectoryBitForBit) {
  ros::NodeHandle nh;
  const int steps = 80;
  const auto first = DriveFromReset(nh, steps);
  const auto second = DriveFromReset(nh, steps);
  ASSERT_EQ(first.size(), static_cast<size_t>(steps));
  ASSERT_EQ(second.size(), static_cast<size_t>(steps));
  int moved = 0;
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(first[k].first, second[k].first) << "step " << k;
    EXPECT_EQ(first[k].second, second[k].second) << "step " << k;
    if (k > 0 && first[k] != first[k - 1]) ++moved;
  }
  EXPECT_GT(moved, steps / 2) << "the robot must actually have moved";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "simulator_checker");
  return RUN_ALL_TESTS();
}
