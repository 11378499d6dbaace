// slam_from_bag on a slice of the Intel Research Lab log (files written, one TUM line per
// scan, relations error below the raw odometry's) and on small bags written here for every
// failure exit.
#include "entropy_explorer/ros/slam_from_bag.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "entropy_explorer/core/slam2d/trajectory.h"
#include "entropy_explorer/ros/bag_input.h"

namespace entropy_explorer {
namespace {

namespace fs = std::filesystem;
using ros_mapping::SlamFromBagStatus;

const std::string kSlamData = std::string(EE_SOURCE_DIR) + "/../shared/data/slam2d/";

std::string TempDir() {
  char pattern[] = "/tmp/slam_from_bag_test_XXXXXX";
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

double YawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
}

/// A scan inside a round room of radius 3 m: 180 beams, every one a return.
sensor_msgs::LaserScan RoundRoomScan(double t_s) {
  sensor_msgs::LaserScan s;
  s.header.stamp = ros::Time(t_s);
  s.header.frame_id = "laser";
  s.angle_min = static_cast<float>(-M_PI / 2);
  s.angle_increment = static_cast<float>(M_PI / 180);
  s.angle_max = s.angle_min + 179 * s.angle_increment;
  s.range_min = 0.1f;
  s.range_max = 10.0f;
  s.ranges.assign(180, 3.0f);
  return s;
}

/// A small bag: 10 scans at t = 1.0 .. 1.9 s (scan_offset_s later when given), odometry tf at
/// 10 Hz over [1, 2] s when `odometry`, the laser mount on /tf_static when `mount`.
std::string WriteSmallBag(const std::string& path, bool odometry, bool mount,
                          double scan_offset_s = 0.0) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  if (mount) {
    tf2_msgs::TFMessage m;
    m.transforms.push_back(Tf("base_link", "laser", 0.9, 0.1, 0.0, 0.0));
    bag.write("/tf_static", ros::Time(0.9), m);
  }
  for (int k = 0; k <= 10; ++k) {
    const double t = 1.0 + 0.1 * k;
    if (odometry) {
      tf2_msgs::TFMessage m;
      m.transforms.push_back(Tf("odom", "base_link", t, 0.01 * k, 0.0, 0.0));
      bag.write("/tf", ros::Time(t), m);
    }
    if (k < 10) bag.write("/scan", ros::Time(t + scan_offset_s), RoundRoomScan(t + scan_offset_s));
  }
  std_msgs::String text;
  text.data = "not a scan";
  bag.write("/chatter", ros::Time(1.5), text);
  bag.close();
  return path;
}

class SlamFromBagTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::Time::init();
    dir_ = TempDir();
  }
  void TearDown() override { fs::remove_all(dir_); }
  ros_mapping::SlamFromBagOptions Options(const std::string& bag) const {
    ros_mapping::SlamFromBagOptions o;
    o.bag_path = bag;
    o.out_prefix = dir_ + "/slam";
    return o;
  }
  std::string dir_;
};

// ---- A slice of the Intel log ---------------------------------------------------------------

/// The first `scans` scans of `source`, every /tf message up to the last one's stamp + 1 s and
/// /tf_static, copied into `path`.
void CopySlice(const std::string& source, const std::string& path, int scans) {
  rosbag::Bag in;
  in.open(source, rosbag::bagmode::Read);
  ros::Time end;
  int n = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(in, rosbag::TopicQuery("/scan"))) {
    if (++n == scans) {
      end = m.instantiate<sensor_msgs::LaserScan>()->header.stamp + ros::Duration(1.0);
      break;
    }
  }
  ASSERT_EQ(n, scans) << source << " has fewer scans";
  rosbag::Bag out(path, rosbag::bagmode::Write);
  for (const rosbag::MessageInstance& m : rosbag::View(in, rosbag::TopicQuery("/tf_static"))) {
    out.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
  }
  int written = 0;
  rosbag::View view(in, rosbag::TopicQuery(std::vector<std::string>{"/scan", "/tf"}), ros::TIME_MIN,
                    end);
  for (const rosbag::MessageInstance& m : view) {
    if (m.getTopic() == "/scan") {
      if (written++ >= scans) continue;
    } else {
      const auto tf = m.instantiate<tf2_msgs::TFMessage>();
      if (!tf || tf->transforms.empty() || tf->transforms.front().header.stamp > end) continue;
    }
    out.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
  }
  out.close();
}

