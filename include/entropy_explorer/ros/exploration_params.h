#pragma once

#include <ros/node_handle.h>

#include <string>

#include "entropy_explorer/core/exploration/entropy_gain_selector.h"
#include "entropy_explorer/core/exploration/entropy_goal_selector.h"
#include "entropy_explorer/core/exploration/exploration_state.h"
#include "entropy_explorer/core/exploration/frontier_selector.h"
#include "entropy_explorer/core/exploration/goal_selector_factory.h"

namespace entropy_explorer::ros_params {

/// The exploration nodelet's configuration (private parameters; see config/exploration.yaml).
struct ExplorationNodeConfig {
  std::string goal_selector = "entropy";       // entropy | frontier | entropy_gain
  exploration::EntropyGoalSelectorConfig entropy;
  exploration::FrontierSelectorConfig frontier;
  exploration::EntropyGainSelectorConfig entropy_gain;
  exploration::ExplorationConfig exploration;
  std::string map_frame = "map";
  bool publish_layers = true;                  // entropy/gradient/visit/score grids for RViz

  ValidationErrors Validate() const;
};

/// Reads the private parameters; throws ConfigError listing every problem (an unknown
/// goal_selector names the parameter and the allowed values).
ExplorationNodeConfig LoadExplorationNodeConfig(const ros::NodeHandle& pnh);

}  // namespace entropy_explorer::ros_params
