#pragma once

#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::world {

/// Limits applied when a world is loaded or validated.
struct WorldLoaderConfig {
  /// Resolution of the occupancy grid that the mapper builds over the world, metres per cell.
  double grid_resolution_m = 0.1;
  /// Margin of that grid around the boundary, metres.
  double grid_margin_m = 1.0;
  /// Cell budget: a world is rejected when its grid, ceil((size + 2 * margin) / resolution)
  /// cells per axis, would have more than this many cells. The default 4,000,000 cells (for
  /// example 2000 x 2000, a 198 m square world at 0.1 m) keeps one grid at a few MB, so every
  /// per-cell pass of the mapper and the goal selector stays fast. The same budget caps the
  /// pixel count of an occupancy image.
  long max_grid_cells = 4000000;

  ValidationErrors Validate() const;
};

/// A loaded world, or every problem found. `world` is set exactly when `errors` is empty.
struct WorldLoadResult {
  std::optional<World> world;
  std::vector<std::string> errors;

  bool ok() const { return world.has_value() && errors.empty(); }
};

/// Loads a world file in the SPEC section 4 format (YAML, metres, map frame). Relative image
/// paths are resolved against the directory of `path`. Never throws: a missing or unreadable
/// file, YAML syntax errors, missing, mistyped or unknown keys, non-finite numbers and every
/// geometric problem reported by ValidateWorld() come back as messages of the form
/// "<file>:<line>: <entry>: <reason>" (the line, 1-based, only where it is known), for example
/// "worlds/a.yaml:12: obstacles[3]: polygon has 2 vertices, needs at least 3". All problems
/// are reported, not only the first; a world is never silently repaired.
///
/// `random_beacons: {count, seed, min_wall_distance}` places `count` beacons (added to any
/// listed `beacons`) uniformly in free space at >= min_wall_distance m from every wall, the
/// same points for the same seed on every platform; failing to place them all is an error.
WorldLoadResult LoadWorldFile(const std::string& path, const WorldLoaderConfig& config = {});

/// As LoadWorldFile() on text already read. `file_label` names the source in messages,
/// `base_dir` resolves a relative image path ("" = current directory).
WorldLoadResult LoadWorldFromYaml(const std::string& yaml_text, const std::string& file_label,
                                  const std::string& base_dir,
                                  const WorldLoaderConfig& config = {});

/// Every geometric problem of a world, each message "<file_label>: <entry>: <reason>":
/// non-finite coordinates, an empty or inverted boundary, polygons with < 3 vertices,
/// zero-length edges or self-intersections, obstacles reaching outside the boundary, a start
/// or beacons outside the boundary or inside an obstacle or solid raster cell, a malformed
/// raster, and a grid over the cell budget of `config`. Empty means valid.
ValidationErrors ValidateWorld(const World& world, const std::string& file_label,
                               const WorldLoaderConfig& config = {});

}  // namespace entropy_explorer::world