/// base_link in odom at each scan's stamp, from the bag's own tf (the raw odometry).
std::vector<slam2d::StampedPose2> OdometryAtScans(const std::string& path) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Read);
  const auto tf = ros_mapping::LoadBagTf(bag, nullptr);
  std::vector<slam2d::StampedPose2> out;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/scan"))) {
    const ros::Time stamp = m.instantiate<sensor_msgs::LaserScan>()->header.stamp;
    try {
      const auto t = tf->lookupTransform("odom", "base_link", stamp);
      out.push_back({stamp.toSec(), Pose2{t.transform.translation.x, t.transform.translation.y,
                                          YawOf(t.transform.rotation)}});
    } catch (const tf2::TransformException&) {
    }
  }
  return out;
}

std::size_t CountLines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n;
}

TEST_F(SlamFromBagTest, IntelSliceBeatsTheOdometryOnTheReferenceRelations) {
  const std::string intel = kSlamData + "intel.bag";
  const std::string relations_path = kSlamData + "intel.relations";
  if (!fs::exists(intel) || !fs::exists(relations_path)) {
    FAIL() << "missing " << intel << " or " << relations_path
           << ": make test needs the project's shared/ folder beside the clone (README)";
  }
  constexpr int kScans = 300;
  const std::string slice = dir_ + "/intel_300.bag";
  CopySlice(intel, slice, kScans);
  if (HasFatalFailure()) return;

  const auto report = ros_mapping::SlamFromBag(Options(slice));
  ASSERT_EQ(report.status, SlamFromBagStatus::kOk) << report.error;
  EXPECT_EQ(report.ExitCode(), 0);
  EXPECT_EQ(report.scans_total, static_cast<std::size_t>(kScans));
  EXPECT_EQ(report.scans_used + report.scans_skipped(), report.scans_total);
  EXPECT_GE(report.scans_used, kScans - 5u);  // measured: all 300
  EXPECT_GT(report.slam.nodes, 10u);
  ASSERT_EQ(report.files.size(), 5u);
  const std::string prefix = dir_ + "/slam";
  EXPECT_EQ(report.files[0], prefix + ".tum");
  EXPECT_EQ(report.files[1], prefix + ".odom.tum");
  EXPECT_EQ(CountLines(prefix + ".odom.tum"), report.scans_used);
  for (const std::string ext : {".tum", ".odom.tum", ".pgm", ".yaml", ".bt"}) {
    EXPECT_TRUE(fs::exists(prefix + ext)) << ext;
    EXPECT_GT(fs::file_size(prefix + ext), 0u) << ext;
  }
  EXPECT_EQ(CountLines(prefix + ".tum"), report.scans_used);
  std::vector<slam2d::StampedPose2> slam;
  std::string error;
  ASSERT_TRUE(slam2d::ReadTum(prefix + ".tum", &slam, &error)) << error;
  ASSERT_EQ(slam.size(), report.scans_used);
  const std::vector<slam2d::StampedPose2> odometry = OdometryAtScans(slice);
  ASSERT_EQ(odometry.size(), slam.size());
  for (std::size_t i = 0; i < slam.size(); ++i) {
    ASSERT_NEAR(slam[i].stamp_s, odometry[i].stamp_s, 1e-6) << "TUM line " << i;
  }

  // The reference relations whose both stamps fall inside the slice.
  std::vector<slam2d::Relation> all, inside;
  ASSERT_TRUE(slam2d::ReadRelations(relations_path, &all, &error)) << error;
  for (const slam2d::Relation& r : all) {
    if (std::min(r.t1_s, r.t2_s) >= slam.front().stamp_s &&
        std::max(r.t1_s, r.t2_s) <= slam.back().stamp_s) {
      inside.push_back(r);
    }
  }
  ASSERT_FALSE(inside.empty());
  const slam2d::RelationsErrorReport ours = slam2d::EvaluateRelations(slam, inside);
  const slam2d::RelationsErrorReport raw = slam2d::EvaluateRelations(odometry, inside);
  EXPECT_EQ(ours.matched, inside.size());
  EXPECT_EQ(raw.matched, inside.size());
  // Measured (4 relations, 300 of 300 scans used, 58 nodes, no local match rejected, no loop
  // closure yet): SLAM 0.038 m, 1.63 deg; odometry 0.074 m, 1.39 deg. A mirrored scan (beam
  // angles negated) gives 0.080 m, 13 deg with 46 matches rejected; a sweep turning the other
  // way (increment negated) 0.072 m, 4.3 deg, 50 rejected (SLAM is then nearly the odometry):
  // hence the margin, the rejections and a bound on the heading. The heading is not compared
  // with the odometry's: the local match's rotation prior (weight 40 at the correlative
  // search's 0.5 deg heading) holds the heading on that grid; without it (rotation_weight 0)
  // the slice gives 1.04 deg.
  EXPECT_LE(report.slam.local_matches_rejected, report.slam.nodes / 10);
  EXPECT_LT(ours.trans_mean_m, 0.75 * raw.trans_mean_m);
  EXPECT_LT(ours.rot_mean_deg, 3.0);

  const std::string summary = ros_mapping::FormatReport(report);
  EXPECT_NE(summary.find("loop closures: "), std::string::npos) << summary;
  EXPECT_NE(summary.find("x real time"), std::string::npos) << summary;
  EXPECT_GT(report.RealTimeFactor(), 0.0);
}

