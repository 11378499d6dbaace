#include "entropy_explorer/core/control/open_loop_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace entropy_explorer::control {
namespace {

TEST(OpenLoopControllerTest, BadConfigIsRejectedWithTheField) {
  OpenLoopControllerConfig config;
  config.nominal_speed_mps = -1.0;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("nominal_speed_mps = -1"), std::string::npos);
  EXPECT_THROW(OpenLoopController{config}, std::invalid_argument);
  EXPECT_TRUE(OpenLoopControllerConfig().Validate().empty());
}

TEST(OpenLoopControllerTest, ReachesTheEndAfterPathLengthOverSpeed) {
  OpenLoopControllerConfig config;
  config.nominal_speed_mps = 0.5;
  OpenLoopController controller(config);
  // Segments 3, 4 and 5 m: 12 m at 0.5 m/s = 24 s.
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(3, 0), Vec2(3, 4), Vec2(0, 0)};
  controller.SetPath(path);
  EXPECT_EQ(controller.waypoint_index(), 1u);
  const double dt = 0.07;  // does not divide the segment times: steps straddle corners
  Vec2 p = path.front();
  int steps = 0;
  while (!controller.Done() && steps < 10000) {
    const Vec2 u = controller.Compute(Vec2(99.0, 99.0), dt);  // position is ignored
    EXPECT_LE(u.norm(), 0.5 + 1e-12);
    p += u * dt;
    ++steps;
  }
  ASSERT_TRUE(controller.Done());
  EXPECT_EQ(steps, static_cast<int>(std::ceil(24.0 / dt)));
  EXPECT_NEAR(controller.elapsed_s(), steps * dt, 1e-9);
  EXPECT_LT((p - path.back()).norm(), 1e-9);
  EXPECT_EQ(controller.Compute(p, dt), Vec2::Zero());
}

TEST(OpenLoopControllerTest, CommandsSegmentDirectionAtNominalSpeed) {
  OpenLoopController controller(OpenLoopControllerConfig{});
  controller.SetPath({Vec2(0, 0), Vec2(2, 0), Vec2(2, 2)});
  Vec2 u = controller.Compute(Vec2::Zero(), 0.5);
  EXPECT_NEAR(u.x(), 1.0, 1e-12);
  EXPECT_NEAR(u.y(), 0.0, 1e-12);
  EXPECT_EQ(controller.waypoint_index(), 1u);
  u = controller.Compute(Vec2::Zero(), 1.5);  // t = 2 s: end of segment 0
  EXPECT_EQ(controller.waypoint_index(), 2u);
  u = controller.Compute(Vec2::Zero(), 0.5);
  EXPECT_NEAR(u.x(), 0.0, 1e-12);
  EXPECT_NEAR(u.y(), 1.0, 1e-12);
  EXPECT_FALSE(controller.Done());
  controller.Compute(Vec2::Zero(), 1.5);
  EXPECT_TRUE(controller.Done());
}

TEST(OpenLoopControllerTest, ShortPathsAndBadInputs) {
  OpenLoopController controller(OpenLoopControllerConfig{});
  EXPECT_TRUE(controller.Done());
  controller.SetPath({Vec2(1, 1)});
  EXPECT_TRUE(controller.Done());
  EXPECT_EQ(controller.Compute(Vec2::Zero(), 0.1), Vec2::Zero());
  controller.SetPath({Vec2(1, 1), Vec2(1, 1)});  // zero length
  EXPECT_TRUE(controller.Done());
  controller.SetPath({Vec2(0, 0), Vec2(0, 0), Vec2(1, 0)});  // zero-length first segment
  EXPECT_EQ(controller.waypoint_index(), 2u);
  EXPECT_EQ(controller.Compute(Vec2::Zero(), -0.1), Vec2::Zero());
  EXPECT_EQ(controller.Compute(Vec2::Zero(), std::numeric_limits<double>::quiet_NaN()),
            Vec2::Zero());
  EXPECT_DOUBLE_EQ(controller.elapsed_s(), 0.0);
  EXPECT_THROW(controller.SetPath({Vec2(0, std::numeric_limits<double>::infinity())}),
               std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::control
