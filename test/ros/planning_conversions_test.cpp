#include "entropy_explorer/ros/planning_conversions.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <string>

#include "entropy_explorer/ros/controller_params.h"
#include "entropy_explorer/ros/planner_params.h"

namespace entropy_explorer::ros_conv {
namespace {

nav_msgs::OccupancyGrid SmallGrid() {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = "map";
  msg.info.width = 3;
  msg.info.height = 2;
  msg.info.resolution = 0.5f;
  msg.info.origin.position.x = -1.0;
  msg.info.origin.position.y = 2.0;
  msg.info.origin.orientation.w = 1.0;
  msg.data = {0, 100, -1, 50, 101, -128};
  return msg;
}

TEST(PlanningConversionsTest, OccupancyValuesBecomeProbabilitiesAndUnknownFlags) {
  const nav_msgs::OccupancyGrid msg = SmallGrid();
  ASSERT_EQ(OccupancyGridProblem(msg, "map"), "");
  GridInfo info;
  std::vector<float> p;
  std::vector<std::uint8_t> known;
  FromOccupancyGridMsg(msg, &info, &p, &known);
  EXPECT_EQ(info.width, 3);
  EXPECT_EQ(info.height, 2);
  EXPECT_DOUBLE_EQ(info.resolution_m, 0.5);
  EXPECT_EQ(info.origin, Vec2(-1.0, 2.0));
  // Row-major as OccupancyGrid: data[1] is cell (1, 0), whose centre is at (-0.25, 2.25).
  EXPECT_EQ(info.Index(info.WorldToCell(Vec2(-0.25, 2.25))), 1);
  const std::vector<float> expected_p = {0.0f, 1.0f, 0.5f, 0.5f, 0.5f, 0.5f};
  const std::vector<std::uint8_t> expected_known = {1, 1, 0, 1, 0, 0};
  EXPECT_EQ(p, expected_p);
  EXPECT_EQ(known, expected_known) << "-1 and values outside 0..100 are unknown";
}

TEST(PlanningConversionsTest, UnusableGridsAreNamed) {
  nav_msgs::OccupancyGrid msg = SmallGrid();
  EXPECT_NE(OccupancyGridProblem(msg, "odom").find("frame 'map', expected 'odom'"),
            std::string::npos);
  msg.data.pop_back();
  EXPECT_NE(OccupancyGridProblem(msg, "map").find("data has 5 cells, expected width * height = 6"),
            std::string::npos);
  msg = SmallGrid();
  msg.info.width = 0;
  EXPECT_NE(OccupancyGridProblem(msg, "map").find("empty grid"), std::string::npos);
  msg = SmallGrid();
  msg.info.resolution = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(OccupancyGridProblem(msg, "map").find("resolution"), std::string::npos);
  msg = SmallGrid();
  msg.info.origin.position.x = std::numeric_limits<double>::infinity();
  EXPECT_NE(OccupancyGridProblem(msg, "map").find("origin is not finite"), std::string::npos);
  msg = SmallGrid();
  msg.info.origin.orientation.z = std::sin(0.25);
  msg.info.origin.orientation.w = std::cos(0.25);
  EXPECT_NE(OccupancyGridProblem(msg, "map").find("rotated origin"), std::string::npos);
}

TEST(PlanningConversionsTest, PathRoundTripsAndCarriesStamps) {
  const std::vector<Vec2> path = {Vec2(0.5, 1.25), Vec2(-3.0, 4.0), Vec2(1e3, -1e-3)};
  const ros::Time stamp(12, 300000000), plan_stamp(11, 0);
  const nav_msgs::PathPtr msg = ToPathMsg(path, "map", stamp, plan_stamp);
  EXPECT_EQ(msg->header.frame_id, "map");
  EXPECT_EQ(msg->header.stamp, stamp);
  ASSERT_EQ(msg->poses.size(), 3u);
  for (const auto& pose : msg->poses) {
    EXPECT_EQ(pose.header.stamp, plan_stamp);
    EXPECT_EQ(pose.header.frame_id, "map");
    EXPECT_EQ(pose.pose.orientation.w, 1.0);
  }
  const auto back = FromPathMsg(*msg);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, path);

