// Records the SLAM round trip (simulator -> localization -> route follower steering by the SLAM
// estimate) step by step and checks it against bounds derived from the noise levels.
//
// Noise model, read from the parameters the launch loaded from config/simulator.yaml and
// config/localization.yaml: control noise sigma_u (simulator/control_noise_std_mps, 0.1 m/s) at
// dt (simulator/dt_s, 0.1 s), so naive odometry is a random walk with sigma_p = sigma_u dt =
// 0.01 m per axis and step; after k steps its error per axis is N(0, k sigma_p^2) and its norm
// is Rayleigh with sigma_k = sigma_p sqrt(k), mean sigma_k sqrt(pi / 2). The start is known to
// init_std (localization/init_std_m, 0.05 m) per axis.
//
// Bounds:
// - SLAM error, every step: the beacons are mapped from the first steps' estimates (8 of the 9
//   beacons are in view of the start), so the map, and with it the estimate, inherits at most
//   the anchor error of those steps, sigma_a = sqrt(init_std^2 + 20 sigma_p^2) = 0.067 m per
//   axis; the maximum over the run must stay below the 99.9 % Rayleigh quantile 3.72 sigma_a =
//   0.25 m. (slam_eval over 30 seeds: worst maximum 0.12 m with the Kalman mapper.)
// - Final SLAM error below half the expected final odometry error, 0.5 sigma_K sqrt(pi / 2)
//   (about 0.13 m for the K ~ 410 steps of two laps). Against the *realized* odometry error of one
//   seed the comparison is a coin with loaded odds (a Rayleigh draw can end near zero: in 30 seeds
//   the smallest final odometry error was 0.034 m), so that one is logged; the seed-averaged
//   comparison is the slam_eval table (0.035 m vs 0.27 m over 30 seeds).
// - Every true beacon is mapped exactly once within r_b (localization/association_radius_m,
//   1 m), no spurious beacon, and every mapped beacon lies within the same anchor bound 0.25 m
//   of its true beacon.
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/LocalizationStatus.h"
#include "entropy_explorer/SimulatorStatus.h"
#include "entropy_explorer/core/world/world_loader.h"
#include "entropy_explorer/ros/step_ack.h"

namespace {

using entropy_explorer::Vec2;

// Test-only constants of the bounds (not configuration).
constexpr double kAnchorSteps = 20.0;   // steps whose estimates anchor the beacon map
constexpr double kRayleigh999 = 3.717;  // sqrt(-2 ln 0.001)

// The values the run was launched with (the simulator and localization parameters).
struct RunParams {
  double sigma_p_m = 0.0;             // sigma_u * dt, metres per axis and step
  double init_std_m = 0.0;            // of the known start, per axis
  double association_radius_m = 0.0;  // r_b
};

void ReadRunParams(const ros::NodeHandle& nh, RunParams* params) {
  double control_noise_std_mps = 0.0, dt_s = 0.0;
  ASSERT_TRUE(nh.getParam("simulator/control_noise_std_mps", control_noise_std_mps))
      << "simulator/control_noise_std_mps not set (config/simulator.yaml)";
  ASSERT_TRUE(nh.getParam("simulator/dt_s", dt_s)) << "simulator/dt_s not set";
  ASSERT_TRUE(nh.getParam("localization/init_std_m", params->init_std_m))
      << "localization/init_std_m not set (config/localization.yaml)";
  ASSERT_TRUE(nh.getParam("localization/association_radius_m", params->association_radius_m))
      << "localization/association_radius_m not set";
  params->sigma_p_m = control_noise_std_mps * dt_s;
}

struct StepRecord {
  bool has_truth = false, has_odom = false;
  int poses = 0;
  Vec2 truth, odom, pose;
};

TEST(SlamRoundTrip, ErrorStaysBoundedAndEndsWellBelowNaiveOdometry) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string world_file;
  int max_steps = 1500;
  ASSERT_TRUE(pnh.getParam("world_file", world_file));
  pnh.getParam("max_steps", max_steps);
  const auto world = entropy_explorer::world::LoadWorldFile(world_file);
  ASSERT_TRUE(world.ok());
  const std::vector<Vec2>& true_beacons = world.world->beacons;
  RunParams run_params;
  ReadRunParams(nh, &run_params);
  if (HasFatalFailure()) return;

