#include "entropy_explorer/core/sim/remote_subscribers.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace entropy_explorer::sim {
namespace {

RemoteSubscriberConfig Config(int max_lag, double timeout_s) {
  RemoteSubscriberConfig c;
  c.max_lag_messages = max_lag;
  c.timeout_s = timeout_s;
  return c;
}

RemoteLinkCount Count(const std::string& node, const std::string& topic, std::int64_t messages,
                      std::int64_t dropped = 0) {
  return {node, topic, messages, dropped};
}

TEST(RemoteSubscriberConfig, RejectsANonPositiveLagOrTimeout) {
  EXPECT_TRUE(Config(10, 5.0).Validate().empty());
  const ValidationErrors lag = Config(0, 5.0).Validate();
  ASSERT_EQ(lag.size(), 1u);
  EXPECT_NE(lag[0].find("remote_subscribers/max_lag_messages must be >= 1, got 0"),
            std::string::npos);
  const ValidationErrors timeout = Config(10, 0.0).Validate();
  ASSERT_EQ(timeout.size(), 1u);
  EXPECT_NE(timeout[0].find("remote_subscribers/timeout_s must be > 0"), std::string::npos);
  EXPECT_EQ(Config(10, std::nan("")).Validate().size(), 1u);
}

TEST(RemoteSubscribers, NoSubscriberHoldsNothingAndNeedsNoQuestion) {
  RemoteSubscribers r(Config(3, 1.0));
  r.OnSent({});
  EXPECT_TRUE(r.NodesToAsk(0.0).empty());
  EXPECT_FALSE(r.Holds(0.0, nullptr));
  EXPECT_EQ(r.size(), 0u);
}

TEST(RemoteSubscribers, AsksOnlyOnceTheKnownLagExceedsTheLimit) {
  RemoteSubscribers r(Config(3, 1.0));
  r.OnSent({Count("/record", "/scan", 3)});
  EXPECT_TRUE(r.NodesToAsk(0.0).empty()) << "3 unread messages are within the limit";
  EXPECT_FALSE(r.Holds(0.0, nullptr));
  r.OnSent({Count("/record", "/scan", 4)});
  EXPECT_EQ(r.NodesToAsk(0.0), std::vector<std::string>{"/record"});
  EXPECT_TRUE(r.Holds(0.0, nullptr));
  r.OnReceived("/record", {Count("/record", "/scan", 2)});
  EXPECT_FALSE(r.Holds(0.0, nullptr)) << "it has read 2 of 4";
  EXPECT_EQ(r.max_lag(), 2);
  // It is not asked again while what it is known to have read keeps it within the limit.
  r.OnSent({Count("/record", "/scan", 5)});
  EXPECT_TRUE(r.NodesToAsk(0.0).empty());
}

TEST(RemoteSubscribers, TheSlowestLinkOfTheSlowestNodeHolds) {
  RemoteSubscribers r(Config(2, 1.0));
  r.OnSent({Count("/a", "/scan", 10), Count("/a", "/odom", 10), Count("/b", "/scan", 10)});
  r.OnReceived("/a", {Count("/a", "/scan", 10), Count("/a", "/odom", 7)});
  r.OnReceived("/b", {Count("/b", "/scan", 10)});
  EXPECT_TRUE(r.Holds(0.0, nullptr)) << "/a has read only 7 of 10 on /odom";
  r.OnReceived("/a", {Count("/a", "/scan", 10), Count("/a", "/odom", 8)});
  EXPECT_FALSE(r.Holds(0.0, nullptr));
}

TEST(RemoteSubscribers, ATopicTheNodeNoLongerReportsCountsAsRead) {
  RemoteSubscribers r(Config(2, 1.0));
  r.OnSent({Count("/echo", "/pose", 50)});
  r.OnReceived("/echo", {});
  EXPECT_FALSE(r.Holds(0.0, nullptr));
}

TEST(RemoteSubscribers, ReportsEveryNewlyDroppedMessageOnce) {
  RemoteSubscribers r(Config(2, 1.0));
  r.OnSent({Count("/record", "/scan", 200)});
  std::vector<RemoteLinkCount> dropped = r.OnReceived("/record", {Count("/record", "/scan", 200, 7)});
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].topic, "/scan");
  EXPECT_EQ(dropped[0].dropped, 7);
  EXPECT_TRUE(r.OnReceived("/record", {Count("/record", "/scan", 200, 7)}).empty());
  dropped = r.OnReceived("/record", {Count("/record", "/scan", 200, 9)});
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].dropped, 2);
  EXPECT_EQ(r.messages_dropped(), 9);
}