  EXPECT_TRUE(FromPathMsg(*ToPathMsg({}, "map", stamp, stamp))->empty());
  msg->poses[1].pose.position.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(FromPathMsg(*msg)) << "a non-finite pose refuses the whole path";
}

TEST(PlanningConversionsTest, NoGoalIsAnEmptyFrameOrANanPosition) {
  geometry_msgs::PoseStamped goal;
  goal.header.frame_id = "map";
  goal.pose.position.x = 3.0;
  EXPECT_FALSE(IsNoGoal(goal));
  goal.pose.position.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(IsNoGoal(goal));
  goal.pose.position.y = 0.0;
  goal.header.frame_id = "";
  EXPECT_TRUE(IsNoGoal(goal));
  const geometry_msgs::PoseStamped none = MakeNoGoal(ros::Time(5, 0));
  EXPECT_TRUE(IsNoGoal(none));
  EXPECT_EQ(none.header.stamp, ros::Time(5, 0));
}

TEST(PlannerParamsTest, DefaultsAreValidAndUnknownPlannerNamesTheAllowedValues) {
  ros_params::PlannerNodeConfig config;
  EXPECT_TRUE(config.Validate().empty());
  config.planner = "rrt";
  EXPECT_TRUE(config.Validate().empty());
  config.planner = "dijkstra";
  config.sync_queue_size = 0;
  config.replanner.inflation.margin_m = -1.0;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0], "planner must be one of astar, rrt; got 'dijkstra'");
  EXPECT_EQ(errors[1].rfind("inflation/", 0), 0u) << errors[1];
  EXPECT_NE(errors[2].find("sync_queue_size"), std::string::npos);
}

TEST(ControllerParamsTest, DefaultsAreValidAndUnknownControllerNamesTheAllowedValues) {
  ros_params::ControllerNodeConfig config;
  EXPECT_TRUE(config.Validate().empty());
  config.controller = "open_loop";
  EXPECT_TRUE(config.Validate().empty());
  config.controller = "pid";
  config.first_step_dt_s = 0.0;
  ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], "controller must be one of pd, open_loop; got 'pid'");
  EXPECT_NE(errors[1].find("first_step_dt_s"), std::string::npos);

  // Only the selected controller's gains are checked, with its prefix.
  config = ros_params::ControllerNodeConfig();
  config.follower.open_loop.nominal_speed_mps = -1.0;
  EXPECT_TRUE(config.Validate().empty());
  config.controller = "open_loop";
  errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("open_loop/nominal_speed_mps", 0), 0u) << errors[0];
}

TEST(ControllerParamsTest, UnknownAdvanceRuleAndBadSafetyValuesAreNamed) {
  ros_params::ControllerNodeConfig config;
  config.advance = "distance";
  config.follower.safety.full_speed_clearance_m = 0.1;  // below slow_clearance_m 0.15
  config.follower.safety.robot_radius_m = -0.1;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].rfind("safety/robot_radius_m = -0.1", 0), 0u) << errors[0];
  EXPECT_EQ(errors[1].rfind("safety/full_speed_clearance_m = 0.1", 0), 0u) << errors[1];
  EXPECT_EQ(errors[2], "pd/advance must be one of progress, tolerance; got 'distance'");
}

TEST(ControllerParamsTest, BadScanGuardValuesAreNamed) {
  ros_params::ControllerNodeConfig config;
  config.follower.scan_guard.resolution_m = -0.05;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("scan_guard/resolution_m = -0.05 must be finite and > 0", 0), 0u)
      << errors[0];
}

TEST(ControllerParamsTest, BadRecoveryHoldBudgetIsNamed) {
  ros_params::ControllerNodeConfig config;
  config.recovery_hold.max_hold_s = -2.0;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("recovery_hold/max_hold_s = -2 must be finite and >= 0", 0), 0u)
      << errors[0];
}

