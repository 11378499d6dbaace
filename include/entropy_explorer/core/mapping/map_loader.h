#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"

namespace entropy_explorer::mapping {

/// A map read back from a map_server PGM + YAML pair, as the planner sees a nav_msgs/OccupancyGrid
/// (src/ros/planning_conversions.cpp): occupied cells P = 1, free P = 0, unknown P = 0.5 with
/// known = 0. Row-major as GridInfo, row 0 = the smallest y (the image's bottom row).
struct LoadedMap {
  GridInfo info;
  std::vector<float> probability;
  std::vector<std::uint8_t> known;  ///< 1 = occupied or free, 0 = unknown
};

struct MapLoadResult {
  std::optional<LoadedMap> map;  ///< unset on failure
  std::string error;             ///< on failure: names the file, the key and the reason
};

/// Loads a map_server map (what SaveMapPgmYaml() in map_io.h writes, or map_saver): the YAML
/// keys `image` (relative to the YAML's folder), `resolution` (> 0, m), `origin` [x, y, yaw]
/// (yaw must be 0: rotated maps are not supported), optional `negate` (0 / 1),
/// `occupied_thresh`, `free_thresh` (defaults 0.65 / 0.196) and `mode` (trinary or scale;
/// both are read as trinary). A pixel's occupancy is p = (255 - v) / 255 (v / 255 with
/// negate); p > occupied_thresh is occupied, p < free_thresh free, anything else unknown, as
/// map_server does. Never throws: every failure (missing file or key, bad value, unreadable
/// image) is a message.
MapLoadResult LoadMapPgmYaml(const std::string& yaml_path);

}  // namespace entropy_explorer::mapping
