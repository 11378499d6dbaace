// Plays the upstream stages for the planner + controller nodelets in the lockstep ring: publishes
// the true world as `map` (latched) and, per step, the ground truth as `pose` plus a fixed
// `exploration/goal`. Checks that the robot reaches a goal in another room in time without a
// collision on plans that never cross an occupied cell, and that a goal inside an obstacle is a
// counted failure with zero commands.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "entropy_explorer/PlannerStatus.h"
#include "entropy_explorer/SimulatorStatus.h"
#include "entropy_explorer/core/planning/path_smoothing.h"
#include "entropy_explorer/core/planning/planning_grid.h"
#include "entropy_explorer/core/world/world_raster.h"
#include "entropy_explorer/ros/planning_conversions.h"
#include "entropy_explorer/ros/simulator_params.h"

namespace entropy_explorer {
namespace {

// Test-only thresholds (not configuration): the goal counts as reached within kReachRadiusM
// (above the controller's pd/waypoint_tolerance_m, with slack for the control noise), and the
// blocked goal is held for kBlockedGoalSteps steps.
constexpr double kReachRadiusM = 0.35;
constexpr int kBlockedGoalSteps = 30;

// The parameters the launch loaded (config/controller.yaml, config/simulator.yaml) that the
// bounds are derived from.
struct RingParams {
  double max_speed_mps = 0.0;         // controller/pd/max_speed_mps, v_max
  double waypoint_tolerance_m = 0.0;  // controller/pd/waypoint_tolerance_m
  double step_noise_m = 0.0;          // sigma_u * dt: simulator/control_noise_std_mps * dt_s
};

void ReadRingParams(const ros::NodeHandle& nh, RingParams* params) {
  double control_noise_std_mps = 0.0, dt_s = 0.0;
  ASSERT_TRUE(nh.getParam("controller/pd/max_speed_mps", params->max_speed_mps))
      << "controller/pd/max_speed_mps not set (config/controller.yaml)";
  ASSERT_TRUE(nh.getParam("controller/pd/waypoint_tolerance_m", params->waypoint_tolerance_m))
      << "controller/pd/waypoint_tolerance_m not set";
  ASSERT_TRUE(nh.getParam("simulator/control_noise_std_mps", control_noise_std_mps))
      << "simulator/control_noise_std_mps not set (config/simulator.yaml)";
  ASSERT_TRUE(nh.getParam("simulator/dt_s", dt_s)) << "simulator/dt_s not set";
  params->step_noise_m = control_noise_std_mps * dt_s;
}

struct Ring {
  ros::Publisher pose_pub, goal_pub;
  Vec2 goal;
  std::uint64_t last_ns = 0;
  nav_msgs::Odometry::ConstPtr truth;
  // Distinct plans (by content) with the stamp of their first appearance.
  std::vector<std::pair<ros::Time, std::vector<Vec2>>> plans;
  std::map<std::uint64_t, Vec2> commands;  // stamp (ns) -> command
  PlannerStatus::ConstPtr planner_status;
  SimulatorStatus::ConstPtr sim_status;

  void Answer(const nav_msgs::Odometry::ConstPtr& m) {
    if (m->header.stamp.toNSec() < last_ns) return;
    last_ns = m->header.stamp.toNSec();
    truth = m;
    geometry_msgs::PoseWithCovarianceStampedPtr pose(new geometry_msgs::PoseWithCovarianceStamped);
    pose->header.stamp = m->header.stamp;
    pose->header.frame_id = "map";
    pose->pose.pose = m->pose.pose;
    pose_pub.publish(pose);
    geometry_msgs::PoseStampedPtr g(new geometry_msgs::PoseStamped);
    g->header.stamp = m->header.stamp;
    g->header.frame_id = "map";
    g->pose.position.x = goal.x();
    g->pose.position.y = goal.y();
    g->pose.orientation.w = 1.0;
    goal_pub.publish(g);
  }
  Vec2 Position() const { return Vec2(truth->pose.pose.position.x, truth->pose.pose.position.y); }
};

// Spins until `done` or `max_sim_s` of sim time (per the last truth stamp) or 120 s wall.
template <typename F>
bool SpinUntil(const Ring& ring, double max_sim_s, F done) {
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(120.0);
  while (ros::ok() && ros::WallTime::now() < give_up) {
    ros::spinOnce();
    if (done()) return true;
    if (ring.truth && ring.truth->header.stamp.toSec() > max_sim_s) return false;
    ros::WallDuration(0.0005).sleep();
  }
  return false;
}

TEST(PlanControl, ReachesAGoalInAnotherRoomAndRefusesAGoalInsideAnObstacle) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string world_file;
  ASSERT_TRUE(pnh.getParam("world_file", world_file));
  double gx = 17.0, gy = 11.0, bx = 16.0, by = 12.7;
  pnh.getParam("goal_x", gx);
  pnh.getParam("goal_y", gy);
  pnh.getParam("blocked_goal_x", bx);
  pnh.getParam("blocked_goal_y", by);
  RingParams params;
  ReadRingParams(nh, &params);
  if (HasFatalFailure()) return;
  ASSERT_GT(params.max_speed_mps, 0.0);
  ASSERT_LT(params.waypoint_tolerance_m, kReachRadiusM)
      << "the reach radius must exceed the controller's waypoint tolerance";

