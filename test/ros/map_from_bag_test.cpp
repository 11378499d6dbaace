// map_from_bag on bags written here: a moving robot with a yawed, offset laser in front of a
// wall (known answer), scans without a pose, bad scans, and every failure exit.
#include "entropy_explorer/ros/map_from_bag.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <string>

namespace entropy_explorer {
namespace {

constexpr double kWallX = 3.05;         // a wall along x = 3.05 (a cell centre on the 0.1 m grid)
constexpr double kMountX = 0.2;         // the laser sits 0.2 m ahead of base_link
constexpr double kMountYaw = M_PI / 2;  // and is turned +90 deg
constexpr int kBeams = 360;

std::string TempDir() {
  char pattern[] = "/tmp/map_from_bag_test_XXXXXX";
  const char* dir = mkdtemp(pattern);
  return dir ? dir : "/tmp";
}

geometry_msgs::TransformStamped Tf(const std::string& parent, const std::string& child, double t_s,
                                   double x, double y, double yaw) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.header.stamp = ros::Time(t_s);
  t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.rotation.w = std::cos(yaw / 2);
  t.transform.rotation.z = std::sin(yaw / 2);
  return t;
}

Vec2 BasePosition(double t_s) { return Vec2(0.03 + (t_s - 1.0), 0.03); }

/// The scan the laser sees at time t: beams from -pi in the laser frame, the wall ahead in map x.
sensor_msgs::LaserScan WallScan(double t_s, const std::string& frame = "laser") {
  sensor_msgs::LaserScan s;
  s.header.stamp = ros::Time(t_s);
  s.header.frame_id = frame;
  s.angle_min = static_cast<float>(-M_PI);
  s.angle_increment = static_cast<float>(2 * M_PI / kBeams);
  s.angle_max = s.angle_min + s.angle_increment * (kBeams - 1);
  s.range_min = 0.1f;
  s.range_max = 5.0f;
  const double ox = BasePosition(t_s).x() + kMountX;
  for (int i = 0; i < kBeams; ++i) {
    const double map_angle = kMountYaw + s.angle_min + i * static_cast<double>(s.angle_increment);
    const double c = std::cos(map_angle);
    const double r = c > 1e-6 ? (kWallX - ox) / c : std::numeric_limits<double>::infinity();
    s.ranges.push_back(r < s.range_max ? static_cast<float>(r)
                                       : std::numeric_limits<float>::infinity());
  }
  s.ranges[7] = std::numeric_limits<float>::quiet_NaN();  // REP 117: an invalid reading
  return s;
}

/// Writes the wall bag: tf at 10 Hz for t in [1, 2], the static mount, 11 good scans and 3 bad.
std::string WriteWallBag(const std::string& dir, bool with_tf = true) {
  const std::string path = dir + (with_tf ? "/wall.bag" : "/no_tf.bag");
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  if (with_tf) {
    tf2_msgs::TFMessage mount;
    mount.transforms.push_back(Tf("base_link", "laser", 0.0, kMountX, 0.0, kMountYaw));
    bag.write("/tf_static", ros::Time(0.9), mount);
  }
  for (int k = 0; k <= 10; ++k) {
    const double t = 1.0 + 0.1 * k;
    if (with_tf) {
      tf2_msgs::TFMessage tf;
      const Vec2 p = BasePosition(t);
      tf.transforms.push_back(Tf("map", "base_link", t, p.x(), p.y(), 0.0));
      bag.write("/tf", ros::Time(t), tf);
    }
    bag.write("/scan", ros::Time(t + 0.01), WallScan(t));
  }
  bag.write("/scan", ros::Time(2.1), WallScan(0.5));              // before the first tf
  bag.write("/scan", ros::Time(2.1), WallScan(1.55, "nowhere"));  // a frame tf never had
  sensor_msgs::LaserScan bad = WallScan(1.45);
  bad.angle_min = std::numeric_limits<float>::quiet_NaN();
  bag.write("/scan", ros::Time(2.1), bad);
  std_msgs::String text;
  text.data = "not a scan";
  bag.write("/chatter", ros::Time(2.1), text);
  bag.close();
  return path;
}

class MapFromBagTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::Time::init();
    dir_ = TempDir();
  }
  ros_mapping::MapFromBagOptions Options(const std::string& bag) const {
    ros_mapping::MapFromBagOptions o;
    o.bag_path = bag;
    o.out_prefix = dir_ + "/map";
    return o;
  }
  std::string dir_;
};

