// Slam2d on a synthetic log: a robot drives a loop through the test room with drifting
// odometry and a ray-cast laser; the SLAM trajectory beats the odometry. Plus the config's
// validation and ScanPoints' range rules.
#include "entropy_explorer/core/slam2d/slam_2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "entropy_explorer/core/slam2d/se2.h"
#include "test_world.h"

namespace entropy_explorer::slam2d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool Names(const ValidationErrors& errors, const std::string& field) {
  return std::any_of(errors.begin(), errors.end(),
                     [&](const std::string& m) { return m.find(field) != std::string::npos; });
}

TEST(Slam2dConfigValidate, DefaultsAreValidAndEachBadFieldIsNamed) {
  EXPECT_TRUE(Slam2dConfig().Validate().empty());
  Slam2dConfig c;
  c.resolution_m = 0.0;
  c.max_range_m = -1.0;
  c.node_interval_s = std::nan("");
  c.nodes_per_submap = 0;
  c.field.sigma_hit_m = 0.0;
  c.local_window.linear_m = -0.1;
  c.loop_window.angular_rad = -1.0;
  c.refine.max_iterations = 0;
  c.loop_min_score = 1.5;
  c.branch_and_bound_depth = 13;
  c.odometry_sigma_rad = 0.0;
  c.huber_scale = -2.0;
  c.final_iterations = 0;
  const ValidationErrors e = c.Validate();
  const std::vector<std::string> fields = {"resolution_m",
                                           "max_range_m",
                                           "node_interval_s",
                                           "nodes_per_submap",
                                           "sigma_hit_m",
                                           "local_window.linear_m",
                                           "loop_window.angular_rad",
                                           "refine: max_iterations",
                                           "loop_min_score",
                                           "branch_and_bound_depth",
                                           "odometry_sigma_rad",
                                           "huber_scale",
                                           "final_iterations"};
  EXPECT_EQ(e.size(), fields.size());
  for (const std::string& f : fields) EXPECT_TRUE(Names(e, f)) << f;
  // The likelihood field's own messages, marked as the field's.
  EXPECT_TRUE(Names(e, "field: ")) << "the field's error is not marked as such";
  try {
    Slam2d slam(c);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& ex) {
    const std::string what = ex.what();
    EXPECT_NE(what.find("invalid Slam2dConfig:"), std::string::npos) << what;
    for (const std::string& f : fields) EXPECT_NE(what.find(f), std::string::npos) << f;
  }
}

TEST(Slam2dConfigValidate, SubmapsTooLargeToAllocate) {
  // A submap spans 2 (max_range_m + resolution_m) square; beyond OccupancyGrid::kMaxCells cells
  // the first scan's grid could not be made.
  Slam2dConfig c;
  c.resolution_m = 0.004;  // about 10002^2 cells at 20 m
  ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(Names(e, "resolution_m and max_range_m")) << e.front();
  EXPECT_THROW(Slam2d{c}, std::invalid_argument);
  c.resolution_m = 0.01;  // 4002^2 cells: fits
  EXPECT_TRUE(c.Validate().empty());
  c.max_range_m = 40.0;  // 8002^2: does not
  EXPECT_EQ(c.Validate().size(), 1u);
}

TEST(Slam2dScanPoints, DropsInvalidAndOutOfRangeReturns) {
  BaseScan scan;
  scan.laser_origin = Vec2(0.1, 0.2);
  scan.angle_min_rad = 0.0;
  scan.angle_increment_rad = M_PI / 2;
  scan.range_min_m = 0.05;
  scan.range_max_m = 10.0;
  // Beam i points at i * 90 deg.
  scan.ranges = {1.0f,
                 kNaN,
                 kInf,
                 -kInf,
                 0.01f /* < range_min */,
                 10.0f /* = range_max */,
                 7.0f /* >= max_range_m */,
                 2.0f,
                 0.05f /* = range_min: kept */};
  const PointCloud2 points = Slam2d::ScanPoints(scan, 6.0);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_NEAR((points[0] - Vec2(1.1, 0.2)).norm(), 0.0, 1e-9);   // beam 0 at 0 deg
  EXPECT_NEAR((points[1] - Vec2(0.1, -1.8)).norm(), 0.0, 1e-6);  // beam 7 at 630 = -90 deg
  EXPECT_NEAR((points[2] - Vec2(0.15, 0.2)).norm(), 0.0, 1e-6);  // beam 8 at 720 deg
  // max_range_m above range_max: range_max is the limit.
  EXPECT_EQ(Slam2d::ScanPoints(scan, 50.0).size(), 4u);
  for (const Vec2& p : Slam2d::ScanPoints(scan, 50.0)) EXPECT_TRUE(p.allFinite());
}