  // The true world as the mapping stage would publish it: 0.1 m cells, 1 m margin.
  const world::World world = ros_params::LoadWorldOrThrow(world_file);
  planning::PlanningGrid truth_grid;
  truth_grid.info = world::WorldGridInfo(world, 0.1, 1.0);
  truth_grid.blocked = world::RasterizeOccupied(world, truth_grid.info);
  nav_msgs::OccupancyGridPtr map(new nav_msgs::OccupancyGrid);
  map->header.frame_id = "map";
  map->info.width = truth_grid.info.width;
  map->info.height = truth_grid.info.height;
  map->info.resolution = static_cast<float>(truth_grid.info.resolution_m);
  map->info.origin.position.x = truth_grid.info.origin.x();
  map->info.origin.position.y = truth_grid.info.origin.y();
  map->info.origin.orientation.w = 1.0;
  for (std::uint8_t b : truth_grid.blocked) map->data.push_back(b ? 100 : 0);
  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  map_pub.publish(map);

  Ring ring;
  ring.goal = Vec2(gx, gy);
  ring.pose_pub = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 100);
  ring.goal_pub = nh.advertise<geometry_msgs::PoseStamped>("exploration/goal", 100);
  auto plan_sub =
      nh.subscribe<nav_msgs::Path>("plan", 1000, [&](const nav_msgs::Path::ConstPtr& m) {
        const auto path = ros_conv::FromPathMsg(*m);
        ASSERT_TRUE(path);
        EXPECT_EQ(m->header.frame_id, "map");
        if (ring.plans.empty() || ring.plans.back().second != *path) {
          ring.plans.emplace_back(m->header.stamp, *path);
        }
      });
  auto cmd_sub = nh.subscribe<geometry_msgs::TwistStamped>(
      "cmd_vel_stamped", 1000, [&](const geometry_msgs::TwistStamped::ConstPtr& m) {
        ring.commands[m->header.stamp.toNSec()] = Vec2(m->twist.linear.x, m->twist.linear.y);
      });
  auto planner_sub = nh.subscribe<PlannerStatus>(
      "planner/status", 1000, [&](const PlannerStatus::ConstPtr& m) { ring.planner_status = m; });
  auto truth_sub = nh.subscribe<nav_msgs::Odometry>(
      "ground_truth", 1000, [&](const nav_msgs::Odometry::ConstPtr& m) { ring.Answer(m); });
  // At rtf 0 the whole drive takes about a wall second, so every connection must be up before
  // step 0: subscribing to simulator/status last releases it (min_status_subscribers = 1).
  const ros::WallTime connect_by = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::ok() && ros::WallTime::now() < connect_by &&
         !(plan_sub.getNumPublishers() > 0 && cmd_sub.getNumPublishers() > 0 &&
           planner_sub.getNumPublishers() > 0 && truth_sub.getNumPublishers() > 0 &&
           ring.pose_pub.getNumSubscribers() >= 1 && ring.goal_pub.getNumSubscribers() >= 1 &&
           map_pub.getNumSubscribers() >= 1)) {
    ros::WallDuration(0.01).sleep();
  }
  // One link per process: planner and controller share the manager's.
  ASSERT_GE(ring.pose_pub.getNumSubscribers(), 1u) << "nobody listens to pose";
  ASSERT_GT(plan_sub.getNumPublishers(), 0u) << "no planner publishing plan";
  auto status_sub = nh.subscribe<SimulatorStatus>(
      "simulator/status", 1000, [&](const SimulatorStatus::ConstPtr& m) { ring.sim_status = m; });

  // Phase 1: the goal in another room. The bound comes from the first plan's length L: L / v_max
  // at full speed, times 1.5 for the slow-downs at waypoints (the PD command falls towards
  // kp * tolerance before each advance), near walls (the clearance speed limit) and the control
  // noise, plus 5 s for the final exponential approach (e-folding 1 / kp = 1 s from ~1 m) and
  // the first steps.
  auto reached = [&] { return ring.truth && (ring.Position() - ring.goal).norm() < kReachRadiusM; };
  ASSERT_TRUE(SpinUntil(ring, 100.0, [&] {
    return !ring.plans.empty() && !ring.plans.back().second.empty();
  })) << "no plan within 100 s sim";
  const double plan_time_s = ring.plans.back().first.toSec();
  const double length_m = planning::PolylineLength(ring.plans.back().second);
  const std::vector<Vec2>& first_plan = ring.plans.back().second;
  ASSERT_GT(length_m, (Vec2(world.start.x(), world.start.y()) - ring.goal).norm() - 1e-6)
      << "first plan from (" << first_plan.front().x() << ", " << first_plan.front().y()
      << ") to (" << first_plan.back().x() << ", " << first_plan.back().y() << "), "
      << first_plan.size() << " poses, at t = " << plan_time_s;
  const double bound_s = plan_time_s + 1.5 * length_m / params.max_speed_mps + 5.0;
  const bool ok = SpinUntil(ring, bound_s, reached);
  ASSERT_TRUE(ring.truth);
  ASSERT_TRUE(ok) << "goal (" << gx << ", " << gy << ") not reached by t = " << bound_s
                  << " s (plan " << length_m << " m at t = " << plan_time_s << " s); robot at ("
                  << ring.Position().x() << ", " << ring.Position().y()
                  << ") at t = " << ring.truth->header.stamp.toSec();
  ROS_INFO("plan_control: goal reached at t = %.1f s (bound %.1f s, plan %.2f m, %zu plans)",
           ring.truth->header.stamp.toSec(), bound_s, length_m, ring.plans.size());

  // Phase 2: a goal inside an obstacle. From the switch on the controller has no plan: every
  // command only holds the robot where it stood (pd/hold_position), u = kp e with e the few
  // centimetres the control noise moves it between commands.
  ASSERT_TRUE(ring.planner_status);
  const std::uint32_t failures_before = ring.planner_status->failures;
  const std::uint64_t switch_ns = ring.last_ns + 1;  // the first step answered with the new goal
  const Vec2 parked = ring.Position();
  ring.goal = Vec2(bx, by);
  ASSERT_TRUE(truth_grid.IsBlocked(truth_grid.info.WorldToCell(ring.goal)))
      << "the blocked goal must lie inside an obstacle";
  const bool held = SpinUntil(ring, 1e9, [&] {
    return ring.commands.size() > 0 &&
           static_cast<int>(std::distance(ring.commands.lower_bound(switch_ns),
                                          ring.commands.end())) >= kBlockedGoalSteps;
  });
  ASSERT_TRUE(held) << "the ring stopped after the blocked goal";
  ros::WallDuration(0.2).sleep();
  ros::spinOnce();
  for (auto it = ring.commands.lower_bound(switch_ns); it != ring.commands.end(); ++it) {
    EXPECT_LT(it->second.norm(), 0.1) << "command at t = " << it->first * 1e-9;
  }
  EXPECT_GT(ring.planner_status->failures, failures_before);
  EXPECT_EQ(ring.planner_status->last_status, "goal blocked");
  EXPECT_EQ(ring.planner_status->path_poses, 0u);
  // Held, the robot stays closer than a random walk under zero commands would (sigma_u dt =
  // 0.01 m per step, about 0.01 * sqrt(30) = 0.055 m; 5 sigma = 0.27 m, the bound kept here).
  EXPECT_LT((ring.Position() - parked).norm(),
            5 * params.step_noise_m * std::sqrt(kBlockedGoalSteps + 5.0));

  // Throughout: no collision, and no plan crosses an occupied cell of the true world.
  ASSERT_TRUE(ring.sim_status);
  EXPECT_EQ(ring.sim_status->collisions, 0u);
  EXPECT_EQ(ring.sim_status->watchdog_advances, 0u);
  for (const auto& [stamp, path] : ring.plans) {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      EXPECT_TRUE(planning::SegmentClear(truth_grid, path[i], path[i + 1]))
          << "plan of t = " << stamp.toSec() << " crosses an occupied cell between (" << path[i].x()
          << ", " << path[i].y() << ") and (" << path[i + 1].x() << ", " << path[i + 1].y() << ")";
    }
  }
}

}  // namespace
}  // namespace entropy_explorer

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "plan_control_checker");
  return RUN_ALL_TESTS();
}
