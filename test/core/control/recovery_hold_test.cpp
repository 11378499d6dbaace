#include "entropy_explorer/core/control/recovery_hold.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace entropy_explorer::control {
namespace {

constexpr double kDt = 0.25;  // exact in binary: sums of it are exact

RecoveryHoldConfig Enabled(double max_hold_s) {
  RecoveryHoldConfig config;
  config.enabled = true;
  config.max_hold_s = max_hold_s;
  return config;
}

TEST(RecoveryHoldTest, DefaultIsValidAndOff) {
  const RecoveryHoldConfig config;
  EXPECT_TRUE(config.Validate().empty());
  EXPECT_FALSE(config.enabled);
  RecoveryHold hold(config);
  EXPECT_FALSE(hold.Step(true, false, kDt));
  EXPECT_EQ(hold.held_steps(), 0u);
}

TEST(RecoveryHoldTest, BadBudgetIsNamedAndRefused) {
  for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    const ValidationErrors errors = Enabled(bad).Validate();
    ASSERT_EQ(errors.size(), 1u) << bad;
    EXPECT_EQ(errors[0].rfind("recovery_hold/max_hold_s = ", 0), 0u) << errors[0];
    EXPECT_THROW(RecoveryHold{Enabled(bad)}, std::invalid_argument);
  }
}

TEST(RecoveryHoldTest, HoldsOnlyWhileRecoveringWithinTheBudgetOfOneLossOfTrack) {
  RecoveryHold hold(Enabled(2.5));  // 10 steps
  EXPECT_FALSE(hold.Step(false, true, kDt));   // tracking
  EXPECT_FALSE(hold.Step(false, false, kDt));  // uncertain: no hold, no episode
  EXPECT_EQ(hold.episodes(), 0u);
  int held = 0;
  for (int i = 0; i < 15; ++i) held += hold.Step(true, false, kDt) ? 1 : 0;
  EXPECT_EQ(held, 10);  // the budget, then it drives again
  EXPECT_FALSE(hold.holding());
  EXPECT_EQ(hold.episodes(), 1u);
  // Uncertain and recovering again within the same loss of track: no new budget.
  EXPECT_FALSE(hold.Step(false, false, kDt));
  EXPECT_FALSE(hold.Step(true, false, kDt));
  EXPECT_EQ(hold.episodes(), 1u);
  // Tracking ends it; the next loss of track gets a fresh budget.
  EXPECT_FALSE(hold.Step(false, true, kDt));
  EXPECT_TRUE(hold.Step(true, false, kDt));
  EXPECT_TRUE(hold.holding());
  EXPECT_EQ(hold.episodes(), 2u);
  EXPECT_EQ(hold.held_steps(), 11u);
  EXPECT_NEAR(hold.episode_held_s(), kDt, 1e-12);
}

TEST(RecoveryHoldTest, ZeroBudgetHoldsUntilTracking) {
  RecoveryHold hold(Enabled(0.0));
  for (int i = 0; i < 1000; ++i) ASSERT_TRUE(hold.Step(true, false, kDt)) << i;
  EXPECT_FALSE(hold.Step(false, false, kDt));  // uncertain: drives, episode goes on
  EXPECT_TRUE(hold.Step(true, false, kDt));
  EXPECT_FALSE(hold.Step(false, true, kDt));
  EXPECT_EQ(hold.episodes(), 1u);
}

TEST(RecoveryHoldTest, BadStepLengthsDoNotSpendTheBudget) {
  RecoveryHold hold(Enabled(0.5));
  EXPECT_TRUE(hold.Step(true, false, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(hold.Step(true, false, -1.0));
  EXPECT_EQ(hold.episode_held_s(), 0.0);
  EXPECT_TRUE(hold.Step(true, false, kDt));
  EXPECT_TRUE(hold.Step(true, false, kDt));
  EXPECT_FALSE(hold.Step(true, false, kDt));
}

}  // namespace
}  // namespace entropy_explorer::control
