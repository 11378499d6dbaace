#pragma once

#include <memory>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/mapping/octomap_mirror.h"

namespace entropy_explorer::ros_mapping {

/// How the mapping nodelet and map_from_bag build a map (ROS-free; lives beside its two users).
struct MapBuilderConfig {
  /// Fixed grid geometry (e.g. world::WorldGridInfo); width == 0 means grow to fit the data.
  GridInfo bounds;
  double resolution_m = 0.1;  ///< grow to fit: cell size (a fixed grid keeps its own)
  double margin_m = 1.0;      ///< grow to fit: free room kept around every ray endpoint
  double grow_slack_m = 5.0;  ///< grow to fit: extra room per growth, to amortise the copies
  mapping::OccupancyGridConfig grid;
  /// Keep the OctoMap in step with every scan (the nodelet); false builds it once when saving
  /// or when mirror() is called (the offline tool).
  bool mirror_every_scan = true;

  ValidationErrors Validate() const;
};

/// Outcome of MapBuilder::Integrate.
enum class IntegrateResult {
  kIntegrated,
  kInvalidScan,        ///< OccupancyGrid refused the scan (non-finite values, bad limits)
  kOriginOutsideGrid,  ///< fixed grid: the laser is outside it
  kGridLimit,          ///< grow to fit: the grid would exceed OccupancyGrid::kMaxCells
};
/// A short reason phrase for counters and logs, e.g. "laser origin outside the map's bounds".
const char* ToString(IntegrateResult result);

/// The box holding the laser origin and every ray endpoint of `scan`, computed as
/// OccupancyGrid::IntegrateScan computes them (no-return rays end at range_max; skipped rays
/// add nothing).
void ScanBounds(const mapping::ScanView& scan, Vec2* lo, Vec2* hi);

/// Owns the occupancy grid and its OctoMap mirror, grows the grid to fit the data when it is
/// not bounded, and saves both. Not thread-safe.
class MapBuilder {
 public:
  /// Throws std::invalid_argument listing every problem of an invalid config.
  explicit MapBuilder(const MapBuilderConfig& config);

  /// Integrates one scan (see mapping::ScanView). Unbounded: the grid is created on the first
  /// scan and grown before each scan to hold every ray endpoint plus margin_m. `stats` (if
  /// given) receives the grid's counters.
  IntegrateResult Integrate(const mapping::ScanView& scan,
                            mapping::ScanIntegrationStats* stats = nullptr);

  /// False until a grid exists (a bounded builder always has one).
  bool HasGrid() const { return grid_ != nullptr; }
  /// The grid; nullptr before the first scan when unbounded.
  const mapping::OccupancyGrid* grid() const { return grid_.get(); }
  /// The mirror, brought up to date with the grid; nullptr when there is no grid.
  const mapping::OctomapMirror* mirror();
  /// Mean cell entropy / ln 2; 1.0 before there is a grid.
  double NormalizedEntropy() const { return grid_ ? grid_->NormalizedEntropy() : 1.0; }
  /// Times the grid was grown.
  int num_growths() const { return num_growths_; }

  /// Writes `<prefix>.pgm` + `<prefix>.yaml` (map_server, trinary 0.65 / 0.196) and
  /// `<prefix>.bt` (OctoMap binary). On success `files` (if given) lists the three paths. On
  /// failure returns false with a message in `error` (if given): an empty prefix, no grid yet,
  /// a directory that does not exist, or a file that cannot be written (named).
  bool Save(const std::string& prefix, std::vector<std::string>* files, std::string* error);

 private:
  bool GrowFor(const mapping::ScanView& scan);

  MapBuilderConfig config_;
  std::unique_ptr<mapping::OccupancyGrid> grid_;
  std::unique_ptr<mapping::OctomapMirror> mirror_;
  bool mirror_stale_ = false;
  std::vector<int> touched_;
  int num_growths_ = 0;
};

}  // namespace entropy_explorer::ros_mapping
