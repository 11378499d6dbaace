// Plays the simulator for the localization nodelet, one step at a time (it waits for the pose
// of each step before sending the next), and sends malformed beacons/observed messages on some
// steps. Checks that they are rejected without any state change, counted by kind in
// localization/status, and that re-sent and older stamps follow the ring's rules.
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/LocalizationStatus.h"

namespace {

using entropy_explorer::BeaconObservations;
using entropy_explorer::BeaconObservationsPtr;
using entropy_explorer::LocalizationStatus;
using PoseMsg = geometry_msgs::PoseWithCovarianceStamped;

constexpr double kBadNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kBadInf = std::numeric_limits<double>::infinity();
constexpr double kVx = 1.0, kDt = 0.1;  // 0.1 m per step: a lost odometry increment shows
const double kStartX = 1.0, kStartY = 2.0;
const std::vector<std::pair<double, double>> kBeacons = {{3.0, 4.0}, {6.0, 0.5}, {0.0, 5.0}};

enum class Bad {
  kNone, kNaNPosition, kInfPosition, kCovariance, kFrame, kEmpty, kScanFrame, kScanGeometry
};

// A 120-ray 360 degree scan from (x, y) inside the room [-1, 9] x [-1, 5] (ranges up to 5 m,
// +Inf beyond), noise-free.
sensor_msgs::LaserScanPtr RoomScan(double x, double y) {
  sensor_msgs::LaserScanPtr scan(new sensor_msgs::LaserScan);
  scan->angle_min = -M_PI;
  scan->angle_increment = 2.0 * M_PI / 120.0;
  scan->angle_max = scan->angle_min + 119 * scan->angle_increment;
  scan->range_min = 0.1;
  scan->range_max = 5.0;
  for (int i = 0; i < 120; ++i) {
    const double a = scan->angle_min + i * scan->angle_increment;
    const double c = std::cos(a), s = std::sin(a);
    double t = std::numeric_limits<double>::infinity();
    if (c > 1e-9) t = std::min(t, (9.0 - x) / c);
    if (c < -1e-9) t = std::min(t, (-1.0 - x) / c);
    if (s > 1e-9) t = std::min(t, (5.0 - y) / s);
    if (s < -1e-9) t = std::min(t, (-1.0 - y) / s);
    scan->ranges.push_back(t < 5.0 ? static_cast<float>(t) : std::numeric_limits<float>::infinity());
  }
  return scan;
}

class Harness {
 public:
  Harness() {
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
    obs_pub_ = nh_.advertise<BeaconObservations>("beacons/observed", 10);
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 10);
    pose_sub_ = nh_.subscribe<PoseMsg>("pose", 100, [this](const PoseMsg::ConstPtr& m) {
      poses_[m->header.stamp.toNSec()].push_back(m);
      ++pose_count_;
    });
    status_sub_ = nh_.subscribe<LocalizationStatus>(
        "localization/status", 100,
        [this](const LocalizationStatus::ConstPtr& m) {
          last_status_ = m;
          ++statuses_[m->header.stamp.toNSec()];
        });
  }

  bool WaitConnected() {
    const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(30.0);
    while (ros::ok() && ros::WallTime::now() < give_up) {
      if (odom_pub_.getNumSubscribers() > 0 && obs_pub_.getNumSubscribers() > 0 &&
          scan_pub_.getNumSubscribers() > 0 &&
          pose_sub_.getNumPublishers() > 0 && status_sub_.getNumPublishers() > 0) {
        ros::WallDuration(0.5).sleep();  // let the other direction's connections settle
        return true;
      }
      ros::WallDuration(0.02).sleep();
    }
    return false;
  }

  static ros::Time Stamp(int k) {
    ros::Time t;
    t.fromNSec(1000000000ULL + 100000000ULL * static_cast<std::uint64_t>(k));
    return t;
  }
  static double TrueX(int k) { return kStartX + kVx * kDt * k; }

