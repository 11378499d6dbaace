// The offline bag tools' shared command line (map_from_bag, slam_from_bag).
#include "entropy_explorer/ros/bag_input.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace entropy_explorer {
namespace {

struct Parsed {
  int status = -3;
  std::string bag, out, topic;
  double resolution = -1.0;
};

Parsed Parse(std::vector<std::string> args) {
  Parsed p;
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ros_mapping::BagToolArgs spec{{{"--out", &p.out}, {"--scan-topic", &p.topic}},
                                {{"--resolution", &p.resolution}}};
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  p.status = ros_mapping::ParseBagToolArgs(static_cast<int>(argv.size()), argv.data(), "tool",
                                           "usage\n", spec, &p.bag);
  testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  return p;
}

TEST(BagToolArgs, ParsesOptionsAndTheBag) {
  const Parsed p = Parse({"x.bag", "--out", "o", "--scan-topic", "/s", "--resolution", "0.25"});
  EXPECT_EQ(p.status, -1);
  EXPECT_EQ(p.bag, "x.bag");
  EXPECT_EQ(p.out, "o");
  EXPECT_EQ(p.topic, "/s");
  EXPECT_EQ(p.resolution, 0.25);
}

TEST(BagToolArgs, HelpAndEveryBadCommandLine) {
  EXPECT_EQ(Parse({"--help"}).status, 0);
  EXPECT_EQ(Parse({"x.bag", "-h"}).status, 0);
  EXPECT_EQ(Parse({"x.bag", "--out", "o", "--colour", "red"}).status, 2);  // unknown
  EXPECT_EQ(Parse({"x.bag", "--out"}).status, 2);                          // no value
  EXPECT_EQ(Parse({"x.bag", "--out", "o", "--resolution", "fine"}).status, 2);
  EXPECT_EQ(Parse({"x.bag", "--out", "o", "--resolution", ""}).status, 2);
  EXPECT_EQ(Parse({"a.bag", "b.bag", "--out", "o"}).status, 2);  // two bags
  EXPECT_EQ(Parse({"--out", "o"}).status, 2);                    // no bag
  EXPECT_EQ(Parse({"x.bag"}).status, 2);                         // no --out
}

}  // namespace
}  // namespace entropy_explorer
