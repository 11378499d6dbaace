#include "entropy_explorer/core/control/safety_guard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace entropy_explorer::control {
namespace {

// 20 x 20 cells of 0.1 m; column 10 is a wall whose left face is at x = 1.0 m.
ClearanceMap WallMap() {
  GridInfo info;
  info.width = 20;
  info.height = 20;
  info.resolution_m = 0.1;
  std::vector<std::uint8_t> obstacle(info.NumCells(), 0);
  for (int y = 0; y < info.height; ++y) obstacle[info.Index(Cell(10, y))] = 1;
  ClearanceMap map;
  map.SetObstacles(info, obstacle);
  return map;
}

// The guard's numbers below are worked out for a margin of 0.05 m (r = 0.1 + 0.05 = 0.15 m)
// and the speed limit 0.25 m/s at <= 0.15 m, full speed at >= 0.5 m.
SafetyConfig Margin5cm() {
  SafetyConfig c;
  c.guard_margin_m = 0.05;
  c.slow_clearance_m = 0.15;
  c.full_speed_clearance_m = 0.5;
  c.min_speed_mps = 0.25;
  return c;
}

TEST(SafetyGuardTest, DefaultConfigIsValid) { EXPECT_TRUE(SafetyConfig().Validate().empty()); }

TEST(SafetyGuardTest, BadConfigNamesEveryField) {
  SafetyConfig c;
  c.robot_radius_m = 0.0;
  c.occupied_threshold = 1.0;
  c.slow_clearance_m = -0.1;
  c.full_speed_clearance_m = std::numeric_limits<double>::quiet_NaN();
  c.min_speed_mps = 0.0;
  c.guard_margin_m = -0.01;
  c.guard_horizon_steps = 0;
  c.guard_halvings = -1;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 8u);
  const char* fields[] = {"robot_radius_m = 0",     "occupied_threshold = 1",
                          "slow_clearance_m = -0.1", "full_speed_clearance_m = nan",
                          "min_speed_mps = 0",      "guard_margin_m = -0.01",
                          "guard_horizon_steps = 0", "guard_halvings = -1"};
  for (std::size_t i = 0; i < e.size(); ++i) {
    EXPECT_NE(e[i].find(fields[i]), std::string::npos) << e[i];
  }
  EXPECT_THROW(SafetyGuard{c}, std::invalid_argument);

  SafetyConfig inverted;
  inverted.full_speed_clearance_m = inverted.slow_clearance_m;
  const ValidationErrors e2 = inverted.Validate();
  ASSERT_EQ(e2.size(), 1u);
  EXPECT_NE(e2[0].find("full_speed_clearance_m = 0.15 must be finite and > slow_clearance_m"),
            std::string::npos)
      << e2[0];
}

