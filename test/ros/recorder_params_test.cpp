#include "entropy_explorer/ros/recorder_params.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

namespace entropy_explorer::ros_params {
namespace {

bool AnyContains(const ValidationErrors& errors, const std::string& text) {
  return std::any_of(errors.begin(), errors.end(),
                     [&](const std::string& e) { return e.find(text) != std::string::npos; });
}

RecorderConfig Valid() {
  RecorderConfig c;
  c.bag = "/tmp/run.bag";
  return c;
}

TEST(RecorderParamsTest, DefaultSetIsTheDocumentedRecord) {
  const std::vector<std::string> topics = DefaultRecordedTopics();
  const std::set<std::string> set(topics.begin(), topics.end());
  EXPECT_EQ(set.size(), topics.size());
  // The set: scan, observations, odom, ground truth, pose, particles, beacon map, map,
  // plan, goal, status, metrics, tf, clock.
  for (const char* t : {"scan", "beacons/observed", "odom", "ground_truth", "pose", "particles",
                        "beacons/map", "map", "plan", "exploration/goal", "exploration/status",
                        "simulator/status", "metrics", "/tf", "/tf_static", "/clock",
                        "cmd_vel_stamped"}) {
    EXPECT_EQ(set.count(t), 1u) << t;
  }
  // RViz-only topics are published only while subscribed: not recorded by default.
  EXPECT_EQ(set.count("exploration/entropy"), 0u);
  EXPECT_EQ(set.count("octomap/occupied_cells"), 0u);
}

TEST(RecorderParamsTest, DefaultConfigWithABagIsValid) {
  EXPECT_TRUE(Valid().Validate().empty());
  EXPECT_EQ(Valid().compression, "lz4");
  EXPECT_EQ(Valid().queue_size, 0);  // unbounded: nothing dropped
}

TEST(RecorderParamsTest, MissingBagIsAnError) {
  RecorderConfig c;
  EXPECT_TRUE(AnyContains(c.Validate(), "bag is required"));
}

TEST(RecorderParamsTest, UnknownTopicNamesTheRecordableOnes) {
  RecorderConfig c = Valid();
  c.topics = {"scan", "no/such/topic"};
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(AnyContains(e, "'no/such/topic' is not recordable"));
  EXPECT_TRUE(AnyContains(e, "ground_truth"));
}

TEST(RecorderParamsTest, LeadingSlashNamesTheSameTopic) {
  RecorderConfig c = Valid();
  c.topics = {"/scan", "tf"};
  EXPECT_TRUE(c.Validate().empty());
  c.topics = {"/scan", "scan"};
  EXPECT_TRUE(AnyContains(c.Validate(), "'scan' is listed twice"));
}

TEST(RecorderParamsTest, EveryBadFieldIsReported) {
  RecorderConfig c;
  c.topics.clear();
  c.compression = "zip";
  c.chunk_size_kb = 0;
  c.queue_size = -1;
  const ValidationErrors e = c.Validate();
  EXPECT_EQ(e.size(), 5u);
  EXPECT_TRUE(AnyContains(e, "bag is required"));
  EXPECT_TRUE(AnyContains(e, "at least one topic"));
  EXPECT_TRUE(AnyContains(e, "'zip'"));
  EXPECT_TRUE(AnyContains(e, "chunk_size_kb must be >= 1, got 0"));
  EXPECT_TRUE(AnyContains(e, "queue_size must be >= 0 (0 = unbounded), got -1"));
}

}  // namespace
}  // namespace entropy_explorer::ros_params
