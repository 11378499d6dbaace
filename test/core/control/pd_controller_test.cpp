#include "entropy_explorer/core/control/pd_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace entropy_explorer::control {
namespace {

// Integrates the plant p' = u with forward Euler until Done() or `max_steps`.
struct SimRun {
  Vec2 final_position;
  int steps = 0;
  double min_error_x = std::numeric_limits<double>::infinity();
  double max_speed = 0.0;
};

SimRun Simulate(PdController* controller, Vec2 p, double dt, int max_steps, double target_x) {
  SimRun run;
  for (; run.steps < max_steps && !controller->Done(); ++run.steps) {
    const Vec2 u = controller->Compute(p, dt);
    run.max_speed = std::max(run.max_speed, u.norm());
    p += u * dt;
    run.min_error_x = std::min(run.min_error_x, target_x - p.x());
  }
  run.final_position = p;
  return run;
}

TEST(PdControllerTest, DefaultConfigIsValid) { EXPECT_TRUE(PdControllerConfig().Validate().empty()); }

TEST(PdControllerTest, BadConfigListsEveryField) {
  PdControllerConfig config;
  config.kp = 0.0;
  config.kd = -1.0;
  config.max_speed_mps = std::numeric_limits<double>::quiet_NaN();
  config.waypoint_tolerance_m = -0.2;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_NE(errors[0].find("kp"), std::string::npos);
  EXPECT_NE(errors[1].find("kd"), std::string::npos);
  EXPECT_NE(errors[2].find("max_speed_mps"), std::string::npos);
  EXPECT_NE(errors[3].find("waypoint_tolerance_m = -0.2"), std::string::npos);
  try {
    PdController controller(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint_tolerance_m"), std::string::npos);
  }
}

TEST(PdControllerTest, StepResponseConvergesWithoutOvershoot) {
  // Unsaturated error recurrence: e[k+1] = (1 - kp dt - kd) e[k] + kd e[k-1] (header). With
  // kp dt + kd = 0.15 <= 1 both coefficients are >= 0, so e stays >= 0: the derived overshoot
  // bound is zero (only rounding, 1e-12 m). Saturation only shortens steps along e.
  PdControllerConfig config;
  config.waypoint_tolerance_m = 1e-3;
  PdController controller(config);
  controller.SetPath({Vec2(5.0, 0.0)});
  const double dt = 0.05;
  // Saturated for ~4 m at 1 m/s (80 steps), then |e| shrinks by the dominant root
  // 0.955 per step (root of l^2 - 0.85 l - 0.1): ln(1.1 / 1e-3) / -ln(0.955) ~ 150 steps.
  const SimRun run = Simulate(&controller, Vec2::Zero(), dt, 400, 5.0);
  EXPECT_TRUE(controller.Done());
  EXPECT_LT(run.steps, 400);
  EXPECT_GE(run.min_error_x, -1e-12);
  EXPECT_LT((run.final_position - Vec2(5.0, 0.0)).norm(), 1e-3);
  EXPECT_NEAR(run.final_position.y(), 0.0, 1e-12);
}

TEST(PdControllerTest, FirstCommandIsProportionalThenDerivativeActs) {
  PdControllerConfig config;
  config.kp = 2.0;
  config.kd = 0.5;
  config.max_speed_mps = 100.0;
  PdController controller(config);
  controller.SetPath({Vec2(1.0, 0.0)});
  const Vec2 u0 = controller.Compute(Vec2::Zero(), 0.1);
  EXPECT_NEAR(u0.x(), 2.0, 1e-12);  // kp * 1, no derivative on the first call
  // e goes 1.0 -> 0.5 in 0.1 s: de/dt = -5, u = 2 * 0.5 + 0.5 * -5 = -1.5.
  const Vec2 u1 = controller.Compute(Vec2(0.5, 0.0), 0.1);
  EXPECT_NEAR(u1.x(), -1.5, 1e-12);
  EXPECT_NEAR(u1.y(), 0.0, 1e-12);
}

TEST(PdControllerTest, SaturatesAtMaxSpeedKeepingDirection) {
  PdControllerConfig config;
  config.max_speed_mps = 0.7;
  PdController controller(config);
  controller.SetPath({Vec2(30.0, 40.0)});
  const Vec2 u = controller.Compute(Vec2::Zero(), 0.1);
  EXPECT_NEAR(u.norm(), 0.7, 1e-12);
  EXPECT_NEAR(u.x(), 0.7 * 0.6, 1e-12);
  EXPECT_NEAR(u.y(), 0.7 * 0.8, 1e-12);
  const SimRun run = Simulate(&controller, Vec2::Zero(), 0.1, 1000, 30.0);
  EXPECT_LE(run.max_speed, 0.7 + 1e-12);
}

TEST(PdControllerTest, AdvancesThroughWaypointsAndStopsAtTheEnd) {
  PdController controller(PdControllerConfig{});
  const std::vector<Vec2> path = {Vec2(0.0, 0.0), Vec2(2.0, 0.0), Vec2(2.0, 2.0), Vec2(0.0, 2.0)};
  controller.SetPath(path);
  EXPECT_EQ(controller.waypoint_index(), 0u);
  Vec2 p(0.0, 0.0);
  std::size_t last_index = 0;
  for (int k = 0; k < 2000 && !controller.Done(); ++k) {
    const Vec2 u = controller.Compute(p, 0.05);
    EXPECT_GE(controller.waypoint_index(), last_index);  // never goes back
    last_index = controller.waypoint_index();
    p += u * 0.05;
  }
  ASSERT_TRUE(controller.Done());
  EXPECT_EQ(controller.waypoint_index(), path.size());
  EXPECT_LT((p - path.back()).norm(), 0.2);
  EXPECT_EQ(controller.Compute(p, 0.05), Vec2::Zero());
  // Pushed away, it heads back to where it stopped (hold_position); the report's rule: zero.
  const Vec2 back = controller.Compute(Vec2(10.0, 10.0), 0.05);
  EXPECT_NEAR(back.normalized().dot((p - Vec2(10.0, 10.0)).normalized()), 1.0, 1e-12);
  PdControllerConfig report;
  report.hold_position = false;
  PdController zero(report);
  zero.SetPath(path);
  for (const Vec2& w : path) zero.Compute(w, 0.05);  // standing on each waypoint in turn
  ASSERT_TRUE(zero.Done());
  EXPECT_EQ(zero.Compute(Vec2(10.0, 10.0), 0.05), Vec2::Zero());
}

TEST(PdControllerTest, StartingOnAWaypointSkipsItInTheSameCall) {
  PdController controller(PdControllerConfig{});
  controller.SetPath({Vec2(0.0, 0.0), Vec2(0.04, 0.0), Vec2(3.0, 0.0)});
  const Vec2 u = controller.Compute(Vec2::Zero(), 0.1);
  EXPECT_EQ(controller.waypoint_index(), 2u);
  EXPECT_NEAR(u.x(), 1.0, 1e-12);  // kp * 3 clamped to 1
}

TEST(PdControllerTest, AdvanceRuleNamesRoundTripAndUnknownNamesAreRefused) {
  for (WaypointAdvance a : {WaypointAdvance::kProgress, WaypointAdvance::kTolerance}) {
    EXPECT_EQ(ParseWaypointAdvance(ToString(a)), a);
  }
  EXPECT_FALSE(ParseWaypointAdvance("distance"));
  EXPECT_FALSE(ParseWaypointAdvance(""));
}

TEST(PdControllerTest, ProgressAdvancesOnceTheProjectionPassesTheWaypoint) {
  PdControllerConfig config;
  config.advance = WaypointAdvance::kProgress;
  config.waypoint_tolerance_m = 0.05;
  PdController controller(config);
  const std::vector<Vec2> path = {Vec2(0.0, 0.0), Vec2(2.0, 0.0), Vec2(2.0, 2.0)};
  controller.SetPath(path);
  controller.Compute(Vec2(0.0, 0.0), 0.1);  // on the start: on to (2, 0)
  EXPECT_EQ(controller.waypoint_index(), 1u);
  // 0.32 m from the corner but not yet past it along the segment (0, 0) -> (2, 0): keep going.
  controller.Compute(Vec2(1.9, 0.3), 0.1);
  EXPECT_EQ(controller.waypoint_index(), 1u);
  // Past the end of the segment, 0.32 m from the corner: on to (2, 2).
  const Vec2 u = controller.Compute(Vec2(2.1, -0.3), 0.1);
  EXPECT_EQ(controller.waypoint_index(), 2u);
  EXPECT_NEAR(u.normalized().dot(Vec2(-0.1, 2.3).normalized()), 1.0, 1e-12);
  // The report's rule at the same places: 0.32 m is outside its 0.2 m tolerance.
  PdControllerConfig old;
  old.advance = WaypointAdvance::kTolerance;
  old.waypoint_tolerance_m = 0.2;
  PdController report(old);
  report.SetPath(path);
  report.Compute(Vec2(0.0, 0.0), 0.1);
  report.Compute(Vec2(2.1, -0.3), 0.1);
  EXPECT_EQ(report.waypoint_index(), 1u);
  report.Compute(Vec2(1.85, 0.1), 0.1);  // 0.18 m before the corner: it turns already
  EXPECT_EQ(report.waypoint_index(), 2u);
}

// Max cross-track error to `path` of the noise-free plant p' = u driven by `controller`.
double MaxCrossTrack(PdController* controller, const std::vector<Vec2>& path) {
  controller->SetPath(path);
  Vec2 p = path.front();
  double worst = 0.0;
  for (int k = 0; k < 2000 && !controller->Done(); ++k) {
    p += controller->Compute(p, 0.1) * 0.1;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Vec2 ab = path[i] - path[i - 1];
      const double s = std::clamp((p - path[i - 1]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (path[i - 1] + s * ab)).norm());
    }
    worst = std::max(worst, best);
  }
  EXPECT_TRUE(controller->Done());
  return worst;
}

TEST(PdControllerTest, ProgressWithATightToleranceDoesNotCutCornersTheReportsRuleDoes) {
  const std::vector<Vec2> path = {Vec2(0.0, 0.0), Vec2(3.0, 0.0), Vec2(3.0, 3.0), Vec2(0.0, 3.0)};
  PdControllerConfig tight;
  tight.advance = WaypointAdvance::kProgress;
  tight.waypoint_tolerance_m = 0.05;
  PdController progress(tight);
  // It drives along each leg (no overshoot) to within 0.05 m of the corner: the chord from there
  // to the next corner is never farther than those 0.05 m from the path.
  EXPECT_LT(MaxCrossTrack(&progress, path), 0.05);
  PdControllerConfig old;
  old.advance = WaypointAdvance::kTolerance;
  old.waypoint_tolerance_m = 0.2;
  PdController report(old);
  // It turns 0.2 m before each corner: the chord to the next corner (3 m on) cuts the corner
  // by up to 0.2 * 3 / 3.2 = 0.19 m.
  EXPECT_GT(MaxCrossTrack(&report, path), 0.1);
}

TEST(PdControllerTest, EmptyPathAndBadInputsGiveZero) {
  PdController controller(PdControllerConfig{});
  EXPECT_TRUE(controller.Done());
  EXPECT_EQ(controller.Compute(Vec2::Zero(), 0.1), Vec2::Zero());
  controller.SetPath({});
  EXPECT_TRUE(controller.Done());
  controller.SetPath({Vec2(1.0, 0.0)});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(controller.Compute(Vec2(nan, 0.0), 0.1), Vec2::Zero());
  // A bad dt drops only the derivative term.
  const Vec2 u = controller.Compute(Vec2(0.5, 0.0), nan);
  EXPECT_NEAR(u.x(), 0.5, 1e-12);
  EXPECT_THROW(controller.SetPath({Vec2(nan, 0.0)}), std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::control

namespace entropy_explorer::control {
namespace {

// Idle with hold_position: the first idle call sets the hold point (zero command there), later
// calls drive back to it with kp e; a new path ends the hold, and its end starts a new one.
TEST(PdControllerTest, ResumeDropsTheDerivativeAndTheIdlePointButKeepsThePath) {
  PdControllerConfig config;
  config.kp = 2.0;
  config.kd = 0.5;
  config.max_speed_mps = 100.0;
  PdController controller(config);
  controller.SetPath({Vec2(5.0, 0.0), Vec2(5.0, 5.0)});
  controller.Compute(Vec2(4.0, 0.0), 0.1);  // e = 1
  // The estimate jumps by 2 m while commands are withheld: without Resume() the derivative of
  // that jump kicks the command (e 1 -> 3: u = 2 * 3 + 0.5 * 20 = 16).
  PdController kicked = controller;
  EXPECT_NEAR(kicked.Compute(Vec2(2.0, 0.0), 0.1).x(), 16.0, 1e-12);
  controller.Resume();
  EXPECT_NEAR(controller.Compute(Vec2(2.0, 0.0), 0.1).x(), 6.0, 1e-12);  // kp * 3 only
  EXPECT_EQ(controller.waypoint_index(), 0u);                             // same waypoint
  // Idle: the hold point is where the robot is at the first idle call after Resume().
  PdController idle(config);
  idle.Compute(Vec2(1.0, 1.0), 0.1);  // holds (1, 1)
  EXPECT_NEAR(idle.Compute(Vec2(3.0, 1.0), 0.1).x(), -4.0, 1e-12);
  idle.Resume();
  EXPECT_EQ(idle.Compute(Vec2(3.0, 1.0), 0.1), Vec2::Zero());  // holds (3, 1) now
  EXPECT_NEAR(idle.Compute(Vec2(3.0, 1.5), 0.1).y(), -1.0, 1e-12);
}

TEST(PdControllerTest, IdleHoldsThePositionWhereItBecameIdle) {
  PdControllerConfig config;
  ASSERT_TRUE(config.hold_position);  // the default
  PdController controller(config);
  EXPECT_EQ(controller.Compute(Vec2(1.0, 2.0), 0.1), Vec2::Zero());
  const Vec2 u = controller.Compute(Vec2(1.05, 1.98), 0.1);
  EXPECT_NEAR(u.x(), -0.05 * config.kp, 1e-12);
  EXPECT_NEAR(u.y(), 0.02 * config.kp, 1e-12);
  // Far off: clamped to max_speed_mps along e.
  const Vec2 far = controller.Compute(Vec2(11.0, 2.0), 0.1);
  EXPECT_NEAR(far.norm(), config.max_speed_mps, 1e-12);
  EXPECT_LT(far.x(), 0.0);
  // A path: driven as usual; at its end the robot holds where it stopped.
  controller.SetPath({Vec2(3.0, 2.0)});
  EXPECT_GT(controller.Compute(Vec2(1.0, 2.0), 0.1).x(), 0.0);
  EXPECT_EQ(controller.Compute(Vec2(2.99, 2.0), 0.1), Vec2::Zero());  // reached: hold here
  EXPECT_TRUE(controller.Done());
  const Vec2 back = controller.Compute(Vec2(2.99, 2.1), 0.1);
  EXPECT_NEAR(back.x(), 0.0, 1e-12);
  EXPECT_NEAR(back.y(), -0.1 * config.kp, 1e-12);
}

// Under the plant's control noise (p += (u + w) dt, w ~ N(0, 0.1^2) m/s per axis, the
// simulator's sigma_u), a robot commanded zero random-walks away (about 0.1 m after 1000 steps
// of 0.1 s: sqrt(1000) * 0.01 m = 0.32 m rms); holding keeps it within a few centimetres.
TEST(PdControllerTest, HoldingCancelsTheDriftOfControlNoise) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  PdControllerConfig hold;
  PdControllerConfig zero;
  zero.hold_position = false;
  double worst_hold = 0.0;
  double worst_zero = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    PdController holding(hold);
    PdController idle(zero);
    Vec2 p(0.0, 0.0);
    Vec2 q(0.0, 0.0);
    for (int k = 0; k < 1000; ++k) {
      const Vec2 w(noise(rng), noise(rng));
      p += (holding.Compute(p, 0.1) + w) * 0.1;
      q += (idle.Compute(q, 0.1) + w) * 0.1;
      worst_hold = std::max(worst_hold, p.norm());
      worst_zero = std::max(worst_zero, q.norm());
    }
  }
  EXPECT_LT(worst_hold, 0.12);
  EXPECT_GT(worst_zero, 0.5);
}

}  // namespace
}  // namespace entropy_explorer::control