// ---- Failure exits --------------------------------------------------------------------------

TEST_F(SlamFromBagTest, MissingOrUnreadableBag) {
  auto report = ros_mapping::SlamFromBag(Options(dir_ + "/missing.bag"));
  EXPECT_EQ(report.status, SlamFromBagStatus::kBagUnreadable);
  EXPECT_EQ(report.ExitCode(), 3);
  EXPECT_EQ(report.error, dir_ + "/missing.bag: no such bag file");
  const std::string junk = dir_ + "/junk.bag";
  std::ofstream(junk) << "this is not a bag\n";
  report = ros_mapping::SlamFromBag(Options(junk));
  EXPECT_EQ(report.status, SlamFromBagStatus::kBagUnreadable);
  EXPECT_EQ(report.ExitCode(), 3);
  EXPECT_NE(report.error.find(junk + ": cannot read the bag"), std::string::npos) << report.error;
  EXPECT_FALSE(fs::exists(dir_ + "/slam.tum"));
}

TEST_F(SlamFromBagTest, NoScansOnTheTopic) {
  const std::string bag = WriteSmallBag(dir_ + "/small.bag", true, true);
  auto options = Options(bag);
  options.scan_topic = "base_scan";
  auto report = ros_mapping::SlamFromBag(options);
  EXPECT_EQ(report.status, SlamFromBagStatus::kNoScans);
  EXPECT_EQ(report.ExitCode(), 4);
  EXPECT_EQ(report.error, "no sensor_msgs/LaserScan messages on topic 'base_scan' in " + bag +
                              "; LaserScan topics in the bag: /scan");
  options.scan_topic = "/chatter";
  report = ros_mapping::SlamFromBag(options);
  EXPECT_EQ(report.ExitCode(), 4);
  EXPECT_NE(report.error.find("(the topic has type std_msgs/String)"), std::string::npos)
      << report.error;
  EXPECT_NE(ros_mapping::FormatReport(report).find("error: no sensor_msgs/LaserScan"),
            std::string::npos);
}

