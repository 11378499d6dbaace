#pragma once

#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/ColorRGBA.h>
#include <tf2/buffer_core.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::ros_conv {

/// Why a LaserScan cannot be mapped, or "" when it can: no beams, a non-finite angle_min or
/// angle_increment, a zero increment with more than one beam, non-finite or negative range
/// limits, range_min >= range_max, an empty frame_id. Individual NaN / Inf ranges are fine
/// (REP 117, handled per ray). angle_max is not used: the beam count and the increment define
/// the beams, as drivers do not agree on whether angle_max is inclusive.
std::string LaserScanProblem(const sensor_msgs::LaserScan& scan);

/// A laser's pose projected onto the map plane.
struct LaserPose2D {
  Vec2 origin = Vec2::Zero();  ///< the laser frame's origin in the fixed frame (x, y), m
  double yaw_rad = 0.0;        ///< heading of the laser's x axis in the fixed frame
  /// +1 when the laser's z axis points up, -1 when it is mounted upside down (beam angles then
  /// turn clockwise in the map).
  int handedness = 1;
};

/// The planar pose of transform fixed <- laser. Exact for lasers whose z axis is vertical (any
/// yaw, upright or upside down); a tilted scan plane is projected. nullopt when the transform
/// has a non-finite value or a zero quaternion.
std::optional<LaserPose2D> ToLaserPose2D(const geometry_msgs::Transform& fixed_from_laser);

/// Result of LookupLaserPose.
struct LaserPoseLookup {
  std::optional<LaserPose2D> pose;
  std::string reason;  ///< when no pose: a short category, for counting ("no pose at the stamp")
  std::string detail;  ///< when no pose: tf2's message
};

/// The laser's pose at `stamp`: fixed_frame <- base_frame composed with mount_frame <-
/// laser_frame (one lookup fixed_frame <- laser_frame when mount_frame == base_frame).
/// tf's failures come back as reasons: "no pose at the scan's stamp (tf extrapolation)",
/// "frame unknown to tf", "frames not connected in tf", "invalid transform".
LaserPoseLookup LookupLaserPose(const tf2::BufferCore& tf, const std::string& fixed_frame,
                                const std::string& base_frame, const std::string& mount_frame,
                                const std::string& laser_frame, const ros::Time& stamp);

/// A view of `scan` in the fixed frame for OccupancyGrid::IntegrateScan: origin and rotated
/// angles from `pose`. The view points into scan.ranges (keep the message alive). When
/// `max_range_m` > 0 it caps range_max (returns beyond it count as no return).
mapping::ScanView ToScanView(const sensor_msgs::LaserScan& scan, const LaserPose2D& pose,
                             double max_range_m = 0.0);

/// nav_msgs/OccupancyGrid of the grid: info from its GridInfo (origin = lower-left corner of
/// cell (0, 0), identity orientation, map_load_time = stamp), data -1 unknown else round(100 P).
void ToOccupancyGridMsg(const mapping::OccupancyGrid& grid, const std::string& frame,
                        const ros::Time& stamp, nav_msgs::OccupancyGrid* msg);
/// The same geometry with the entropy layer as data: round(100 H / ln 2), 100 = unknown.
void ToEntropyGridMsg(const mapping::OccupancyGrid& grid, const std::string& frame,
                      const ros::Time& stamp, nav_msgs::OccupancyGrid* msg);

/// How occupied OctoMap cells are drawn.
struct OccupiedMarkerStyle {
  /// octomap_server's height colour map over the cells' z range (the mirror is one z slice,
  /// so every cell gets the colour of the range's bottom); else `colour` for every cell.
  bool height_colour = false;
  std_msgs::ColorRGBA colour;
};

/// octomap_server-style `occupied_cells_vis_array`: one CUBE_LIST marker (ns "occupied_cells",
/// id 0) of cubes `resolution_m` wide centred at each of `centres` (z = resolution_m / 2, the
/// mirror's slice); a DELETE marker when there are none, so RViz clears old cubes.
visualization_msgs::MarkerArray MakeOccupiedCellMarkers(const std::vector<Vec2>& centres,
                                                        double resolution_m,
                                                        const std::string& frame,
                                                        const ros::Time& stamp,
                                                        const OccupiedMarkerStyle& style);

/// octomap_server's colour map: hue walks red -> yellow -> green -> cyan -> blue -> magenta
/// as `h` goes 0 -> 1 (h is taken modulo 1).
std_msgs::ColorRGBA HeightColour(double h);

}  // namespace entropy_explorer::ros_conv
