#include "entropy_explorer/ros/step_ring.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace entropy_explorer::ros_ring {
namespace {

// A ring nodelet in miniature: answers each new step with two messages ("<name>@<t>") and
// keeps them; `sent` is everything that went out, in order.
struct Stage {
  StepRing ring;
  std::vector<std::string> sent;
  int computed = 0, after_resend = 0, dropped = 0;

  void OnStep(double t) {
    const ros::Time stamp(t);
    if (!ring.Admit(stamp, [&] { ++after_resend; }, [&] { ++dropped; })) return;
    ring.Answer(stamp);
    ++computed;
    for (const char* name : {"map", "pose"}) {
      const std::string msg = std::string(name) + "@" + std::to_string(computed);
      ring.Keep(stamp, [this, msg] { sent.push_back(msg); });
    }
  }
};

TEST(StepRingTest, AReSentStepGetsTheSameMessagesInTheSameOrderWithoutComputing) {
  Stage s;
  s.OnStep(0.1);
  s.OnStep(0.1);  // the watchdog re-sends step 0.1
  EXPECT_EQ(s.computed, 1);
  EXPECT_EQ(s.after_resend, 1);
  EXPECT_EQ(s.sent, (std::vector<std::string>{"map@1", "pose@1", "map@1", "pose@1"}));
  EXPECT_EQ(s.ring.stamps().resent(), 1u);
  EXPECT_EQ(s.ring.kept(), 2u);
}

TEST(StepRingTest, ANewStepReplacesTheKeptAnswerAndAnOldOneIsDropped) {
  Stage s;
  s.OnStep(0.1);
  s.OnStep(0.2);
  EXPECT_EQ(s.ring.kept(), 2u);  // the second step's two, not four
  s.OnStep(0.1);                 // older than the last answered step
  EXPECT_EQ(s.dropped, 1);
  EXPECT_EQ(s.ring.stamps().old(), 1u);
  s.sent.clear();
  s.OnStep(0.2);
  EXPECT_EQ(s.sent, (std::vector<std::string>{"map@2", "pose@2"}));
  EXPECT_EQ(s.computed, 2);
  EXPECT_EQ(s.ring.last(), ros::Time(0.2));
}

TEST(StepRingTest, MessagesSentBeforeTheStepIsAnsweredBelongToThatStep) {
  // The mapping stage publishes its step first and records the stamp after.
  StepRing ring;
  std::vector<int> sent;
  ring.Keep(ros::Time(1.0), [&] { sent.push_back(1); });
  ring.Answer(ros::Time(1.0));
  EXPECT_FALSE(ring.Admit(ros::Time(1.0)));
  EXPECT_EQ(sent, (std::vector<int>{1, 1}));
  EXPECT_EQ(ring.Classify(ros::Time(1.1)), StepArrival::kNew);
}

TEST(StepRingTest, BeforeAnyAnswerNothingIsReSent) {
  StepRing ring;
  ring.Republish();  // nothing kept: no-op
  EXPECT_EQ(ring.kept(), 0u);
  EXPECT_TRUE(ring.Admit(ros::Time(0.5)));
}

}  // namespace
}  // namespace entropy_explorer::ros_ring
