#include "entropy_explorer/ros/bag_recorder.h"

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/view.h>

#include <filesystem>
#include <string>
#include <vector>

#include "entropy_explorer/SimulatorStatus.h"

namespace entropy_explorer::ros_recorder {
namespace {

TEST(BagRecorderTest, SubscriptionOrderPutsSimulatorStatusLast) {
  const std::vector<TopicToRecord> order =
      SubscriptionOrder({"/clock", "simulator/status", "scan", "/map", "no/such_topic"});
  ASSERT_EQ(order.size(), 5u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"/clock", "rosgraph_msgs/Clock"},
      {"scan", "sensor_msgs/LaserScan"},
      {"/map", "nav_msgs/OccupancyGrid"},
      {"no/such_topic", ""},  // not recordable: no type, so no subscriber
      {"simulator/status", "entropy_explorer/SimulatorStatus"},
  };
  for (std::size_t i = 0; i < order.size(); ++i) {
    EXPECT_EQ(order[i].name, expected[i].first) << i;
    EXPECT_EQ(order[i].type, expected[i].second) << i;
  }
  EXPECT_EQ(SubscriptionOrder({"/simulator/status", "odom"}).back().name, "/simulator/status");
}

TEST(BagRecorderTest, EveryRecordableTypeHasASubscriber) {
  for (const ros_params::RecordableTopic& t : ros_params::RecordableTopics()) {
    EXPECT_TRUE(BagRecorder::CanSubscribe(t.type)) << t.name << " of type " << t.type;
  }
  EXPECT_FALSE(BagRecorder::CanSubscribe(""));
  EXPECT_FALSE(BagRecorder::CanSubscribe("std_msgs/String"));
}

TEST(BagRecorderTest, OwnStampOfEachKindOfMessage) {
  rosgraph_msgs::Clock clock;
  clock.clock = ros::Time(3.0);
  EXPECT_EQ(OwnStamp(clock), ros::Time(3.0));
  tf2_msgs::TFMessage tf;
  EXPECT_TRUE(OwnStamp(tf).isZero());
  tf.transforms.resize(2);
  tf.transforms[0].header.stamp = ros::Time(4.0);
  tf.transforms[1].header.stamp = ros::Time(5.0);
  EXPECT_EQ(OwnStamp(tf), ros::Time(4.0));
  visualization_msgs::MarkerArray markers;
  EXPECT_TRUE(OwnStamp(markers).isZero());
  markers.markers.resize(1);
  markers.markers[0].header.stamp = ros::Time(6.0);
  EXPECT_EQ(OwnStamp(markers), ros::Time(6.0));
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time(7.0);
  EXPECT_EQ(OwnStamp(odom), ros::Time(7.0));
  EXPECT_TRUE(OwnStamp(geometry_msgs::Twist()).isZero());
}

template <class M>
ros::MessageEvent<M const> Event(const M& m, const std::string& callerid, bool latching) {
  auto header = boost::make_shared<ros::M_string>();
  (*header)["callerid"] = callerid;
  if (latching) (*header)["latching"] = "1";
  return ros::MessageEvent<M const>(boost::make_shared<M const>(m), header, ros::Time(100.0));
}

nav_msgs::Odometry Odom(double stamp_s, double x) {
  nav_msgs::Odometry m;
  m.header.stamp = ros::Time(stamp_s);
  m.pose.pose.position.x = x;
  return m;
}

TEST(BagRecorderTest, WritesAtOwnStampsThenRenamesOnClose) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ee_bag_recorder";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ros_params::RecorderConfig config;
  config.bag = (dir / "run.bag").string();
  config.compression = "none";
  int errors = 0;
  BagRecorder recorder(config,
                       [&](const std::string&, std::uint64_t, const std::string&) { ++errors; });
  EXPECT_EQ(recorder.active_path(), config.bag + ".active");
  EXPECT_TRUE(std::filesystem::exists(config.bag + ".active"));

  geometry_msgs::Twist twist;
  twist.linear.x = 0.5;
  recorder.Write("/cmd_vel", Event(twist, "/controller", false));  // nothing stamped yet
  recorder.Write("/odom", Event(Odom(2.0, 1.0), "/simulator", false));
  recorder.Write("/cmd_vel", Event(twist, "/controller", false));       // at the latest stamp
  recorder.Write("/odom", Event(Odom(1.5, 2.0), "/simulator", false));  // older: its own
  recorder.Write("/cmd_vel", Event(twist, "/controller", false));       // latest is still 2 s
  SimulatorStatus status;
  status.header.stamp = ros::Time(2.5);
  recorder.Write("/simulator/status", Event(status, "/simulator", true));

  const std::optional<BagCloseReport> report = recorder.Close();
  ASSERT_TRUE(report);
  EXPECT_EQ(report->error, "");
  EXPECT_EQ(report->written, 6u);
  EXPECT_EQ(report->failed, 0u);
  EXPECT_EQ(report->topics, 3u);
  EXPECT_GT(report->size_mb, 0.0);
  EXPECT_EQ(errors, 0);
  EXPECT_FALSE(std::filesystem::exists(config.bag + ".active"));
  EXPECT_FALSE(recorder.Close());                                       // once
  recorder.Write("/odom", Event(Odom(9.0, 0.0), "/simulator", false));  // ignored

  rosbag::Bag bag(config.bag, rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::vector<std::pair<std::string, ros::Time>> written;
  for (const rosbag::MessageInstance& m : view) {
    written.emplace_back(m.getTopic(), m.getTime());
    if (m.getTopic() == "/simulator/status") {
      EXPECT_EQ(m.getDataType(), "entropy_explorer/SimulatorStatus");
      EXPECT_EQ(m.getCallerId(), "/simulator");
      EXPECT_TRUE(m.isLatching());
    }
    if (m.getTopic() == "/cmd_vel") {
      EXPECT_EQ(m.getCallerId(), "/controller");
      EXPECT_FALSE(m.isLatching());
      EXPECT_DOUBLE_EQ(m.instantiate<geometry_msgs::Twist>()->linear.x, 0.5);
    }
  }
  // The view is in time order; an unstamped message before any stamp is at the earliest time.
  const std::vector<std::pair<std::string, ros::Time>> expected = {
      {"/cmd_vel", ros::TIME_MIN},  {"/odom", ros::Time(1.5)},
      {"/odom", ros::Time(2.0)},    {"/cmd_vel", ros::Time(2.0)},
      {"/cmd_vel", ros::Time(2.0)}, {"/simulator/status", ros::Time(2.5)},
  };
  EXPECT_EQ(written, expected);
  bag.close();
  std::filesystem::remove_all(dir);
}

TEST(BagRecorderTest, UnwritablePathThrowsABagException) {
  ros_params::RecorderConfig config;
  config.bag = "/nonexistent_dir_for_ee_test/run.bag";
  EXPECT_THROW(BagRecorder(config, nullptr), rosbag::BagException);
}

}  // namespace
}  // namespace entropy_explorer::ros_recorder