TEST_F(SlamFromBagTest, NoOdometryTfNamesTheBagsFrames) {
  // Scans and the laser mount, but no odom -> base_link.
  auto report = ros_mapping::SlamFromBag(Options(WriteSmallBag(dir_ + "/mount.bag", false, true)));
  EXPECT_EQ(report.status, SlamFromBagStatus::kNoOdometry);
  EXPECT_EQ(report.ExitCode(), 8);
  EXPECT_NE(report.error.find("no odometry in the bag's tf: no transform odom -> base_link"),
            std::string::npos)
      << report.error;
  EXPECT_NE(report.error.find("frames in the bag's tf"), std::string::npos) << report.error;
  EXPECT_NE(report.error.find("laser"), std::string::npos) << report.error;
  // Odometry under other frame names: the options say which.
  auto options = Options(WriteSmallBag(dir_ + "/small.bag", true, true));
  options.odom_frame = "wheel_odom";
  report = ros_mapping::SlamFromBag(options);
  EXPECT_EQ(report.ExitCode(), 8);
  EXPECT_NE(report.error.find("--odom-frame"), std::string::npos) << report.error;
  // No tf at all.
  report = ros_mapping::SlamFromBag(Options(WriteSmallBag(dir_ + "/bare.bag", false, false)));
  EXPECT_EQ(report.ExitCode(), 8);
  EXPECT_NE(report.error.find("the bag has no /tf or /tf_static transforms"), std::string::npos)
      << report.error;
  EXPECT_TRUE(report.files.empty());
  EXPECT_FALSE(fs::exists(dir_ + "/slam.tum"));
}

TEST_F(SlamFromBagTest, NoScanHasAPoseAtItsStamp) {
  // Odometry over [1, 2] s, scans 5 s later: every lookup extrapolates.
  const auto report =
      ros_mapping::SlamFromBag(Options(WriteSmallBag(dir_ + "/late.bag", true, true, 5.0)));
  EXPECT_EQ(report.status, SlamFromBagStatus::kNoScanUsed);
  EXPECT_EQ(report.ExitCode(), 5);
  EXPECT_EQ(report.scans_total, 10u);
  EXPECT_EQ(report.scans_used, 0u);
  EXPECT_NE(report.error.find("none of the 10 scans on /scan could be used"), std::string::npos)
      << report.error;
  EXPECT_NE(report.error.find("10 x no odometry at the scan's stamp"), std::string::npos)
      << report.error;
  EXPECT_TRUE(report.files.empty());
  EXPECT_FALSE(fs::exists(dir_ + "/slam.tum")) << "the placeholder output was left behind";
}

TEST_F(SlamFromBagTest, UnwritableOutput) {
  auto options = Options(WriteSmallBag(dir_ + "/small.bag", true, true));
  options.out_prefix = dir_ + "/no/such/dir/slam";
  const auto report = ros_mapping::SlamFromBag(options);
  EXPECT_EQ(report.status, SlamFromBagStatus::kWriteFailed);
  EXPECT_EQ(report.ExitCode(), 6);
  EXPECT_EQ(report.error, options.out_prefix + ".tum: cannot be written");
}

TEST_F(SlamFromBagTest, BadOptionsNameEachProblem) {
  ros_mapping::SlamFromBagOptions options;
  options.resolution_m = -1.0;
  options.max_range_m = -1.0;
  options.scan_topic = "/";
  options.slam.nodes_per_submap = 0;
  const auto report = ros_mapping::SlamFromBag(options);
  EXPECT_EQ(report.status, SlamFromBagStatus::kBadOptions);
  EXPECT_EQ(report.ExitCode(), 2);
  for (const char* part : {"no bag file given", "--out", "scan topic", "resolution must be > 0",
                           "max range must be >= 0", "slam: nodes_per_submap"}) {
    EXPECT_NE(report.error.find(part), std::string::npos) << part << " in: " << report.error;
  }
  // A negative resolution alone, with a bag that would otherwise work.
  auto one = Options(WriteSmallBag(dir_ + "/small.bag", true, true));
  one.resolution_m = -0.05;
  const auto single = ros_mapping::SlamFromBag(one);
  EXPECT_EQ(single.ExitCode(), 2);
  EXPECT_EQ(single.error,
            "resolution must be > 0 m (0 = the parameters', default 0.050000 m), got -0.050000");
  EXPECT_TRUE(ros_mapping::SlamFromBagOptions{}.Validate().size() == 2u)
      << "defaults lack only the bag and the output";
}