// ---- A synthetic log ------------------------------------------------------------------------

/// A drive around the pillar of the test room: straight legs at 0.1 m per scan and turns on
/// the spot at 0.15 rad per scan, scans 0.1 s apart, once around (18 m) plus one more leg:
/// 270 scans.
std::vector<Pose2> RoomLoop() {
  const std::vector<Vec2> corners = {{-1.0, -2.5}, {3.5, -2.5},  {3.5, 2.0},
                                     {-1.0, 2.0},  {-1.0, -2.5}, {3.5, -2.5}};
  std::vector<Pose2> poses = {Pose2{corners[0].x(), corners[0].y(), 0.0}};
  for (std::size_t k = 1; k < corners.size(); ++k) {
    const Vec2 d = corners[k] - corners[k - 1];
    const double heading = std::atan2(d.y(), d.x());
    while (std::abs(NormalizeAngle(heading - poses.back().yaw)) > 1e-9) {
      const double turn = std::clamp(NormalizeAngle(heading - poses.back().yaw), -0.15, 0.15);
      poses.push_back(
          Pose2{poses.back().x, poses.back().y, NormalizeAngle(poses.back().yaw + turn)});
    }
    const int steps = static_cast<int>(std::round(d.norm() / 0.1));
    for (int i = 1; i <= steps; ++i) {
      const Vec2 p = corners[k - 1] + d * (static_cast<double>(i) / steps);
      poses.push_back(Pose2{p.x(), p.y(), heading});
    }
  }
  return poses;
}

struct SyntheticLog {
  std::vector<Pose2> truth;
  std::vector<BaseScan> scans;  // odom: drifting dead reckoning, starting at the truth
};

/// Odometry that overestimates distance by 3 % and turns 0.02 rad per metre (and 2 % of each
/// turn) too far left; 360 beams from a laser 0.1 m ahead of base_link, 1 cm range noise.
SyntheticLog MakeLog() {
  const sim::SegmentIndex walls(testing::RoomWalls());
  const testing::ScanGeometry geometry;
  std::mt19937_64 rng(2024);
  SyntheticLog log;
  log.truth = RoomLoop();
  Pose2 odom = log.truth.front();
  for (std::size_t i = 0; i < log.truth.size(); ++i) {
    if (i > 0) {
      const Pose2 step = Between(log.truth[i - 1], log.truth[i]);
      const double dist = step.position().norm();
      odom = Compose(odom, Pose2{1.03 * step.x, 1.03 * step.y, 1.02 * step.yaw + 0.02 * dist});
    }
    BaseScan s;
    s.stamp_s = 1000.0 + 0.1 * static_cast<double>(i);
    s.odom = odom;
    s.laser_origin = Vec2(0.1, 0.0);
    s.angle_min_rad = geometry.angle_min_rad;
    s.angle_increment_rad = geometry.angle_increment();
    s.range_min_m = 0.05;
    s.range_max_m = static_cast<float>(geometry.max_range_m);
    s.ranges = testing::CastRanges(walls, log.truth[i], s.laser_origin, geometry, 0.01, &rng);
    log.scans.push_back(std::move(s));
  }
  return log;
}

struct Errors {
  double mean = 0.0;
  double max = 0.0;
  double max_yaw = 0.0;
};

Errors ErrorsOf(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth) {
  Errors e;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double d = (estimate[i].position() - truth[i].position()).norm();
    e.mean += d / static_cast<double>(truth.size());
    e.max = std::max(e.max, d);
    e.max_yaw = std::max(e.max_yaw, std::abs(NormalizeAngle(estimate[i].yaw - truth[i].yaw)));
  }
  return e;
}

class Slam2dLog : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { log_ = new SyntheticLog(MakeLog()); }
  static void TearDownTestSuite() { delete log_; }

  static Slam2dConfig Config() {
    Slam2dConfig c;
    c.max_range_m = 10.0;  // the room's diagonal is 12.8 m; smaller submap grids
    return c;
  }
  static std::vector<Pose2> Odometry() {
    std::vector<Pose2> out;
    for (const BaseScan& s : log_->scans) out.push_back(s.odom);
    return out;
  }

  static SyntheticLog* log_;
};

SyntheticLog* Slam2dLog::log_ = nullptr;

