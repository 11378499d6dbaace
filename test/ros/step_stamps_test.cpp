#include "entropy_explorer/ros/step_stamps.h"

#include <gtest/gtest.h>

namespace entropy_explorer::ros_ring {
namespace {

TEST(StepStampsTest, TheFirstStepIsNewAndGetsTheFirstDt) {
  StepStamps s;
  EXPECT_FALSE(s.has_last());
  EXPECT_EQ(s.Arrive(ros::Time(0.1)), StepArrival::kNew);
  EXPECT_FALSE(s.has_last());  // arriving records nothing
  EXPECT_DOUBLE_EQ(s.Answer(ros::Time(0.1), 0.25), 0.25);
  EXPECT_TRUE(s.has_last());
  EXPECT_EQ(s.last(), ros::Time(0.1));
}

TEST(StepStampsTest, ResentAndOldStepsAreToldApartAndCounted) {
  StepStamps s;
  s.Answer(ros::Time(1.0));
  EXPECT_EQ(s.Arrive(ros::Time(1.0)), StepArrival::kResent);
  EXPECT_EQ(s.Arrive(ros::Time(1.0)), StepArrival::kResent);
  EXPECT_EQ(s.Arrive(ros::Time(0.9)), StepArrival::kOld);
  EXPECT_EQ(s.Arrive(ros::Time(1.1)), StepArrival::kNew);
  EXPECT_EQ(s.resent(), 2u);
  EXPECT_EQ(s.old(), 1u);
  // Classify looks without counting.
  EXPECT_EQ(s.Classify(ros::Time(1.0)), StepArrival::kResent);
  EXPECT_EQ(s.Classify(ros::Time(0.5)), StepArrival::kOld);
  EXPECT_EQ(s.resent(), 2u);
  EXPECT_EQ(s.old(), 1u);
}

TEST(StepStampsTest, AnswerReturnsTheTimeSinceThePreviousAnsweredStep) {
  StepStamps s;
  s.Answer(ros::Time(2.0));
  EXPECT_NEAR(s.Answer(ros::Time(2.1)), 0.1, 1e-9);
  // A step that arrived but was never answered does not count as the previous one.
  EXPECT_EQ(s.Arrive(ros::Time(2.2)), StepArrival::kNew);
  EXPECT_NEAR(s.Answer(ros::Time(2.3)), 0.2, 1e-9);
  EXPECT_EQ(s.Arrive(ros::Time(2.2)), StepArrival::kOld);
}

TEST(StepStampsTest, AdmitGivesEachArrivalItsAnswer) {
  StepStamps s;
  int resent = 0, dropped = 0;
  const auto resend = [&resent] { ++resent; };
  const auto drop = [&dropped] { ++dropped; };
  EXPECT_TRUE(s.Admit(ros::Time(1.0), resend, drop));
  EXPECT_TRUE(s.Admit(ros::Time(1.0), resend, drop));  // not answered yet: still new
  s.Answer(ros::Time(1.0));
  EXPECT_FALSE(s.Admit(ros::Time(1.0), resend, drop));
  EXPECT_FALSE(s.Admit(ros::Time(0.5), resend, drop));
  EXPECT_FALSE(s.Admit(ros::Time(0.5), resend, [] {}));  // no drop action: only counted
  EXPECT_EQ(resent, 1);
  EXPECT_EQ(dropped, 1);
  EXPECT_EQ(s.resent(), 1u);
  EXPECT_EQ(s.old(), 2u);
  EXPECT_TRUE(s.Admit(ros::Time(1.5), resend, drop));
}

}  // namespace
}  // namespace entropy_explorer::ros_ring