  std::map<std::uint64_t, StepRecord> steps;
  entropy_explorer::BeaconMap::ConstPtr beacon_map;
  entropy_explorer::LocalizationStatus::ConstPtr loc_status;
  entropy_explorer::SimulatorStatus::ConstPtr sim_status;
  int zero_commands = 0, commands = 0;
  std::uint64_t end_stamp = 0;  // the 11th zero command in a row (as slam_eval's end of a run)
  // The newest stamp of each per-step topic: a step is taken in when all four have reached it.
  ros::Time last_truth, last_odom, last_pose, last_cmd;
  entropy_explorer::ros_sim::StepAck step_ack(nh, "slam_round_trip_checker");
  auto ack = [&] {
    step_ack.Ack(std::min(std::min(last_truth, last_odom), std::min(last_pose, last_cmd)));
  };

  auto truth_sub = nh.subscribe<nav_msgs::Odometry>(
      "ground_truth", 2000, [&](const nav_msgs::Odometry::ConstPtr& m) {
        StepRecord& r = steps[m->header.stamp.toNSec()];
        r.has_truth = true;
        r.truth = Vec2(m->pose.pose.position.x, m->pose.pose.position.y);
        last_truth = m->header.stamp;
      });
  auto odom_sub =
      nh.subscribe<nav_msgs::Odometry>("odom", 2000, [&](const nav_msgs::Odometry::ConstPtr& m) {
        StepRecord& r = steps[m->header.stamp.toNSec()];
        r.has_odom = true;
        r.odom = Vec2(m->pose.pose.position.x, m->pose.pose.position.y);
        last_odom = m->header.stamp;
      });
  auto pose_sub = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "pose", 2000, [&](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) {
        StepRecord& r = steps[m->header.stamp.toNSec()];
        ++r.poses;
        r.pose = Vec2(m->pose.pose.position.x, m->pose.pose.position.y);
        last_pose = m->header.stamp;
      });
  auto map_sub = nh.subscribe<entropy_explorer::BeaconMap>(
      "beacons/map", 2000, [&](const entropy_explorer::BeaconMap::ConstPtr& m) { beacon_map = m; });
  auto loc_sub = nh.subscribe<entropy_explorer::LocalizationStatus>(
      "localization/status", 2000,
      [&](const entropy_explorer::LocalizationStatus::ConstPtr& m) { loc_status = m; });
  auto cmd_sub = nh.subscribe<geometry_msgs::TwistStamped>(
      "cmd_vel_stamped", 2000, [&](const geometry_msgs::TwistStamped::ConstPtr& m) {
        ++commands;
        last_cmd = m->header.stamp;
        const bool zero = m->twist.linear.x == 0.0 && m->twist.linear.y == 0.0;
        zero_commands = zero ? zero_commands + 1 : 0;
        if (zero_commands == 11 && end_stamp == 0) end_stamp = m->header.stamp.toNSec();
      });

  // Connect to every publisher before the simulator's wait for a status listener lets step 0 go.
  const ros::WallTime connect_deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && ros::WallTime::now() < connect_deadline &&
         (truth_sub.getNumPublishers() == 0 || odom_sub.getNumPublishers() == 0 ||
          pose_sub.getNumPublishers() == 0 || map_sub.getNumPublishers() == 0 ||
          loc_sub.getNumPublishers() == 0 || cmd_sub.getNumPublishers() == 0)) {
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_GT(pose_sub.getNumPublishers(), 0u) << "localization not running";
  ASSERT_GT(cmd_sub.getNumPublishers(), 0u) << "route follower not running";
  ros::WallDuration(0.5).sleep();
  auto status_sub = nh.subscribe<entropy_explorer::SimulatorStatus>(
      "simulator/status", 2000,
      [&](const entropy_explorer::SimulatorStatus::ConstPtr& m) { sim_status = m; });

  // The route is done when the follower has answered 11 steps in a row with zero (it holds
  // zero at the end); the run must end within max_steps. The ring runs on while we notice, and
  // the robot random-walks under zero commands (plant noise), so the run is cut at end_stamp.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(150.0);
  while (ros::ok() && ros::WallTime::now() < deadline && !(commands > 50 && end_stamp != 0) &&
         static_cast<int>(steps.size()) <= max_steps) {
    ros::spinOnce();
    ack();
    ros::WallDuration(0.001).sleep();
  }
  ASSERT_TRUE(commands > 50 && end_stamp != 0)
      << "route not completed: " << commands << " commands, " << steps.size() << " steps";
  // Let the last step's messages arrive.
  const ros::WallTime settle = ros::WallTime::now() + ros::WallDuration(0.5);
  while (ros::ok() && ros::WallTime::now() < settle) {
    ros::spinOnce();
    ack();
    ros::WallDuration(0.001).sleep();
  }
  status_sub.shutdown();

  std::vector<StepRecord> run;
  for (const auto& [stamp, r] : steps) {
    if (stamp > end_stamp) break;
    EXPECT_TRUE(r.has_truth && r.has_odom) << "step at " << stamp << " ns incomplete";
    run.push_back(r);
  }
  ASSERT_GT(run.size(), 300u);
  double slam_max = 0.0, slam_sum = 0.0;
  int missing = 0, duplicated = 0;
  for (const StepRecord& r : run) {
    if (r.poses == 0) ++missing;
    if (r.poses > 1) ++duplicated;
    const double e = (r.pose - r.truth).norm();
    slam_max = std::max(slam_max, e);
    slam_sum += e;
  }
  ASSERT_TRUE(loc_status);
  EXPECT_EQ(missing, 0) << "steps without a pose";
  // A step is answered twice only when the simulator's watchdog re-sent it.
  EXPECT_EQ(duplicated, static_cast<int>(loc_status->resent_steps));
  EXPECT_EQ(loc_status->rejected_nonfinite_observations + loc_status->rejected_bad_covariance +
                loc_status->rejected_wrong_frame + loc_status->rejected_odometry,
            0u);

  const double k = static_cast<double>(run.size() - 1);
  const double anchor_sigma = std::sqrt(run_params.init_std_m * run_params.init_std_m +
                                        kAnchorSteps * run_params.sigma_p_m * run_params.sigma_p_m);
  const double max_bound = kRayleigh999 * anchor_sigma;
  const double expected_odom_final = run_params.sigma_p_m * std::sqrt(k) * std::sqrt(M_PI / 2.0);
  const double slam_final = (run.back().pose - run.back().truth).norm();
  const double odom_final = (run.back().odom - run.back().truth).norm();
  std::printf(
      "[ round_trip ] %zu steps; SLAM error mean %.3f m, max %.3f m (bound %.3f), final "
      "%.3f m (bound %.3f = half the expected odometry error %.3f); realized odometry "
      "final %.3f m\n",
      run.size(), slam_sum / run.size(), slam_max, max_bound, slam_final, 0.5 * expected_odom_final,
      expected_odom_final, odom_final);
  EXPECT_LT(slam_max, max_bound);
  EXPECT_LT(slam_final, 0.5 * expected_odom_final);

  ASSERT_TRUE(sim_status);
  EXPECT_EQ(sim_status->collisions, 0u);

  ASSERT_TRUE(beacon_map);
  std::vector<entropy_explorer::BeaconEstimate> confirmed;
  for (const auto& m : beacon_map->beacons) {
    if (m.confirmed) confirmed.push_back(m);
  }
  EXPECT_EQ(confirmed.size(), true_beacons.size());
  for (const Vec2& b : true_beacons) {
    int near = 0;
    double best = 1e9;
    for (const auto& m : confirmed) {
      const double d = (Vec2(m.position.x, m.position.y) - b).norm();
      if (d <= run_params.association_radius_m) ++near;
      best = std::min(best, d);
    }
    EXPECT_EQ(near, 1) << "true beacon (" << b.x() << ", " << b.y() << ")";
    EXPECT_LT(best, max_bound) << "true beacon (" << b.x() << ", " << b.y() << ")";
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "slam_round_trip_checker");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