TEST_F(MapFromBagTest, BuildsTheWallFromAYawedOffsetLaserAndCountsWhatItSkipped) {
  size_t last_done = 0, last_total = 0, calls = 0;
  const auto report =
      ros_mapping::MapFromBag(Options(WriteWallBag(dir_)), [&](size_t done, size_t total) {
        EXPECT_GE(done, last_done);
        last_done = done;
        last_total = total;
        ++calls;
      });
  ASSERT_EQ(report.status, ros_mapping::MapFromBagStatus::kOk) << report.error;
  EXPECT_EQ(report.ExitCode(), 0);
  EXPECT_EQ(report.scan_topic, "/scan");
  EXPECT_EQ(report.scans_total, 14u);
  EXPECT_EQ(report.scans_used, 11u);
  EXPECT_EQ(report.scans_skipped(), 3u);
  EXPECT_EQ(report.skipped.at("no pose at the scan's stamp (tf extrapolation)"), 1u);
  EXPECT_EQ(report.skipped.at("frame unknown to tf"), 1u);
  EXPECT_EQ(report.skipped.at("invalid scan: non-finite angle_min or angle_increment"), 1u);
  EXPECT_EQ(report.tf_transforms, 12u);
  EXPECT_EQ(last_done, 14u);
  EXPECT_EQ(last_total, 14u);
  EXPECT_GE(calls, 14u);
  EXPECT_LT(report.normalized_entropy, 1.0);
  ASSERT_EQ(report.files.size(), 3u);
  const std::string summary = ros_mapping::FormatReport(report);
  EXPECT_NE(summary.find("used 11, skipped 3"), std::string::npos) << summary;
  EXPECT_NE(summary.find("frame unknown to tf"), std::string::npos) << summary;

  // The map fits the data: the rays span x from 0.23 - 5 (range_max behind the first pose) to
  // the wall, y over +-5 m; plus the 1 m margin each side and at most a cell of alignment.
  const GridInfo& info = report.grid;
  EXPECT_TRUE(info.Contains(info.WorldToCell(Vec2(0.0, 0.0))));
  EXPECT_TRUE(info.Contains(info.WorldToCell(Vec2(kWallX, 0.0))));
  EXPECT_NEAR(info.origin.x(), 0.23 - 5.0 - 1.0, 0.1 + 1e-9);
  EXPECT_LE(info.width * info.resolution_m, (kWallX - (0.23 - 5.0)) + 2.0 + 0.2);
  EXPECT_LE(info.height * info.resolution_m, 10.0 + 2.0 + 0.2);

  // Read the saved pair back as map_server would.
  const YAML::Node yaml = YAML::LoadFile(report.files[1]);
  const double res = yaml["resolution"].as<double>();
  const auto origin = yaml["origin"].as<std::vector<double>>();
  const cv::Mat pgm = cv::imread(report.files[0], cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(pgm.empty());
  EXPECT_EQ(pgm.cols, info.width);
  EXPECT_EQ(pgm.rows, info.height);
  const auto pixel = [&](double x, double y) {
    const int cx = static_cast<int>(std::floor((x - origin[0]) / res));
    const int cy = static_cast<int>(std::floor((y - origin[1]) / res));
    return static_cast<int>(pgm.at<uint8_t>(pgm.rows - 1 - cy, cx));
  };
  for (double y = -0.95; y < 1.0; y += 0.1) {
    EXPECT_EQ(pixel(kWallX, y), 0) << "wall cell at y = " << y;
    EXPECT_EQ(pixel(kWallX - 0.2, y), 254) << "free cell before the wall (the laser's 0.2 m "
                                              "offset, if ignored, would put the wall here)";
    EXPECT_EQ(pixel(2.05, y), 254) << "free cell at y = " << y;
    EXPECT_EQ(pixel(kWallX + 0.3, y), 205) << "behind the wall nothing is seen, y = " << y;
  }
  std::ifstream bt(report.files[2], std::ios::binary);
  std::string first_line;
  std::getline(bt, first_line);
  EXPECT_EQ(first_line, "# Octomap OcTree binary file");
}

TEST_F(MapFromBagTest, MissingOrUnreadableBag) {
  auto report = ros_mapping::MapFromBag(Options(dir_ + "/missing.bag"));
  EXPECT_EQ(report.status, ros_mapping::MapFromBagStatus::kBagUnreadable);
  EXPECT_EQ(report.ExitCode(), 3);
  EXPECT_EQ(report.error, dir_ + "/missing.bag: no such bag file");
  const std::string junk = dir_ + "/junk.bag";
  std::ofstream(junk) << "this is not a bag\n";
  report = ros_mapping::MapFromBag(Options(junk));
  EXPECT_EQ(report.status, ros_mapping::MapFromBagStatus::kBagUnreadable);
  EXPECT_NE(report.error.find("cannot read the bag"), std::string::npos) << report.error;
}

TEST_F(MapFromBagTest, NoScansOnTheTopicListsTheScanTopics) {
  const std::string bag = WriteWallBag(dir_);
  auto options = Options(bag);
  options.scan_topic = "laser";
  auto report = ros_mapping::MapFromBag(options);
  EXPECT_EQ(report.status, ros_mapping::MapFromBagStatus::kNoScans);
  EXPECT_EQ(report.ExitCode(), 4);
  EXPECT_EQ(report.error, "no sensor_msgs/LaserScan messages on topic 'laser' in " + bag +
                              "; LaserScan topics in the bag: /scan");
  options.scan_topic = "/chatter";
  report = ros_mapping::MapFromBag(options);
  EXPECT_EQ(report.status, ros_mapping::MapFromBagStatus::kNoScans);
  EXPECT_NE(report.error.find("(the topic has type std_msgs/String)"), std::string::npos)
      << report.error;
}

TEST_F(MapFromBagTest, NoUsableScanWithoutTf) {
  const auto report = ros_mapping::MapFromBag(Options(WriteWallBag(dir_, false)));
  EXPECT_EQ(report.status, ros_mapping::MapFromBagStatus::kNoScanUsed);
  EXPECT_EQ(report.ExitCode(), 5);
  EXPECT_EQ(report.scans_total, 14u);
  EXPECT_EQ(report.scans_used, 0u);
  EXPECT_NE(report.error.find("the bag has no /tf or /tf_static transforms"), std::string::npos)
      << report.error;
  EXPECT_TRUE(report.files.empty());
}

TEST_F(MapFromBagTest, WrongFramesAreReportedWithTheBagsFrames) {
  auto options = Options(WriteWallBag(dir_));
  options.fixed_frame = "odom";
  const auto report = ros_mapping::MapFromBag(options);
  EXPECT_EQ(report.status, ros_mapping::MapFromBagStatus::kNoScanUsed);
  EXPECT_EQ(report.skipped.at("frame unknown to tf"), 13u);  // all but the NaN-angle scan
  EXPECT_NE(report.error.find("frames in the bag's tf"), std::string::npos) << report.error;
  EXPECT_NE(report.error.find("base_link"), std::string::npos) << report.error;
}

TEST_F(MapFromBagTest, UnwritableOutputAndBadOptions) {
  auto options = Options(WriteWallBag(dir_));
  options.out_prefix = dir_ + "/no/such/dir/map";
  auto report = ros_mapping::MapFromBag(options);
  EXPECT_EQ(report.status, ros_mapping::MapFromBagStatus::kWriteFailed);
  EXPECT_EQ(report.ExitCode(), 6);
  EXPECT_NE(report.error.find("does not exist"), std::string::npos) << report.error;

  options = Options(options.bag_path);
  options.resolution_m = 0.001;  // ~10 m x 10 m of data: 1e8 cells
  report = ros_mapping::MapFromBag(options);
  EXPECT_EQ(report.status, ros_mapping::MapFromBagStatus::kGridTooLarge);
  EXPECT_EQ(report.ExitCode(), 7);
  EXPECT_NE(report.error.find("coarser --resolution"), std::string::npos) << report.error;

  options = Options("");
  options.out_prefix = "";
  options.resolution_m = 0.0;
  report = ros_mapping::MapFromBag(options);
  EXPECT_EQ(report.status, ros_mapping::MapFromBagStatus::kBadOptions);
  EXPECT_EQ(report.ExitCode(), 2);
  EXPECT_NE(report.error.find("no bag file given"), std::string::npos) << report.error;
  EXPECT_NE(report.error.find("--out"), std::string::npos) << report.error;
  EXPECT_NE(report.error.find("resolution"), std::string::npos) << report.error;
}

}  // namespace
}  // namespace entropy_explorer
