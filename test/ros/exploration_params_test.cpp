#include "entropy_explorer/ros/exploration_params.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

namespace entropy_explorer::ros_params {
namespace {

// The top-level keys of config/exploration.yaml are the struct's defaults, so that a node
// started without the file behaves as one started with it.
TEST(ExplorationParamsTest, YamlTopLevelKeysMatchTheStructDefaults) {
  const YAML::Node y = YAML::LoadFile(std::string(EE_SOURCE_DIR) + "/config/exploration.yaml");
  const ExplorationNodeConfig d;
  const exploration::ExplorationConfig& e = d.exploration;
  EXPECT_EQ(y["goal_selector"].as<std::string>(), d.goal_selector);
  EXPECT_EQ(y["publish_layers"].as<bool>(), d.publish_layers);
  EXPECT_EQ(y["reached_tolerance_m"].as<double>(), e.reached_tolerance_m);
  EXPECT_EQ(y["goal_timeout_s"].as<double>(), e.goal_timeout_s);
  EXPECT_EQ(y["goal_timeout_speed_mps"].as<double>(), e.goal_timeout_speed_mps);
  EXPECT_EQ(y["goal_known_radius_m"].as<double>(), e.goal_known_radius_m);
  EXPECT_EQ(y["time_limit_s"].as<double>(), e.time_limit_s);
  EXPECT_EQ(y["empty_cycles_to_stop"].as<int>(), e.empty_cycles_to_stop);
  EXPECT_EQ(y["retry_period_s"].as<double>(), e.retry_period_s);
}

}  // namespace
}  // namespace entropy_explorer::ros_params
