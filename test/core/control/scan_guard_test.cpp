#include "entropy_explorer/core/control/scan_guard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace entropy_explorer::control {
namespace {

constexpr double kDt = 0.1;
constexpr int kRays = 120;

// A 120-ray scan from the origin of base_link that sees one wall, the line x = wall_x (rays
// within 80 degrees of +x); every other ray has no return.
struct WallScan {
  std::vector<float> ranges;
  mapping::ScanView view;
  explicit WallScan(double wall_x) : ranges(kRays, std::numeric_limits<float>::infinity()) {
    view.angle_min_rad = -M_PI;
    view.angle_increment_rad = 2.0 * M_PI / kRays;
    view.range_min_m = 0.1;
    view.range_max_m = 5.0;
    for (int i = 0; i < kRays; ++i) {
      const double a = view.angle_min_rad + i * view.angle_increment_rad;
      if (std::cos(a) > std::cos(80.0 * M_PI / 180.0)) {
        ranges[i] = static_cast<float>(wall_x / std::cos(a));
      }
    }
    view.ranges = ranges.data();
    view.count = kRays;
  }
};

TEST(ScanGuardTest, DefaultsAreValidAndBadValuesAreNamed) {
  EXPECT_TRUE(ScanGuardConfig().Validate().empty());
  ScanGuardConfig c;
  c.resolution_m = 0.0;
  c.radius_m = -1.0;
  c.margin_m = -0.01;
  c.horizon_steps = 0;
  ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0].rfind("scan_guard/resolution_m = 0 must be", 0), 0u) << e[0];
  EXPECT_EQ(e[1].rfind("scan_guard/radius_m = -1 must be", 0), 0u) << e[1];
  EXPECT_EQ(e[2].rfind("scan_guard/margin_m = -0.01 must be", 0), 0u) << e[2];
  EXPECT_EQ(e[3].rfind("scan_guard/horizon_steps = 0 must be", 0), 0u) << e[3];
  EXPECT_THROW(ScanGuard(c, SafetyConfig{}), std::invalid_argument);
  c = ScanGuardConfig();
  c.radius_m = 1e6;  // 2e7 cells a side
  e = c.Validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("at most 2000 cells"), std::string::npos) << e[0];
}

TEST(ScanGuardTest, ACommandIntoAWallThatTheScanSeesIsCutOthersPass) {
  ScanGuard guard(ScanGuardConfig{}, SafetyConfig{});
  const double reach = SafetyConfig().robot_radius_m + ScanGuardConfig().margin_m;  // 0.13 m
  const double horizon = ScanGuardConfig().horizon_steps * kDt;                     // 0.2 s
  // A wall 0.4 m ahead is beyond the reach of 1 m/s over the horizon: nothing to do.
  ASSERT_TRUE(guard.SetScan(WallScan(0.4).view));
  EXPECT_GT(guard.obstacle_points(), 10);
  EXPECT_EQ(guard.Apply(Vec2(1.0, 0.0), kDt, 1.0).action, GuardAction::kNone);
  // At 0.25 m it is not: what is left keeps the swept disc off the wall, within a cell.
  ASSERT_TRUE(guard.SetScan(WallScan(0.25).view));
  const SafeCommand into = guard.Apply(Vec2(1.0, 0.0), kDt, 1.0);
  EXPECT_NE(into.action, GuardAction::kNone);
  EXPECT_LT(into.command.x(), 1.0);
  EXPECT_GE(0.25 - into.command.x() * horizon, reach - 0.06) << into.command.x();
  EXPECT_NEAR(into.clearance_m, 0.25, 0.06);  // within a cell
  // Along the wall and away from it: unchanged (no speed limit from the scan by default).
  for (const Vec2& u : {Vec2(0.0, 1.0), Vec2(-1.0, 0.0), Vec2(0.0, -0.5)}) {
    const SafeCommand c = guard.Apply(u, kDt, 1.0);
    EXPECT_EQ(c.command, u);
    EXPECT_EQ(c.action, GuardAction::kNone);
  }
  // With the scan's speed limit, the same command along the wall at 0.25 m is slowed (full
  // speed from safety/full_speed_clearance_m, 0.35 m).
  ScanGuardConfig limited;
  limited.speed_limit = true;
  ScanGuard slow(limited, SafetyConfig{});
  ASSERT_TRUE(slow.SetScan(WallScan(0.25).view));
  const SafeCommand along = slow.Apply(Vec2(0.0, 1.0), kDt, 1.0);
  EXPECT_LT(along.command.norm(), 0.95);
  EXPECT_GT(along.command.norm(), 0.4);
}

TEST(ScanGuardTest, InsideTheMarginItBacksOut) {
  ScanGuard guard(ScanGuardConfig{}, SafetyConfig{});
  ASSERT_TRUE(guard.SetScan(WallScan(0.11).view));  // inside 0.1 m + 0.03 m
  const SafeCommand c = guard.Apply(Vec2(0.0, 0.5), kDt, 1.0);
  EXPECT_TRUE(c.backed_off);
  EXPECT_LT(c.command.x(), 0.0) << "away from the wall at +x";
}

TEST(ScanGuardTest, WithoutAScanOrWithABadOneCommandsPass) {
  ScanGuard guard(ScanGuardConfig{}, SafetyConfig{});
  EXPECT_FALSE(guard.has_scan());
  EXPECT_EQ(guard.Apply(Vec2(1.0, 0.0), kDt, 1.0).command, Vec2(1.0, 0.0));
  WallScan scan(0.3);
  ASSERT_TRUE(guard.SetScan(scan.view));
  guard.Clear();
  EXPECT_EQ(guard.Apply(Vec2(1.0, 0.0), kDt, 1.0).command, Vec2(1.0, 0.0));
  ASSERT_TRUE(guard.SetScan(scan.view));
  scan.view.angle_increment_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(guard.SetScan(scan.view));
  EXPECT_FALSE(guard.has_scan());
  EXPECT_EQ(guard.Apply(Vec2(1.0, 0.0), kDt, 1.0).command, Vec2(1.0, 0.0));
  // Disabled: nothing is guarded.
  ScanGuardConfig off;
  off.enabled = false;
  ScanGuard none(off, SafetyConfig{});
  ASSERT_TRUE(none.SetScan(WallScan(0.3).view));
  EXPECT_EQ(none.Apply(Vec2(1.0, 0.0), kDt, 1.0).command, Vec2(1.0, 0.0));
}

TEST(ScanGuardTest, ReturnsOutsideTheGridAndNoReturnsAreNoObstacle) {
  ScanGuard guard(ScanGuardConfig{}, SafetyConfig{});
  ASSERT_TRUE(guard.SetScan(WallScan(3.0).view));  // beyond radius_m 1.5
  EXPECT_EQ(guard.obstacle_points(), 0);
  const SafeCommand c = guard.Apply(Vec2(1.0, 0.0), kDt, 1.0);
  EXPECT_EQ(c.command, Vec2(1.0, 0.0));
  EXPECT_TRUE(std::isinf(c.clearance_m));
}

}  // namespace
}  // namespace entropy_explorer::control
