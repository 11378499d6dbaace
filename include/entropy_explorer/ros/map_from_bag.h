#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::ros_mapping {

/// Options of map_from_bag (the offline mapper). Frames as in ros_params::MappingNodeConfig.
struct MapFromBagOptions {
  std::string bag_path;
  std::string out_prefix;           ///< writes <prefix>.pgm, .yaml, .bt
  std::string scan_topic = "scan";  ///< matched with or without a leading '/'
  std::string fixed_frame = "map";
  std::string base_frame = "base_link";
  std::string laser_mount_frame;  ///< "" = base_frame
  double resolution_m = 0.1;
  double margin_m = 1.0;
  double max_range_m = 0.0;  ///< 0 = each scan's range_max
  mapping::OccupancyGridConfig grid;

  ValidationErrors Validate() const;
};

/// How MapFromBag ended; ExitCode() gives the tool's exit status.
enum class MapFromBagStatus {
  kOk = 0,
  kBadOptions = 2,
  kBagUnreadable = 3,
  kNoScans = 4,     ///< no sensor_msgs/LaserScan on the topic
  kNoScanUsed = 5,  ///< scans found, none could be integrated (no tf, bad scans)
  kWriteFailed = 6,
  kGridTooLarge = 7,  ///< the data span more than OccupancyGrid::kMaxCells at the resolution
};

struct MapFromBagReport {
  MapFromBagStatus status = MapFromBagStatus::kOk;
  std::string error;              ///< set when status != kOk
  std::string scan_topic;         ///< the bag's name of the topic read
  std::size_t tf_transforms = 0;  ///< transforms loaded from /tf and /tf_static
  std::size_t scans_total = 0;
  std::size_t scans_used = 0;
  std::map<std::string, std::size_t> skipped;  ///< reason -> scans skipped for it
  GridInfo grid;                               ///< the map's geometry (empty when nothing was used)
  double normalized_entropy = 1.0;
  std::vector<std::string> files;  ///< written files

  int ExitCode() const { return static_cast<int>(status); }
  std::size_t scans_skipped() const;
};

/// Builds a map from the sensor_msgs/LaserScan messages of a bag: first every /tf and
/// /tf_static transform of the bag goes into one tf2::BufferCore (cache as long as the bag), so
/// each scan's pose is interpolated at its stamp; a first pass over the scans finds their poses
/// and the box of all ray endpoints, the grid is made to fit that box plus the margin, a second
/// pass integrates the scans, and the map is saved as PGM + YAML + .bt. Scans without a pose at
/// their stamp or with bad fields are skipped and counted by reason, never fatal.
/// `progress(done, total)` (optional) is called as scans are processed, about every 1 %.
MapFromBagReport MapFromBag(const MapFromBagOptions& options,
                            const std::function<void(std::size_t, std::size_t)>& progress = {});

/// A human-readable summary: scans used / skipped with reasons, grid size, files.
std::string FormatReport(const MapFromBagReport& report);

}  // namespace entropy_explorer::ros_mapping
