#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <ros/service_server.h>
#include <ros/time.h>

#include <string>
#include <vector>

#include "entropy_explorer/ExplorationStatus.h"
#include "entropy_explorer/core/exploration/exploration_state.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::ros_conv {

/// exploration/goal for a step: the goal while exploring with one, else NaN x and y ("no
/// goal"); identity orientation.
geometry_msgs::PoseStampedPtr MakeGoalMsg(const ros::Time& stamp, const std::string& frame,
                                          const exploration::ExplorationStep& step);

/// exploration/status for a step: its phase, stop reason, goal and score terms, and the state
/// machine's counts. `coverage` is the share of map cells observed; `normalized_entropy` the
/// map's (1 before the first map).
ExplorationStatusPtr MakeExplorationStatus(const ros::Time& stamp, const std::string& frame,
                                           const exploration::ExplorationStep& step,
                                           const exploration::ExplorationState& state,
                                           double coverage, double normalized_entropy);

/// One line on why and where exploration stopped, with the state machine's counts.
std::string DescribeStop(const exploration::ExplorationStep& step,
                         const exploration::ExplorationState& state);

/// The entropy selector's layers (entropy, gradient, visits, scores) on `pubs` (that order), to
/// the publishers that have subscribers; nothing for another selector.
void PublishSelectorLayers(const exploration::GoalSelector& selector,
                           const mapping::OccupancyGrid& map, const std::string& frame,
                           const ros::Time& stamp, const std::vector<ros::Publisher>& pubs);

/// exploration/pause, exploration/resume and exploration/stop (std_srvs/Trigger) acting on
/// `state`, which must outlive the returned servers. Resume fails once exploration stopped.
std::vector<ros::ServiceServer> AdvertiseExplorationServices(ros::NodeHandle& nh,
                                                             exploration::ExplorationState* state);

}  // namespace entropy_explorer::ros_conv
