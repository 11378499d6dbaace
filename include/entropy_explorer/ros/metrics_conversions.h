#pragma once

#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>

#include <vector>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/Metrics.h"
#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/metrics/run_metrics.h"

namespace entropy_explorer::ros_conv {

/// The `metrics` message of one step (NaN fields stay NaN: "not available").
MetricsPtr ToMetricsMsg(const metrics::StepMetrics& m, const ros::Time& stamp);

/// Grid geometry of an OccupancyGrid (origin = lower-left corner of cell (0, 0); the
/// orientation is ignored: the package's maps are axis-aligned).
GridInfo ToGridInfo(const nav_msgs::MapMetaData& info);

/// The (x, y) of every pose of a path, metres.
std::vector<Vec2> ToPolyline(const nav_msgs::Path& path);

/// The positions of the confirmed mapped beacons, metres (tentative ones are left out).
std::vector<Vec2> ToBeaconPositions(const BeaconMap& map);

}  // namespace entropy_explorer::ros_conv
