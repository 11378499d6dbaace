// The simulator nodelet's configuration checks (~step_listeners/*, ~min_step_listeners,
// ~remote_subscribers/*, ~min_remote_subscribers).
#include <gtest/gtest.h>

#include <string>

#include "entropy_explorer/ros/simulator_params.h"

namespace entropy_explorer::ros_params {
namespace {

bool Names(const ValidationErrors& errors, const std::string& what) {
  for (const std::string& e : errors) {
    if (e.find(what) != std::string::npos) return true;
  }
  return false;
}

TEST(SimulatorParamsTest, DefaultsWithAWorldAreValid) {
  SimulatorNodeConfig c;
  c.world_file = "world.yaml";
  EXPECT_TRUE(c.Validate().empty());
}

TEST(SimulatorParamsTest, BadStepListenerSettingsAreNamed) {
  SimulatorNodeConfig c;
  c.world_file = "world.yaml";
  c.min_step_listeners = -1;
  c.step_listeners.max_lag_steps = 0;
  c.step_listeners.timeout_s = -2.0;
  const ValidationErrors e = c.Validate();
  EXPECT_EQ(e.size(), 3u);
  EXPECT_TRUE(Names(e, "min_step_listeners must be >= 0, got -1"));
  EXPECT_TRUE(Names(e, "step_listeners/max_lag_steps must be >= 1, got 0"));
  EXPECT_TRUE(Names(e, "step_listeners/timeout_s must be > 0"));
}

TEST(SimulatorParamsTest, BadRemoteSubscriberSettingsAreNamed) {
  SimulatorNodeConfig c;
  c.world_file = "world.yaml";
  c.min_remote_subscribers = -2;
  c.remote_subscribers.max_lag_messages = 0;
  c.remote_subscribers.timeout_s = 0.0;
  const ValidationErrors e = c.Validate();
  EXPECT_EQ(e.size(), 3u);
  EXPECT_TRUE(Names(e, "min_remote_subscribers must be >= 0, got -2"));
  EXPECT_TRUE(Names(e, "remote_subscribers/max_lag_messages must be >= 1, got 0"));
  EXPECT_TRUE(Names(e, "remote_subscribers/timeout_s must be > 0"));
}

}  // namespace
}  // namespace entropy_explorer::ros_params
