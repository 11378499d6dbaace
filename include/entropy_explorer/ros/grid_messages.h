#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <opencv2/core/mat.hpp>

#include <optional>
#include <string>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::ros_conv {

/// GridInfo of a nav_msgs/OccupancyGrid (its origin must be unrotated; nullopt otherwise, or
/// when the sizes do not match the data).
std::optional<GridInfo> GridInfoOf(const nav_msgs::OccupancyGrid& msg);

/// Rebuilds a log-odds grid from a published map: -1 -> unknown (L = 0), v in 0..100 ->
/// L = ln(P / (1 - P)) with P = v / 100 clamped into the grid's log-odds limits. The published
/// map is what every consumer of `map` sees, so decisions made on it do not depend on the
/// mapper's internal precision. Returns false (and leaves `grid` alone) for a bad message.
bool FromOccupancyGridMsg(const nav_msgs::OccupancyGrid& msg,
                          std::optional<mapping::OccupancyGrid>* grid);

/// Share of the map's cells that are not unknown (-1).
double KnownFraction(const nav_msgs::OccupancyGrid& msg);

/// A float layer (rows = height, cols = width, CV_32F) scaled into 0..100 by `max_value`
/// (values <= 0 -> 0) as a nav_msgs/OccupancyGrid on `info`, for RViz.
nav_msgs::OccupancyGridPtr LayerToGridMsg(const cv::Mat& layer, double max_value,
                                          const GridInfo& info, const std::string& frame,
                                          const ros::Time& stamp);

}  // namespace entropy_explorer::ros_conv
