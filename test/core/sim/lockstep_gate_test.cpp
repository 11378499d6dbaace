#include "entropy_explorer/core/sim/lockstep_gate.h"

#include <gtest/gtest.h>

namespace entropy_explorer::sim {
namespace {

LockstepConfig Config(bool lockstep, double rtf) {
  LockstepConfig c;
  c.lockstep = lockstep;
  c.dt_s = 0.1;
  c.real_time_factor = rtf;
  c.watchdog_timeout_s = 0.5;
  c.watchdog_max_resends = 2;
  return c;
}

TEST(LockstepGate, WaitsForTheAnswerOfTheCurrentStep) {
  LockstepGate gate(Config(true, 0.0));
  gate.OnPublished(0, 10.0);
  double wait = 0.0;
  EXPECT_EQ(gate.Poll(10.1, &wait), GateAction::kWait);
  EXPECT_NEAR(wait, 0.4, 1e-12);
  EXPECT_FALSE(gate.OnCommand(1)) << "an answer for another step must be ignored";
  EXPECT_EQ(gate.Poll(10.1, &wait), GateAction::kWait);
  EXPECT_TRUE(gate.OnCommand(0));
  EXPECT_FALSE(gate.OnCommand(0)) << "a duplicate answer must be ignored";
  EXPECT_EQ(gate.Poll(10.1, &wait), GateAction::kAdvance);
}

TEST(LockstepGate, WatchdogResendsThenAdvancesWithoutCommand) {
  LockstepGate gate(Config(true, 0.0));
  gate.OnPublished(3, 0.0);
  double wait = 0.0;
  EXPECT_EQ(gate.Poll(0.6, &wait), GateAction::kResend);
  gate.OnPublished(3, 0.6);
  EXPECT_EQ(gate.resends_of_step(), 1);
  EXPECT_EQ(gate.Poll(0.7, &wait), GateAction::kWait);
  EXPECT_EQ(gate.Poll(1.2, &wait), GateAction::kResend);
  gate.OnPublished(3, 1.2);
  EXPECT_EQ(gate.Poll(1.8, &wait), GateAction::kAdvanceWithoutCommand);
  gate.OnPublished(4, 1.8);
  EXPECT_EQ(gate.resends_of_step(), 0) << "a new step starts with a fresh watchdog";
}

TEST(LockstepGate, PacingHoldsTheAnsweredStepUntilItsWallDeadline) {
  LockstepGate gate(Config(true, 2.0));  // 0.1 s sim per step at 2x -> 0.05 s wall per step
  gate.OnPublished(0, 100.0);
  ASSERT_TRUE(gate.OnCommand(0));
  double wait = 0.0;
  EXPECT_EQ(gate.Poll(100.01, &wait), GateAction::kWait);
  EXPECT_NEAR(wait, 0.04, 1e-9);
  EXPECT_EQ(gate.Poll(100.05, &wait), GateAction::kAdvance);
  gate.OnPublished(1, 100.05);
  ASSERT_TRUE(gate.OnCommand(1));
  EXPECT_EQ(gate.Poll(100.07, &wait), GateAction::kWait);
  EXPECT_NEAR(wait, 0.03, 1e-9) << "deadlines are on a fixed schedule, not relative to the last step";
}

TEST(LockstepGate, FreeRunningAdvancesOnTheDeadlineAlone) {
  LockstepGate gate(Config(false, 1.0));
  gate.OnPublished(0, 0.0);
  double wait = 0.0;
  EXPECT_EQ(gate.Poll(0.05, &wait), GateAction::kWait);
  EXPECT_EQ(gate.Poll(0.1, &wait), GateAction::kAdvance);
}

TEST(LockstepConfig, RejectsBadValuesWithNamedFields) {
  LockstepConfig c;
  c.dt_s = 0.0;
  c.real_time_factor = -1.0;
  c.watchdog_timeout_s = 0.0;
  c.watchdog_max_resends = -1;
  const auto errors = c.Validate();
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_NE(errors[0].find("dt_s"), std::string::npos);
  EXPECT_NE(errors[1].find("real_time_factor"), std::string::npos);
  EXPECT_NE(errors[2].find("watchdog_timeout_s"), std::string::npos);
  EXPECT_NE(errors[3].find("watchdog_max_resends"), std::string::npos);
  LockstepConfig unpaced_free;
  unpaced_free.lockstep = false;
  EXPECT_EQ(unpaced_free.Validate().size(), 1u);
  EXPECT_TRUE(LockstepConfig{}.Validate().empty());
}

}  // namespace
}  // namespace entropy_explorer::sim
