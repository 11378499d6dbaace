#include "entropy_explorer/core/sim/step_listeners.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace entropy_explorer::sim {
namespace {

StepListenerConfig Config(int max_lag, double timeout_s) {
  StepListenerConfig c;
  c.max_lag_steps = max_lag;
  c.timeout_s = timeout_s;
  return c;
}

TEST(StepListeners, NoListenerHoldsNothing) {
  StepListeners l(Config(3, 1.0));
  EXPECT_FALSE(l.Holds(1000, 0.0, nullptr));
  EXPECT_EQ(l.size(), 0u);
}

TEST(StepListeners, HoldsTheStepThatWouldPutAListenerMoreThanMaxLagBehind) {
  StepListeners l(Config(3, 1.0));
  l.OnAck("checker", -1);  // joining: has nothing yet
  EXPECT_EQ(l.size(), 1u);
  EXPECT_FALSE(l.Holds(0, 0.0, nullptr));
  EXPECT_FALSE(l.Holds(2, 0.0, nullptr));
  EXPECT_TRUE(l.Holds(3, 0.0, nullptr)) << "step 3 would be 4 ahead of 'none yet' (-1)";
  l.OnAck("checker", 0);
  EXPECT_FALSE(l.Holds(3, 0.1, nullptr));
  EXPECT_TRUE(l.Holds(4, 0.1, nullptr));
}

TEST(StepListeners, TheSlowestListenerHolds) {
  StepListeners l(Config(2, 1.0));
  l.OnAck("a", 10);
  l.OnAck("b", 5);
  EXPECT_TRUE(l.Holds(8, 0.0, nullptr));
  l.OnAck("b", 6);
  EXPECT_FALSE(l.Holds(8, 0.0, nullptr));
  EXPECT_TRUE(l.Holds(9, 0.0, nullptr));
}

TEST(StepListeners, AListenerThatStopsAckingIsDroppedAfterTheTimeout) {
  StepListeners l(Config(2, 1.0));
  l.OnAck("gone", 4);
  l.OnAck("alive", 4);
  std::vector<std::string> dropped;
  EXPECT_TRUE(l.Holds(7, 10.0, &dropped));
  l.OnAck("alive", 6);
  EXPECT_TRUE(l.Holds(7, 10.9, &dropped)) << "held 0.9 s of the 1 s timeout";
  EXPECT_TRUE(dropped.empty());
  EXPECT_FALSE(l.Holds(7, 11.1, &dropped));
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0], "gone");
  EXPECT_EQ(l.size(), 1u);
  EXPECT_EQ(l.dropped_total(), 1u);
  l.OnAck("gone", 9);  // it comes back
  EXPECT_EQ(l.size(), 2u);
  EXPECT_FALSE(l.Holds(8, 12.0, &dropped));
}

TEST(StepListeners, ProgressRestartsTheTimeoutOfASlowListener) {
  StepListeners l(Config(2, 1.0));
  l.OnAck("slow", 0);
  std::vector<std::string> dropped;
  EXPECT_TRUE(l.Holds(3, 0.0, &dropped));
  l.OnAck("slow", 0);  // the same step again is no progress
  EXPECT_TRUE(l.Holds(3, 0.8, &dropped));
  l.OnAck("slow", 1);
  EXPECT_FALSE(l.Holds(3, 0.9, &dropped));
  EXPECT_TRUE(l.Holds(4, 1.5, &dropped)) << "its clock starts again at 1.5 s";
  EXPECT_TRUE(l.Holds(4, 2.4, &dropped));
  EXPECT_TRUE(dropped.empty());
  EXPECT_FALSE(l.Holds(4, 2.6, &dropped));
  EXPECT_EQ(dropped.size(), 1u);
}

TEST(StepListeners, RestartForgetsTheAcksButKeepsTheListeners) {
  StepListeners l(Config(2, 1.0));
  l.OnAck("checker", 500);
  l.Restart();
  EXPECT_EQ(l.size(), 1u);
  EXPECT_FALSE(l.Holds(1, 0.0, nullptr));
  EXPECT_TRUE(l.Holds(2, 0.0, nullptr)) << "after a reset the listener has no step yet";
}

TEST(StepListenerConfig, RejectsANonPositiveLagOrTimeout) {
  EXPECT_TRUE(Config(1, 0.5).Validate().empty());
  const ValidationErrors lag = Config(0, 1.0).Validate();
  ASSERT_EQ(lag.size(), 1u);
  EXPECT_NE(lag[0].find("max_lag_steps"), std::string::npos) << lag[0];
  const ValidationErrors timeout = Config(5, std::nan("")).Validate();
  ASSERT_EQ(timeout.size(), 1u);
  EXPECT_NE(timeout[0].find("timeout_s"), std::string::npos) << timeout[0];
  EXPECT_EQ(Config(5, 0.0).Validate().size(), 1u);
}

TEST(StepListeners, AtTheEndOnlyAListenerStillAtWorkIsWaitedFor) {
  StepListeners l(Config(20, 5.0));
  EXPECT_FALSE(l.Catching(100, 0.0, 1.0)) << "no listener";
  l.OnAck("metrics", 95, 10.0);
  l.OnAck("done_checker", 40, 2.0);  // acked nothing since 2 s
  EXPECT_TRUE(l.Catching(99, 10.5, 1.0)) << "metrics acked 0.5 s ago and is at 95 of 99";
  l.OnAck("metrics", 99, 10.6);
  EXPECT_FALSE(l.Catching(99, 10.7, 1.0)) << "metrics is there; the checker stopped long ago";
  l.OnAck("metrics", 97, 10.8);  // a reset's re-join counts as at work again
  EXPECT_TRUE(l.Catching(99, 11.0, 1.0));
  EXPECT_FALSE(l.Catching(99, 12.0, 1.0)) << "quiet for more than 1 s: it holds nothing";
}

}  // namespace
}  // namespace entropy_explorer::sim
