#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/replanner.h"
#include "entropy_explorer/PlannerStatus.h"

namespace entropy_explorer::ros_conv {

/// Why `msg` cannot be planned on, or "" when it can: zero width or height, data size not
/// width * height, a non-finite or non-positive resolution, a non-finite origin, a rotated
/// origin (only the identity orientation is supported), or a frame other than `frame`.
std::string OccupancyGridProblem(const nav_msgs::OccupancyGrid& msg, const std::string& frame);

/// Geometry (`info`: origin = the lower-left corner of cell (0, 0)) and occupancy probabilities
/// of a nav_msgs/OccupancyGrid, row-major as GridInfo: a value v in
/// 0..100 gives P = v / 100 and known = 1; -1 (and any value outside 0..100) is unknown:
/// P = 0.5, known = 0. Call only when OccupancyGridProblem() is "".
void FromOccupancyGridMsg(const nav_msgs::OccupancyGrid& msg, GridInfo* info,
                          std::vector<float>* probability, std::vector<std::uint8_t>* known);

/// nav_msgs/Path in `frame` stamped `stamp`; every pose carries `plan_stamp` (the step at which
/// the path was planned) and the identity orientation.
nav_msgs::PathPtr ToPathMsg(const std::vector<Vec2>& path, const std::string& frame,
                            const ros::Time& stamp, const ros::Time& plan_stamp);

/// The x, y of every pose; nullopt when one is not finite.
std::optional<std::vector<Vec2>> FromPathMsg(const nav_msgs::Path& msg);

/// "No goal" on exploration/goal: header.frame_id empty, or x or y NaN. The planner then
/// publishes an empty plan and the controller stops.
bool IsNoGoal(const geometry_msgs::PoseStamped& msg);

/// A "no goal" message stamped `stamp` (empty frame, NaN position).
geometry_msgs::PoseStamped MakeNoGoal(const ros::Time& stamp);

/// planner/status after a step: the replanner's state, the step's outcome, the wall time of
/// the last query that ran (ms) and the number of messages the node refused.
PlannerStatusPtr MakePlannerStatus(const ros::Time& stamp, const std::string& frame,
                                   const planning::Replanner& replanner,
                                   const planning::ReplanOutcome& outcome,
                                   double last_planning_time_ms, std::uint32_t rejected_messages);

}  // namespace entropy_explorer::ros_conv