  // Sends step k and waits up to `wait_s` for `expected_poses` poses and as many statuses with
  // its stamp (a re-sent step's status may come after its pose: waiting for the pose alone
  // read the status of the first answer).
  bool SendStep(int k, Bad bad, std::size_t expected_poses = 1, double wait_s = 5.0) {
    const ros::Time stamp = Stamp(k);
    nav_msgs::OdometryPtr odom(new nav_msgs::Odometry);
    odom->header.stamp = stamp;
    odom->header.frame_id = "odom";
    odom->child_frame_id = "base_link";
    odom->pose.pose.position.x = TrueX(k);
    odom->pose.pose.position.y = kStartY;
    odom->pose.pose.orientation.w = 1.0;
    BeaconObservationsPtr obs(new BeaconObservations);
    obs->header.stamp = stamp;
    obs->header.frame_id = bad == Bad::kFrame ? "map" : "base_link";
    obs->covariance = {0.01, 0.0, 0.0, 0.01};
    if (bad != Bad::kEmpty) {
      for (const auto& b : kBeacons) {
        geometry_msgs::Point p;
        p.x = b.first - TrueX(k);
        p.y = b.second - kStartY;
        obs->positions.push_back(p);
      }
    }
    if (bad == Bad::kNaNPosition) obs->positions[1].y = kBadNaN;
    if (bad == Bad::kInfPosition) obs->positions[0].x = kBadInf;
    if (bad == Bad::kCovariance) obs->covariance = {0.01, 0.02, 0.02, 0.01};  // det < 0
    sensor_msgs::LaserScanPtr scan = RoomScan(TrueX(k), kStartY);
    scan->header.stamp = stamp;
    scan->header.frame_id = bad == Bad::kScanFrame ? "laser" : "base_link";
    if (bad == Bad::kScanGeometry) scan->angle_increment = std::numeric_limits<float>::quiet_NaN();
    odom_pub_.publish(odom);
    obs_pub_.publish(obs);
    scan_pub_.publish(scan);
    const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(wait_s);
    while (ros::ok() && ros::WallTime::now() < give_up) {
      ros::spinOnce();
      if (poses_[stamp.toNSec()].size() >= expected_poses &&
          statuses_[stamp.toNSec()] >= expected_poses) {
        return true;
      }
      ros::WallDuration(0.001).sleep();
    }
    return false;
  }

  const PoseMsg& PoseAt(int k) { return *poses_[Stamp(k).toNSec()].front(); }
  std::size_t PosesAt(int k) { return poses_[Stamp(k).toNSec()].size(); }
  PoseMsg::ConstPtr LastPoseAt(int k) { return poses_[Stamp(k).toNSec()].back(); }
  LocalizationStatus::ConstPtr status() const { return last_status_; }
  int pose_count() const { return pose_count_; }

 private:
  ros::NodeHandle nh_;
  ros::Publisher odom_pub_, obs_pub_, scan_pub_;
  ros::Subscriber pose_sub_, status_sub_;
  std::map<std::uint64_t, std::vector<PoseMsg::ConstPtr>> poses_;
  std::map<std::uint64_t, std::size_t> statuses_;  // per stamp
  LocalizationStatus::ConstPtr last_status_;
  int pose_count_ = 0;
};

bool SamePose(const PoseMsg& a, const PoseMsg& b) {
  return a.pose.pose.position.x == b.pose.pose.position.x &&
         a.pose.pose.position.y == b.pose.pose.position.y && a.pose.covariance == b.pose.covariance;
}

