#pragma once

#include <ros/node_handle.h>

#include <array>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/ros/map_builder.h"

namespace entropy_explorer::ros_params {

/// Everything the mapping nodelet is configured with (private parameters, SI units).
///
/// The grid's extent comes from, in this order: `world_file` (the world's boundary plus
/// `margin_m`, the grid of the coverage metric), `bounds_min`/`bounds_max` (a box in the fixed
/// frame plus `margin_m`), or, when neither is set, the data (grow to fit, for real robots and
/// bags).
///
/// The pose of the laser at a scan's stamp is fixed_frame <- base_frame composed with
/// laser_mount_frame <- the scan's frame_id. With the defaults (laser_mount_frame empty = the
/// base frame) this is simply fixed_frame <- scan frame, a laser mounted anywhere on the robot.
/// To map with ground truth in the simulator: base_frame base_link_truth, laser_mount_frame
/// base_link (the scan's frame), so the offset is the identity and the pose is the true one.
/// The tf tree must connect the scan's frame to fixed_frame and base_frame at the stamp.
struct MappingNodeConfig {
  std::string world_file;             ///< optional: bounds the grid
  bool has_bounds = false;            ///< true when ~bounds_min and ~bounds_max are both set
  Vec2 bounds_min = Vec2::Zero();     ///< fixed frame, m
  Vec2 bounds_max = Vec2::Zero();     ///< fixed frame, m
  double resolution_m = 0.1;          ///< cell size
  double margin_m = 1.0;              ///< around the world / bounds / data
  double grow_slack_m = 5.0;          ///< grow to fit: extra room added per growth
  double max_range_m = 0.0;           ///< integrate at most this far (0 = the scan's range_max)
  mapping::OccupancyGridConfig grid;  ///< ~l_free, ~l_occ, ~l_min, ~l_max
  std::string fixed_frame = "map";
  std::string base_frame = "base_link";
  std::string laser_mount_frame;       ///< "" = base_frame
  int publish_every_n_steps = 10;      ///< `map` and `map_entropy` on scans 0, n, 2n, ...
  int markers_every_n_steps = 20;      ///< `octomap/occupied_cells`, only with subscribers
  bool markers_height_colour = false;  ///< octomap_server's height colour map, else marker_colour
  std::array<double, 4> marker_colour{{0.0, 0.0, 1.0, 1.0}};  ///< r, g, b, a in [0, 1]
  double marker_occupied_thresh = 0.5;                        ///< cells with P above this are drawn
  std::string save_prefix;        ///< default prefix of ~save_map and of the shutdown save
  bool save_on_shutdown = false;  ///< save to save_prefix when the nodelet is unloaded
  int scan_queue_size = 100;      ///< scans waiting in the tf filter for their transform

  ValidationErrors Validate() const;
  /// The laser mount frame to use ("" resolved to base_frame).
  std::string MountFrame() const {
    return laser_mount_frame.empty() ? base_frame : laser_mount_frame;
  }
  /// The frames a scan waits for in the tf filter: fixed, base and mount, each once. Waiting
  /// for the scan frame in each of them waits for every transform the pose lookup needs.
  std::vector<std::string> TfTargetFrames() const;
};

/// Reads the mapping nodelet's private parameters; throws ConfigError listing every problem.
MappingNodeConfig LoadMappingNodeConfig(const ros::NodeHandle& pnh);

/// The map builder configuration for `config`: loads `world_file` when set (throws ConfigError
/// with every loader error) and turns it or the bounds into the grid's geometry.
ros_mapping::MapBuilderConfig ToMapBuilderConfig(const MappingNodeConfig& config);

}  // namespace entropy_explorer::ros_params