TEST(SafetyGuardTest, SpeedLimitIsLinearInClearanceBetweenTheTwoClearances) {
  SafetyConfig c;  // 0.25 m/s at <= 0.15 m, full speed at >= 0.5 m
  c.slow_clearance_m = 0.15;
  c.full_speed_clearance_m = 0.5;
  c.min_speed_mps = 0.25;
  const SafetyGuard guard{c};
  EXPECT_DOUBLE_EQ(guard.SpeedLimit(0.0, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(guard.SpeedLimit(0.15, 1.0), 0.25);
  EXPECT_NEAR(guard.SpeedLimit(0.325, 1.0), 0.625, 1e-12);
  EXPECT_DOUBLE_EQ(guard.SpeedLimit(0.5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(guard.SpeedLimit(std::numeric_limits<double>::infinity(), 1.0), 1.0);
  EXPECT_DOUBLE_EQ(guard.SpeedLimit(std::numeric_limits<double>::quiet_NaN(), 1.0), 0.25);
  EXPECT_DOUBLE_EQ(guard.SpeedLimit(0.0, 0.1), 0.1);  // never above the controller's limit
}

TEST(SafetyGuardTest, ACommandHeadingIntoAWallAtTheGuardDistanceIsStopped) {
  const ClearanceMap map = WallMap();
  const SafetyGuard guard{Margin5cm()};
  // Clearance 0.15 = robot radius + margin: any step towards the wall is too close.
  const SafeCommand s = guard.Apply(map, Vec2(0.85, 1.0), Vec2(1.0, 0.0), 0.1, 1.0);
  EXPECT_EQ(s.action, GuardAction::kStopped);
  EXPECT_EQ(s.command, Vec2::Zero());
  EXPECT_EQ(s.scale, 0.0);
  EXPECT_NEAR(s.clearance_m, 0.15, 1e-6);
}

TEST(SafetyGuardTest, ACommandThatWouldEnterTheMarginWithinTheHorizonIsSlowedUntilClear) {
  const ClearanceMap map = WallMap();
  const SafetyGuard guard{Margin5cm()};
  // Clearance 0.2: speed limit 0.25 + 0.75 * 0.05 / 0.35 = 0.357 m/s; over 0.5 s the disc would
  // travel 0.18 m (to clearance 0.02), half of it 0.09 m (0.11), a quarter 0.045 m (0.155 >=
  // 0.15): clear at scale 1/4.
  const SafeCommand s = guard.Apply(map, Vec2(0.8, 1.0), Vec2(1.0, 0.0), 0.1, 1.0);
  const double limit = 0.25 + 0.75 * 0.05 / 0.35;
  EXPECT_NEAR(s.speed_limit_mps, limit, 1e-6);
  EXPECT_EQ(s.action, GuardAction::kSlowed);
  EXPECT_DOUBLE_EQ(s.scale, 0.25);
  EXPECT_NEAR(s.command.x(), 0.25 * limit, 1e-6);
  EXPECT_NEAR(s.command.y(), 0.0, 1e-12);
}

TEST(SafetyGuardTest, ADiagonalCommandIntoTheWallSlidesAlongIt) {
  const ClearanceMap map = WallMap();
  const SafetyGuard guard{Margin5cm()};
  const SafeCommand s = guard.Apply(map, Vec2(0.85, 1.0), Vec2(0.6, 0.8), 0.1, 1.0);
  EXPECT_EQ(s.action, GuardAction::kSlid);
  EXPECT_NEAR(s.command.x(), 0.0, 1e-6);  // the component into the wall is gone
  EXPECT_GT(s.command.y(), 0.0);
  EXPECT_LE(s.command.norm(), s.speed_limit_mps + 1e-12);
}

TEST(SafetyGuardTest, ARobotInsideTheMarginMayNotGetCloserAndBacksOut) {
  const ClearanceMap map = WallMap();
  const SafetyGuard guard{Margin5cm()};
  const Vec2 close(0.92, 1.0);  // clearance 0.08 < 0.15
  // Backing out restores the margin over the horizon: (0.15 - 0.08) / 0.5 s = 0.14 m/s.
  const double back = 0.07 / 0.5;
  const SafeCommand away = guard.Apply(map, close, Vec2(-0.25, 0.0), 0.1, 1.0);
  EXPECT_EQ(away.action, GuardAction::kNone);
  EXPECT_TRUE(away.backed_off);
  EXPECT_NEAR(away.command.x(), -0.25 - back, 1e-6);
  const SafeCommand along = guard.Apply(map, close, Vec2(0.0, 0.25), 0.1, 1.0);
  EXPECT_EQ(along.action, GuardAction::kNone);
  EXPECT_NEAR(along.command.x(), -back, 1e-6);
  EXPECT_NEAR(along.command.y(), 0.25, 1e-12);
  const SafeCommand closer = guard.Apply(map, close, Vec2(0.25, 0.0), 0.1, 1.0);
  EXPECT_EQ(closer.action, GuardAction::kStopped);
  EXPECT_TRUE(closer.backed_off);
  EXPECT_NEAR(closer.command.x(), -back, 1e-6);
  EXPECT_NEAR(closer.command.y(), 0.0, 1e-12);
}

TEST(SafetyGuardTest, AClearCommandPassesAndFarFromWallsAtFullSpeed) {
  const ClearanceMap map = WallMap();
  const SafetyGuard guard{Margin5cm()};
  const SafeCommand s = guard.Apply(map, Vec2(0.3, 1.0), Vec2(0.0, 1.0), 0.1, 1.0);
  EXPECT_EQ(s.action, GuardAction::kNone);
  EXPECT_DOUBLE_EQ(s.speed_limit_mps, 1.0);  // clearance 0.7 >= 0.5
  EXPECT_EQ(s.command, Vec2(0.0, 1.0));
}

TEST(SafetyGuardTest, WithoutAMapOrDisabledTheCommandIsUnchanged) {
  const SafetyGuard guard{SafetyConfig{}};
  const ClearanceMap none;
  const SafeCommand s = guard.Apply(none, Vec2(0.85, 1.0), Vec2(1.0, 0.0), 0.1, 1.0);
  EXPECT_EQ(s.action, GuardAction::kNone);
  EXPECT_EQ(s.command, Vec2(1.0, 0.0));
  SafetyConfig off;
  off.enabled = false;
  const SafeCommand t =
      SafetyGuard{off}.Apply(WallMap(), Vec2(0.85, 1.0), Vec2(1.0, 0.0), 0.1, 1.0);
  EXPECT_EQ(t.action, GuardAction::kNone);
  EXPECT_EQ(t.command, Vec2(1.0, 0.0));
}

TEST(SafetyGuardTest, ABadStepLengthCannotBeCheckedAndStops) {
  const ClearanceMap map = WallMap();
  const SafetyGuard guard{SafetyConfig{}};
  for (double dt : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    const SafeCommand s = guard.Apply(map, Vec2(0.3, 1.0), Vec2(0.0, 1.0), dt, 1.0);
    EXPECT_EQ(s.action, GuardAction::kStopped) << dt;
    EXPECT_EQ(s.command, Vec2::Zero());
  }
}

}  // namespace
}  // namespace entropy_explorer::control
