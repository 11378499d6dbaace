#include "entropy_explorer/ros/remote_links.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace entropy_explorer::ros_sim {
namespace {

using XmlRpc::XmlRpcValue;

// [topic, [[connection, bytes, messages, drops, connected]]]
XmlRpcValue Subscribed(const std::string& topic, int messages, int drops) {
  XmlRpcValue entry;
  entry[0] = topic;
  entry[1][0][0] = 7;
  entry[1][0][1] = 1000;
  entry[1][0][2] = messages;
  entry[1][0][3] = drops;
  entry[1][0][4] = true;
  return entry;
}

XmlRpcValue Stats(const std::vector<XmlRpcValue>& subscribed) {
  XmlRpcValue stats;
  stats[0].setSize(0);
  stats[1].setSize(0);
  for (std::size_t i = 0; i < subscribed.size(); ++i) stats[1][static_cast<int>(i)] = subscribed[i];
  stats[2].setSize(0);
  return stats;
}

TEST(ParseBusStats, ReadsRoscppsAnswer) {
  // roscpp answers the three lists without the [code, message, ...] wrapper.
  XmlRpcValue answer = Stats({Subscribed("/scan", 120, 3), Subscribed("/odom", 118, 0)});
  std::vector<sim::RemoteLinkCount> received;
  std::string error;
  ASSERT_TRUE(ParseBusStats("/record", answer, &received, &error)) << error;
  ASSERT_EQ(received.size(), 2u);
  EXPECT_EQ(received[0].node, "/record");
  EXPECT_EQ(received[0].topic, "/scan");
  EXPECT_EQ(received[0].messages, 120);
  EXPECT_EQ(received[0].dropped, 3);
  EXPECT_EQ(received[1].topic, "/odom");
  EXPECT_EQ(received[1].messages, 118);
}

TEST(ParseBusStats, ReadsRospysAnswerWithUnknownDropsAsNone) {
  XmlRpcValue answer;
  answer[0] = 1;
  answer[1] = std::string("");
  answer[2] = Stats({Subscribed("/pose", 40, -1)});
  std::vector<sim::RemoteLinkCount> received;
  std::string error;
  ASSERT_TRUE(ParseBusStats("/echo", answer, &received, &error)) << error;
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].messages, 40);
  EXPECT_EQ(received[0].dropped, 0);
}

TEST(ParseBusStats, RefusesEveryOtherShapeNamingTheNode) {
  std::vector<sim::RemoteLinkCount> received;
  std::string error;
  XmlRpcValue not_array = std::string("hello");
  EXPECT_FALSE(ParseBusStats("/odd", not_array, &received, &error));
  EXPECT_NE(error.find("getBusStats of /odd is not [publish, subscribe, ...]"), std::string::npos)
      << error;

  XmlRpcValue failed;
  failed[0] = -1;
  failed[1] = std::string("no");
  failed[2] = Stats({});
  EXPECT_FALSE(ParseBusStats("/odd", failed, &received, &error));
  EXPECT_NE(error.find("answered code -1"), std::string::npos) << error;

  XmlRpcValue bad_entry = Stats({});
  bad_entry[1][0] = 5;
  EXPECT_FALSE(ParseBusStats("/odd", bad_entry, &received, &error));
  EXPECT_NE(error.find("subscribe entry 0 is not [topic, connections]"), std::string::npos)
      << error;

  XmlRpcValue two_fields;
  two_fields[0] = 7;
  two_fields[1] = 1000;
  XmlRpcValue entry;
  entry[0] = std::string("/scan");
  entry[1][0] = two_fields;
  XmlRpcValue short_connection = Stats({entry});
  EXPECT_FALSE(ParseBusStats("/odd", short_connection, &received, &error));
  EXPECT_NE(error.find("a connection of /scan is not"), std::string::npos) << error;
}

}  // namespace
}  // namespace entropy_explorer::ros_sim