TEST(RemoteSubscribers, ANodeThatHoldsPastTheTimeoutIsIgnoredUntilItCatchesUp) {
  RemoteSubscribers r(Config(2, 1.0));
  r.OnSent({Count("/stuck", "/scan", 10), Count("/alive", "/scan", 10)});
  r.OnReceived("/stuck", {Count("/stuck", "/scan", 0)});
  r.OnReceived("/alive", {Count("/alive", "/scan", 10)});
  EXPECT_TRUE(r.Holds(0.0, nullptr));
  EXPECT_TRUE(r.Holds(1.0, nullptr));
  std::vector<std::string> ignored;
  EXPECT_FALSE(r.Holds(1.5, &ignored));
  EXPECT_EQ(ignored, std::vector<std::string>{"/stuck"});
  EXPECT_EQ(r.max_lag(), 0) << "an ignored node's lag does not count";
  // Asked again only once per timeout; it rejoins when seen caught up.
  r.OnSent({Count("/stuck", "/scan", 11), Count("/alive", "/scan", 11)});
  EXPECT_TRUE(r.NodesToAsk(1.6).empty()) << "asked at most once per timeout_s";
  EXPECT_EQ(r.NodesToAsk(2.8), std::vector<std::string>{"/stuck"});
  r.OnReceived("/stuck", {Count("/stuck", "/scan", 11)});
  r.OnSent({Count("/stuck", "/scan", 20), Count("/alive", "/scan", 11)});
  EXPECT_TRUE(r.Holds(3.0, nullptr)) << "caught up, it is waited for again";
}

TEST(RemoteSubscribers, ANodeThatDoesNotAnswerHoldsNothing) {
  RemoteSubscribers r(Config(2, 1.0));
  r.OnSent({Count("/gone", "/scan", 10)});
  EXPECT_EQ(r.NodesToAsk(0.0), std::vector<std::string>{"/gone"});
  r.OnNoAnswer("/gone", 0.0);
  EXPECT_FALSE(r.Holds(0.0, nullptr));
  EXPECT_TRUE(r.NodesToAsk(0.5).empty());
  EXPECT_EQ(r.NodesToAsk(1.5), std::vector<std::string>{"/gone"});
}

TEST(RemoteSubscribers, ANodeWithNoLinkLeftIsForgottenAndALinkThatCameBackStartsAgain) {
  RemoteSubscribers r(Config(2, 1.0));
  r.OnSent({Count("/a", "/scan", 10), Count("/b", "/scan", 10)});
  r.OnSent({Count("/a", "/scan", 11)});
  EXPECT_EQ(r.size(), 1u);
  r.OnReceived("/a", {Count("/a", "/scan", 11)});
  r.OnSent({Count("/a", "/scan", 1)});  // re-subscribed: a new link counts from 0
  EXPECT_FALSE(r.Holds(0.0, nullptr));
  EXPECT_EQ(r.max_lag(), 1);
}

TEST(RemoteSubscribers, NotPacedNothingIsAskedOrHeld) {
  RemoteSubscriberConfig c = Config(2, 1.0);
  c.pace = false;
  RemoteSubscribers r(c);
  r.OnSent({Count("/record", "/scan", 100)});
  EXPECT_TRUE(r.NodesToAsk(0.0).empty());
  EXPECT_FALSE(r.Holds(0.0, nullptr));
}

}  // namespace
}  // namespace entropy_explorer::sim