TEST(ControllerParamsTest, ShippedYamlStatesTheDefaults) {
  // config/controller.yaml documents the defaults; it must not drift from the structs.
  const YAML::Node y = YAML::LoadFile(std::string(EE_SOURCE_DIR) + "/config/controller.yaml");
  const ros_params::ControllerNodeConfig d;
  const control::PdControllerConfig& pd = d.follower.pd;
  const control::SafetyConfig& s = d.follower.safety;
  EXPECT_EQ(y["controller"].as<std::string>(), d.controller);
  EXPECT_EQ(y["pd"]["kp"].as<double>(), pd.kp);
  EXPECT_EQ(y["pd"]["kd"].as<double>(), pd.kd);
  EXPECT_EQ(y["pd"]["max_speed_mps"].as<double>(), pd.max_speed_mps);
  EXPECT_EQ(y["pd"]["advance"].as<std::string>(), d.advance);
  EXPECT_EQ(y["pd"]["advance"].as<std::string>(), control::ToString(pd.advance));
  EXPECT_EQ(y["pd"]["waypoint_tolerance_m"].as<double>(), pd.waypoint_tolerance_m);
  EXPECT_EQ(y["pd"]["hold_position"].as<bool>(), pd.hold_position);
  EXPECT_EQ(y["safety"]["enabled"].as<bool>(), s.enabled);
  EXPECT_EQ(y["safety"]["robot_radius_m"].as<double>(), s.robot_radius_m);
  EXPECT_EQ(y["safety"]["occupied_threshold"].as<double>(), s.occupied_threshold);
  EXPECT_EQ(y["safety"]["slow_clearance_m"].as<double>(), s.slow_clearance_m);
  EXPECT_EQ(y["safety"]["full_speed_clearance_m"].as<double>(), s.full_speed_clearance_m);
  EXPECT_EQ(y["safety"]["min_speed_mps"].as<double>(), s.min_speed_mps);
  EXPECT_EQ(y["safety"]["guard_margin_m"].as<double>(), s.guard_margin_m);
  EXPECT_EQ(y["safety"]["guard_horizon_steps"].as<int>(), s.guard_horizon_steps);
  EXPECT_EQ(y["safety"]["guard_halvings"].as<int>(), s.guard_halvings);
  EXPECT_EQ(y["open_loop"]["nominal_speed_mps"].as<double>(),
            d.follower.open_loop.nominal_speed_mps);
  EXPECT_EQ(y["first_step_dt_s"].as<double>(), d.first_step_dt_s);
  EXPECT_EQ(y["sync_queue_size"].as<int>(), d.sync_queue_size);
  EXPECT_EQ(y["scan_guard"]["enabled"].as<bool>(), d.follower.scan_guard.enabled);
  EXPECT_EQ(y["scan_guard"]["resolution_m"].as<double>(), d.follower.scan_guard.resolution_m);
  EXPECT_EQ(y["scan_guard"]["radius_m"].as<double>(), d.follower.scan_guard.radius_m);
  EXPECT_EQ(y["scan_guard"]["margin_m"].as<double>(), d.follower.scan_guard.margin_m);
  EXPECT_EQ(y["scan_guard"]["horizon_steps"].as<int>(), d.follower.scan_guard.horizon_steps);
  EXPECT_EQ(y["scan_guard"]["speed_limit"].as<bool>(), d.follower.scan_guard.speed_limit);
  EXPECT_EQ(y["recovery_hold"]["enabled"].as<bool>(), d.recovery_hold.enabled);
  EXPECT_EQ(y["recovery_hold"]["max_hold_s"].as<double>(), d.recovery_hold.max_hold_s);
  EXPECT_EQ(y["map_frame"].as<std::string>(), d.map_frame);
  EXPECT_EQ(y["base_frame"].as<std::string>(), d.base_frame);
}

}  // namespace
}  // namespace entropy_explorer::ros_conv