TEST_F(SlamFromBagTest, BadParamsFileIsBadOptionsNamingTheKey) {
  auto options = Options(WriteSmallBag(dir_ + "/small.bag", true, true));
  options.params_path = dir_ + "/params.yaml";
  std::ofstream(options.params_path) << "slam2d:\n  loop_every_nodes: often\n";
  const auto report = ros_mapping::SlamFromBag(options);
  EXPECT_EQ(report.ExitCode(), 2);
  EXPECT_EQ(report.error, options.params_path +
                              ": slam2d.loop_every_nodes: expected an integer, got 'often'");
  options.params_path = dir_ + "/missing.yaml";
  EXPECT_EQ(ros_mapping::SlamFromBag(options).error, options.params_path + ": cannot be read");
  // The shipped file is the defaults: the run is the same as without it.
  options.params_path = std::string(EE_SOURCE_DIR) + "/config/slam_from_bag.yaml";
  options.out_prefix = dir_ + "/with_params";
  const auto with = ros_mapping::SlamFromBag(options);
  options.params_path.clear();
  options.out_prefix = dir_ + "/without";
  const auto without = ros_mapping::SlamFromBag(options);
  ASSERT_EQ(with.ExitCode(), 0) << with.error;
  ASSERT_EQ(without.ExitCode(), 0) << without.error;
  EXPECT_EQ(with.slam.nodes, without.slam.nodes);
  EXPECT_EQ(with.grid, without.grid);
}

TEST_F(SlamFromBagTest, SubmapsTooLargeForTheResolutionAreBadOptions) {
  // 2 x 20 m submaps at 4 mm: 1e8 cells, beyond OccupancyGrid::kMaxCells. (This aborted the
  // tool with an uncaught std::invalid_argument from the first submap's grid.)
  auto options = Options(WriteSmallBag(dir_ + "/small.bag", true, true));
  options.resolution_m = 0.004;
  ros_mapping::SlamFromBagReport report;
  ASSERT_NO_THROW(report = ros_mapping::SlamFromBag(options));
  EXPECT_EQ(report.status, SlamFromBagStatus::kBadOptions);
  EXPECT_EQ(report.ExitCode(), 2);
  EXPECT_NE(report.error.find("slam: resolution_m and max_range_m"), std::string::npos)
      << report.error;
  EXPECT_FALSE(fs::exists(dir_ + "/slam.tum"));
  options.resolution_m = 0.01;  // fine at 20 m, too fine at 40 m
  options.max_range_m = 40.0;
  EXPECT_EQ(ros_mapping::SlamFromBag(options).ExitCode(), 2);
}

TEST_F(SlamFromBagTest, SmallBagRunsAndReportsEveryScan) {
  const auto report =
      ros_mapping::SlamFromBag(Options(WriteSmallBag(dir_ + "/small.bag", true, true)));
  ASSERT_EQ(report.status, SlamFromBagStatus::kOk) << report.error;
  EXPECT_EQ(report.scans_used, 10u);
  EXPECT_EQ(CountLines(dir_ + "/slam.tum"), 10u);
  EXPECT_EQ(report.tf_transforms, 12u);  // 11 odometry + the mount
  EXPECT_NEAR(report.log_duration_s, 0.9, 1e-6);
}

TEST(SlamFromBagReportFormat, MentionsLoopClosuresAndRealTimeFactor) {
  ros_mapping::SlamFromBagReport r;
  r.scan_topic = "/scan";
  r.scans_total = 12;
  r.scans_used = 10;
  r.skipped["invalid scan: empty ranges"] = 2;
  r.slam.nodes = 7;
  r.slam.submaps = 2;
  r.slam.loop_searches = 5;
  r.slam.loop_candidates = 4;
  r.slam.loop_closures = 3;
  r.slam.optimizations = 2;
  r.log_duration_s = 100.0;
  r.wall_s = 4.0;
  r.files = {"/tmp/x.tum"};
  const std::string s = ros_mapping::FormatReport(r);
  EXPECT_NE(s.find("used 10, skipped 2"), std::string::npos) << s;
  EXPECT_NE(s.find("skipped 2: invalid scan: empty ranges"), std::string::npos) << s;
  EXPECT_NE(s.find("loop closures: 5 searched, 4 found, 3 accepted; 2 optimisations"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("log 100.0 s processed in 4.0 s wall: 25.0x real time"), std::string::npos) << s;
  EXPECT_NE(s.find("wrote /tmp/x.tum"), std::string::npos) << s;
  EXPECT_EQ(s.find("error:"), std::string::npos) << s;
  EXPECT_DOUBLE_EQ(r.RealTimeFactor(), 25.0);
}

}  // namespace
}  // namespace entropy_explorer