TEST_F(Slam2dLog, TrajectoryBeatsTheOdometryWithOnePosePerScan) {
  Slam2d slam(Config());
  int became_nodes = 0;
  for (const BaseScan& s : log_->scans) became_nodes += slam.AddScan(s);
  slam.Finish();
  const std::vector<StampedPose2> trajectory = slam.Trajectory();

  ASSERT_EQ(trajectory.size(), log_->scans.size());
  std::vector<Pose2> estimate;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    EXPECT_EQ(trajectory[i].stamp_s, log_->scans[i].stamp_s) << i;
    estimate.push_back(trajectory[i].pose);
  }
  EXPECT_EQ(slam.num_nodes(), became_nodes);
  EXPECT_EQ(slam.stats().nodes, static_cast<std::size_t>(became_nodes));
  EXPECT_EQ(slam.stats().scans, log_->scans.size());
  // 0.2 m / 0.1 rad motion filter: about every other scan of the legs, every turning scan.
  EXPECT_GT(became_nodes, static_cast<int>(log_->scans.size()) / 3);
  EXPECT_LT(became_nodes, static_cast<int>(log_->scans.size()));
  EXPECT_EQ(slam.NodeScanIndex(0), 0u);
  for (int i = 1; i < slam.num_nodes(); ++i) {
    EXPECT_GT(slam.NodeScanIndex(i), slam.NodeScanIndex(i - 1));
    const Pose2& at_node = estimate[slam.NodeScanIndex(i)];
    EXPECT_NEAR(at_node.x, slam.NodePose(i).x, 1e-12);
    EXPECT_NEAR(at_node.yaw, slam.NodePose(i).yaw, 1e-12);
  }

  // The first odometry pose is the truth, so the map frame is the world's. Measured on this
  // log (270 scans, 151 nodes): odometry mean 0.76 m, max 1.73 m, 33 deg; SLAM mean 0.023 m,
  // max 0.052 m, 0.93 deg.
  const Errors odometry = ErrorsOf(Odometry(), log_->truth);
  const Errors slam_errors = ErrorsOf(estimate, log_->truth);
  EXPECT_GT(odometry.mean, 0.5);
  EXPECT_LT(slam_errors.mean, 0.05);
  EXPECT_LT(slam_errors.max, 0.1);
  EXPECT_LT(slam_errors.max_yaw, 2 * testing::kDeg);
  EXPECT_LT(slam_errors.mean, 0.1 * odometry.mean);
}

TEST_F(Slam2dLog, LoopClosuresWithSmallSubmaps) {
  // Submaps of 8 nodes: the ones from the first leg are finished, and old enough to be searched,
  // when the robot drives that leg again.
  Slam2dConfig c = Config();
  c.nodes_per_submap = 8;
  c.loop_every_nodes = 2;
  Slam2d slam(c);
  for (const BaseScan& s : log_->scans) slam.AddScan(s);
  slam.Finish();
  const Slam2dStats& st = slam.stats();
  EXPECT_GT(st.submaps, 10u);
  EXPECT_GT(st.loop_searches, 0u);
  EXPECT_GT(st.loop_closures, 0u);
  EXPECT_LE(st.loop_closures, st.loop_candidates);
  EXPECT_LE(st.loop_candidates, st.loop_searches);
  EXPECT_GT(st.peak_matcher_bytes, 0u);
  EXPECT_GE(st.optimizations, 2u);  // at least one during the run, and Finish()
  std::size_t closures = 0;
  for (const PoseGraph::Constraint& k : slam.graph().constraints()) {
    closures += k.kind == PoseGraph::Kind::kLoopClosure;
  }
  EXPECT_EQ(closures, st.loop_closures);
  std::vector<Pose2> estimate;
  for (const StampedPose2& p : slam.Trajectory()) estimate.push_back(p.pose);
  const Errors e = ErrorsOf(estimate, log_->truth);
  EXPECT_LT(e.mean, 0.05);
  EXPECT_LT(e.max, 0.1);
}

TEST_F(Slam2dLog, ScansWithoutReturnsFollowTheOdometry) {
  // Every scan blind (no returns): the trajectory is the odometry, relative to the first pose.
  Slam2d slam(Config());
  for (BaseScan s : log_->scans) {
    std::fill(s.ranges.begin(), s.ranges.end(), kInf);
    slam.AddScan(s);
  }
  slam.Finish();
  const std::vector<StampedPose2> trajectory = slam.Trajectory();
  ASSERT_EQ(trajectory.size(), log_->scans.size());
  for (std::size_t i = 0; i < trajectory.size(); i += 20) {
    EXPECT_NEAR(trajectory[i].pose.x, log_->scans[i].odom.x, 1e-6) << i;
    EXPECT_NEAR(trajectory[i].pose.y, log_->scans[i].odom.y, 1e-6) << i;
  }
}

}  // namespace
}  // namespace entropy_explorer::slam2d
