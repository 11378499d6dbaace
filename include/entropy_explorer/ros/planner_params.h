#pragma once

#include <ros/node_handle.h>

#include <string>

#include "entropy_explorer/core/planning/replanner.h"

namespace entropy_explorer::ros_params {

/// The planner nodelet's private parameters (config/planner.yaml documents the defaults).
struct PlannerNodeConfig {
  std::string planner = "astar";        // ~planner: astar | rrt
  planning::ReplannerConfig replanner;  // ~replan_every_n_steps, ~goal_tolerance_m,
                                        // ~start_escape_radius_m, ~inflation/..., ~astar/...,
                                        // ~rrt/...; ~seed -> rrt.seed
  std::string map_frame = "map";        // frame of map, pose, goal and plan
  int sync_queue_size = 10;             // ExactTime synchroniser queue (pose + goal)

  /// Every problem; an unknown planner names the parameter and the allowed values.
  ValidationErrors Validate() const;
};

/// Reads the planner's private parameters, sets replanner.planner from `planner`; throws
/// ConfigError listing every problem.
PlannerNodeConfig LoadPlannerNodeConfig(const ros::NodeHandle& pnh);

}  // namespace entropy_explorer::ros_params
