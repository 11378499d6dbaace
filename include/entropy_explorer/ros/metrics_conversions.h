#pragma once

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>

#include <vector>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/ExplorationStatus.h"
#include "entropy_explorer/MapStep.h"
#include "entropy_explorer/Metrics.h"
#include "entropy_explorer/PlannerStatus.h"
#include "entropy_explorer/SimulatorStatus.h"
#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/metrics/run_metrics.h"
#include "entropy_explorer/ros/localization_conversions.h"
#include "entropy_explorer/ros/simulator_messages.h"

namespace entropy_explorer::ros_conv {

/// The `metrics` message of one step (NaN fields stay NaN: "not available").
MetricsPtr ToMetricsMsg(const metrics::StepMetrics& m, const ros::Time& stamp);
/// The same, stamped at the step's stamp on `clock`.
MetricsPtr ToMetricsMsg(const metrics::StepMetrics& m, const ros_msgs::StepClock& clock);

/// Grid geometry of an OccupancyGrid (origin = lower-left corner of cell (0, 0); the
/// orientation is ignored: the package's maps are axis-aligned).
GridInfo ToGridInfo(const nav_msgs::MapMetaData& info);

/// The (x, y) of every pose of a path, metres.
std::vector<Vec2> ToPolyline(const nav_msgs::Path& path);


// The part of a step's record that one message reports, for metrics::RunSession (step and
// time_s are left at 0: the session takes the step from the message's stamp).

/// ground_truth: the true position.
metrics::StepRecord TruePositionPart(const nav_msgs::Odometry& truth);
/// odom: the naive odometry's position.
metrics::StepRecord OdometryPart(const nav_msgs::Odometry& odom);
/// pose: the estimated position.
metrics::StepRecord EstimatePart(const geometry_msgs::PoseWithCovarianceStamped& pose);
/// simulator/status: the cumulative collisions and true path length.
metrics::StepRecord SimulatorPart(const SimulatorStatus& status);
/// beacons/map: the confirmed mapped beacons (ToBeaconPositions).
metrics::StepRecord BeaconMapPart(const BeaconMap& map);
/// mapping/step: the map's normalized entropy.
metrics::StepRecord EntropyPart(const MapStep& step);
/// plan: the current plan as a polyline (empty = none).
metrics::StepRecord PlanPart(const nav_msgs::Path& plan);
/// planner/status: the planning time of its last query (for a status whose count of queries
/// went up: a query ran at this step).
metrics::StepRecord PlanningTimePart(const PlannerStatus& status);
/// exploration/status: goals blacklisted, the reachable frontier cells when reported (>= 0),
/// and the stop reason when non-empty.
metrics::StepRecord ExplorationPart(const ExplorationStatus& status);

}  // namespace entropy_explorer::ros_conv
