// The route follower's configuration: the tracking law (~controller), its parameters, and the
// path it drives from the robot's first position.
#include "entropy_explorer/ros/route_params.h"

#include <gtest/gtest.h>

#include <string>

namespace entropy_explorer::ros_params {
namespace {

bool Names(const ValidationErrors& errors, const std::string& what) {
  for (const std::string& e : errors) {
    if (e.find(what) != std::string::npos) return true;
  }
  return false;
}

RouteFollowerConfig ValidRoute() {
  RouteFollowerConfig c;
  c.waypoints = {Vec2(1.0, 0.0), Vec2(1.0, 2.0)};
  return c;
}

TEST(RouteParamsTest, BothLawsAreValidAndTheFollowerIsUnguarded) {
  for (const std::string law : {"pd", "open_loop"}) {
    RouteFollowerConfig c = ValidRoute();
    c.controller = law;
    EXPECT_TRUE(c.Validate().empty()) << law;
    // No map reaches the route follower: its PD commands must not be guarded (or limited).
    EXPECT_FALSE(c.follower.safety.enabled) << law;
  }
}

TEST(RouteParamsTest, AnUnknownControllerNamesTheAllowedValues) {
  RouteFollowerConfig c = ValidRoute();
  c.controller = "openloop";
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "controller must be one of pd, open_loop; got 'openloop'");
}

TEST(RouteParamsTest, OnlyTheSelectedLawsParametersAreChecked) {
  RouteFollowerConfig c = ValidRoute();
  c.follower.open_loop.nominal_speed_mps = -1.0;
  c.follower.pd.kp = 0.0;
  c.controller = "open_loop";
  ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(Names(e, "open_loop/nominal_speed_mps")) << e[0];
  c.controller = "pd";
  e = c.Validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(Names(e, "pd/kp")) << e[0];
}

TEST(RouteParamsTest, EveryBadFieldIsNamed) {
  RouteFollowerConfig c;
  c.loops = 0;
  c.pose_source = "imu";
  c.first_step_dt_s = 0.0;
  c.done_hold_steps = -1;
  const ValidationErrors e = c.Validate();
  EXPECT_EQ(e.size(), 5u);
  EXPECT_TRUE(Names(e, "waypoints must list at least one"));
  EXPECT_TRUE(Names(e, "loops must be >= 1, got 0"));
  EXPECT_TRUE(Names(e, "pose_source must be one of odom, ground_truth, pose; got 'imu'"));
  EXPECT_TRUE(Names(e, "first_step_dt_s must be finite and > 0"));
  EXPECT_TRUE(Names(e, "done_hold_steps must be >= 0"));
}

TEST(RouteParamsTest, ThePathStartsAtTheRobotAndRepeatsTheLoops) {
  RouteFollowerConfig c = ValidRoute();
  c.loops = 2;
  const std::vector<Vec2> path = c.PathFrom(Vec2(-0.5, 0.25));
  ASSERT_EQ(path.size(), 5u);
  EXPECT_EQ(path[0], Vec2(-0.5, 0.25));
  EXPECT_EQ(path[1], Vec2(1.0, 0.0));
  EXPECT_EQ(path[2], Vec2(1.0, 2.0));
  EXPECT_EQ(path[3], Vec2(1.0, 0.0));
  EXPECT_EQ(path[4], Vec2(1.0, 2.0));
}

// Both laws, handed the same path through the follower config the loader builds, drive the
// same route: with an ideal plant p += u dt each reaches the last waypoint, PD by feedback and
// open loop by timing alone (exactly: it commands the mean velocity of a straddled step).
TEST(RouteParamsTest, EitherLawDrivesTheRouteToItsEnd) {
  for (const control::ControllerType law :
       {control::ControllerType::kPd, control::ControllerType::kOpenLoop}) {
    RouteFollowerConfig c = ValidRoute();
    c.follower.controller = law;
    control::PathFollower follower(c.follower);
    const Vec2 start(0.0, 0.0);
    ASSERT_TRUE(follower.UpdatePath(c.PathFrom(start)));
    Vec2 p = start;
    int steps = 0;
    for (; !follower.Done() && steps < 1000; ++steps) {
      p += follower.Compute(p, c.first_step_dt_s) * c.first_step_dt_s;
    }
    EXPECT_TRUE(follower.Done()) << control::ToString(law);
    EXPECT_LT((p - c.waypoints.back()).norm(), 0.06) << control::ToString(law);
    // 3 m at no more than 1 m/s: at least 30 steps.
    EXPECT_GE(steps, 30) << control::ToString(law);
  }
}

}  // namespace
}  // namespace entropy_explorer::ros_params
