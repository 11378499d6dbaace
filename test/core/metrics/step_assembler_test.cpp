#include "entropy_explorer/core/metrics/step_assembler.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace entropy_explorer::metrics {
namespace {

StepRecord Truth(double x) {
  StepRecord r;
  r.true_position = Vec2(x, 0.0);
  return r;
}

TEST(StepAssembler, CompletesAStepWhenTheNextOneBegins) {
  StepAssembler a(0.1);
  EXPECT_FALSE(a.AddMeasurement(0, Truth(1.0)));
  StepRecord odom;
  odom.odom_position = Vec2(1.5, 0.0);
  EXPECT_FALSE(a.AddMeasurement(0, odom));
  StepRecord entropy;
  entropy.normalized_entropy = 0.9;
  EXPECT_FALSE(a.AddState(0, entropy));
  const auto done = a.AddMeasurement(1, Truth(2.0));
  ASSERT_TRUE(done);
  EXPECT_EQ(done->step, 0);
  EXPECT_EQ(*done->true_position, Vec2(1.0, 0.0));
  EXPECT_EQ(*done->odom_position, Vec2(1.5, 0.0));
  EXPECT_DOUBLE_EQ(*done->normalized_entropy, 0.9);
  EXPECT_EQ(a.open_step(), 1);
  const auto last = a.Flush();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->step, 1);
  EXPECT_DOUBLE_EQ(last->time_s, 0.1);
  EXPECT_FALSE(last->odom_position);
  EXPECT_FALSE(a.Flush());
  EXPECT_EQ(a.open_step(), -1);
}

TEST(StepAssembler, ResentStepMergesAndOldMeasurementsAreDropped) {
  StepAssembler a(0.1);
  a.AddMeasurement(5, Truth(1.0));
  a.AddMeasurement(5, Truth(1.0));  // the watchdog re-sent step 5
  EXPECT_FALSE(a.AddMeasurement(4, Truth(9.0)));
  EXPECT_FALSE(a.AddMeasurement(-2, Truth(9.0)));  // not on the step grid
  EXPECT_EQ(a.dropped(), 2);
  const auto done = a.Flush();
  EXPECT_EQ(*done->true_position, Vec2(1.0, 0.0));
  EXPECT_DOUBLE_EQ(done->time_s, 0.5);
}

TEST(StepAssembler, LateOrUnstampedStateIsNeverLost) {
  StepAssembler a(0.1);
  StepRecord plan;
  plan.plan = std::vector<Vec2>{Vec2(0.0, 0.0), Vec2(1.0, 0.0)};
  EXPECT_FALSE(a.AddState(-1, plan));  // latched before the first step: waits for it
  a.AddMeasurement(3, Truth(0.0));
  StepRecord coverage;
  coverage.coverage = 0.4;
  EXPECT_FALSE(a.AddState(1, coverage));  // a map from an older step applies now
  const auto done = a.AddMeasurement(4, Truth(0.0));
  ASSERT_TRUE(done);
  EXPECT_EQ(done->step, 3);
  ASSERT_TRUE(done->plan);
  EXPECT_EQ(done->plan->size(), 2u);
  EXPECT_DOUBLE_EQ(*done->coverage, 0.4);
  EXPECT_EQ(a.dropped(), 0);
  EXPECT_FALSE(a.Flush()->plan);  // consumed once
}

TEST(StepAssembler, StateOfANewerStepOpensIt) {
  StepAssembler a(0.1);
  a.AddMeasurement(0, Truth(0.0));
  StepRecord entropy;
  entropy.normalized_entropy = 0.7;
  const auto done = a.AddState(1, entropy);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->step, 0);
  EXPECT_EQ(a.open_step(), 1);
}

TEST(StepAssembler, TimeIsComputedInIntegerNanoseconds) {
  StepAssembler a(0.1);
  a.AddMeasurement(38, Truth(0.0));
  EXPECT_EQ(a.Flush()->time_s, 3.8);  // 38 * 0.1 would be 3.8000000000000003
}

TEST(StepAssembler, RejectsBadDt) {
  EXPECT_THROW(StepAssembler(0.0), std::invalid_argument);
  EXPECT_THROW(StepAssembler(std::nan("")), std::invalid_argument);
  EXPECT_THROW(StepAssembler(-0.1), std::invalid_argument);
  EXPECT_THROW(StepAssembler(1e-12), std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::metrics