TEST(LocalizationRobustness, BadObservationsAreCountedAndChangeNothing) {
  Harness h;
  ASSERT_TRUE(h.WaitConnected()) << "localization nodelet did not connect";
  const std::map<int, Bad> bad = {
      {10, Bad::kNaNPosition}, {12, Bad::kInfPosition}, {14, Bad::kCovariance}, {16, Bad::kFrame},
      {17, Bad::kNaNPosition}, {18, Bad::kEmpty},       {19, Bad::kEmpty},
      {30, Bad::kScanFrame},   {32, Bad::kScanGeometry}};
  const int steps = 40;
  for (int k = 0; k < steps; ++k) {
    const auto it = bad.find(k);
    const Bad kind = it == bad.end() ? Bad::kNone : it->second;
    ASSERT_TRUE(h.SendStep(k, kind)) << "no pose + status for step " << k;
    const PoseMsg& pose = h.PoseAt(k);
    ASSERT_TRUE(std::isfinite(pose.pose.pose.position.x) &&
                std::isfinite(pose.pose.pose.position.y));
    EXPECT_EQ(pose.header.frame_id, "map");
    const bool scan_only = kind == Bad::kScanFrame || kind == Bad::kScanGeometry;
    if (kind != Bad::kNone && kind != Bad::kEmpty && !scan_only) {
      // Rejected: the estimate of the previous step, bit for bit (no predict, no correction).
      EXPECT_TRUE(SamePose(pose, h.PoseAt(k - 1))) << "state changed at rejected step " << k;
    } else if (k > 0) {
      // Accepted (a refused scan only leaves the LiDAR out): the estimate moved with the whole odometry displacement since the last
      // accepted step (0.1 m per step; after a rejection 0.2 or 0.3 m). Exact observations of
      // mapped beacons keep it within a few cm of the truth: the particle spread is
      // sigma_p = 0.01 m per step, and the map itself was built from the estimate.
      EXPECT_NEAR(pose.pose.pose.position.x, Harness::TrueX(k), 0.05) << "step " << k;
      EXPECT_NEAR(pose.pose.pose.position.y, kStartY, 0.05) << "step " << k;
    }
    if (k == 25) {
      // Re-send step 25: the same pose again, nothing recomputed.
      ASSERT_TRUE(h.SendStep(25, Bad::kNone, 2)) << "re-sent step 25 not answered";
      EXPECT_EQ(h.PosesAt(25), 2u);
      EXPECT_TRUE(SamePose(h.PoseAt(25), *h.LastPoseAt(25)));
      EXPECT_EQ(h.status()->resent_steps, 1u);
      // An older stamp: dropped, no output at all.
      const std::size_t before = h.PosesAt(5);
      EXPECT_FALSE(h.SendStep(5, Bad::kNone, before + 1, 0.5));
      EXPECT_EQ(h.PosesAt(5), before);
    }
  }
  const auto s = h.status();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->steps, static_cast<unsigned>(steps));
  EXPECT_EQ(s->rejected_nonfinite_observations, 3u);  // steps 10, 12 (Inf), 17
  EXPECT_EQ(s->rejected_bad_covariance, 1u);
  EXPECT_EQ(s->rejected_wrong_frame, 1u);
  EXPECT_EQ(s->rejected_odometry, 0u);
  EXPECT_EQ(s->empty_observation_steps, 2u);
  EXPECT_EQ(s->resent_steps, 1u);
  EXPECT_EQ(s->old_stamps_dropped, 1u);
  EXPECT_EQ(s->beacons_mapped, kBeacons.size());
  EXPECT_EQ(h.pose_count(), steps + 1);  // one per step, plus the re-sent one
  // The scans weighed the particles once the filter's own map had enough walls; the two bad
  // ones were refused and counted; nothing looked like a divergence.
  EXPECT_EQ(s->sensors, "both");
  EXPECT_EQ(s->rejected_scans, 2u);
  EXPECT_GT(s->lidar_steps, 0u);
  EXPECT_EQ(s->tracking_state, "tracking");
  EXPECT_EQ(s->recovering_steps, 0u);
  // KLD-sampling (on by default) shrinks the converged cloud from its 1000 at the start.
  EXPECT_GE(s->particles, 100u);
  EXPECT_LT(s->particles, 1000u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "localization_robustness_checker");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
