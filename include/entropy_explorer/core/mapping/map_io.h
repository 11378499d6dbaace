#pragma once

#include <string>

#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::mapping {

/// map_saver's trinary thresholds, also written into the YAML.
constexpr double kSaveOccupiedThresh = 0.65;
constexpr double kSaveFreeThresh = 0.196;

/// Saves `grid` as a map_server map: `<prefix>.pgm` (binary P5, 8 bit, image row 0 = the top
/// row of the map, i.e. the largest y) with the trinary values of map_saver: 0 where
/// P > 0.65 (occupied), 254 where P < 0.196 (free), 205 elsewhere (unknown, L = 0, included),
/// and `<prefix>.yaml` with image (the PGM's basename, relative to the YAML), resolution,
/// origin [x, y, 0.0], negate: 0, occupied_thresh: 0.65, free_thresh: 0.196, mode: trinary.
/// The pair also loads as a SPEC section 4 image world, where unknown (205) pixels are solid.
/// Returns false with a message naming the file in `error` (if given) when a file cannot be
/// written.
bool SaveMapPgmYaml(const OccupancyGrid& grid, const std::string& prefix, std::string* error);

}  // namespace entropy_explorer::mapping
