#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::mapping {

/// An octomap::OcTree copy of an OccupancyGrid, cell for cell (SPEC section 6): the z = 0 slice
/// of the tree (z in [0, resolution), node centres at z = resolution / 2) holds, for every
/// observed grid cell (L != 0), a leaf with the grid's float log-odds; unknown cells have no
/// node. Grid cell (cx, cy) maps to the OcTree key (32768 + k0x + cx, 32768 + k0y + cy, 32768)
/// with k0 = round(origin / resolution), so the mapping survives OccupancyGrid::GrowToContain,
/// and, for a grid whose origin lies on a multiple of the resolution (OccupancyGrid::
/// GridForBounds guarantees that), tree coordinates equal map coordinates. Cells beyond the
/// OcTree's 16-bit key range (+-32768 cells from the map origin) are not mirrored.
///
/// The tree's clamping thresholds are set to the grid's [l_min, l_max] so that setNodeValue
/// never alters a value. Only leaves are written, one slice deep, so the tree never prunes and
/// leaf pointers stay valid: the mirror caches the leaf of every grid cell and rewrites an
/// existing leaf in place instead of descending the tree again. Inner nodes (max of their
/// children, used only by depth-limited OctoMap queries) are then refreshed lazily, in one
/// pass, by tree() and the writers. Not thread-safe (also not its const methods).
class OctomapMirror {
 public:
  /// A mirror for grids of `grid`'s resolution and clamp limits (empty until updated).
  explicit OctomapMirror(const OccupancyGrid& grid);

  /// Copies the listed cells (row-major indices into `grid`, as from IntegrateScan's
  /// touched_cells) into the tree: their log-odds, or no node when L == 0. Returns false and
  /// writes nothing when `grid` has another resolution or other clamp limits than the grid the
  /// mirror was made for; indices outside the grid are ignored. A cell that returns to exactly
  /// L = 0 while no neighbour shares its OcTree parent makes the call rebuild the whole tree
  /// (UpdateAll, counted in num_rebuilds()), working around a node-deletion bug of OctoMap 1.9.
  bool Update(const OccupancyGrid& grid, const std::vector<int>& touched_cells);

  /// Rebuilds the tree from every cell of `grid` (for a mirror made after the grid changed, or
  /// after GrowToContain). Same return rule as Update.
  bool UpdateAll(const OccupancyGrid& grid);

  /// True when the tree holds exactly `grid`: every unknown cell (L == 0) has no node, every
  /// other cell a leaf with the identical float log-odds, and the tree has no other leaves.
  /// On false, `first_mismatch` (if given) describes the first difference found.
  bool AgreesWith(const OccupancyGrid& grid, std::string* first_mismatch = nullptr) const;

  /// Map-frame centres of the leaves with P > occupied_thresh (for the MarkerArray).
  std::vector<Vec2> OccupiedCellCentres(double occupied_thresh = 0.5) const;

  /// Writes the tree as OctoMap binary `.bt` (occupied / free bits, the tree's occupancy
  /// threshold 0.5) without modifying it. False when the file cannot be written.
  bool WriteBinary(const std::string& path) const;
  /// Writes the tree as full `.ot` (log-odds kept). False when the file cannot be written.
  bool WriteFull(const std::string& path) const;

  /// Bytes used: octomap::OcTree::memoryUsage() plus the leaf cache (one pointer per grid cell).
  size_t MemoryUsage() const;
  /// Number of leaves (= observed cells when in agreement with the grid).
  size_t NumNodes() const { return tree_.getNumLeafNodes(); }

  /// The tree, with inner nodes brought up to date (a pass over the tree if leaves changed).
  const octomap::OcTree& tree() const;
  /// Number of full rebuilds Update() needed (see Update).
  size_t num_rebuilds() const { return num_rebuilds_; }

  /// The tree key of grid cell `cell` of a grid with geometry `info`, or nullopt when it falls
  /// outside the key range.
  static std::optional<octomap::OcTreeKey> KeyOf(const GridInfo& info, const Cell& cell);

 private:
  bool Compatible(const OccupancyGrid& grid) const;
  /// Writes one cell; false when removing its node needs a rebuild instead.
  bool WriteCell(const OccupancyGrid& grid, int index);
  /// Adopts the geometry of the grid being mirrored; a new geometry drops the leaf cache.
  void Follow(const GridInfo& info);

  mutable octomap::OcTree tree_;
  mutable bool inner_stale_ = false;
  /// Leaf of each grid cell (row-major in info_), nullptr when not known yet.
  std::vector<octomap::OcTreeNode*> leaf_of_cell_;
  float l_min_;
  float l_max_;
  /// Geometry of the grid last written, to turn keys back into map-frame cell centres.
  GridInfo info_;
  size_t num_rebuilds_ = 0;
};

}  // namespace entropy_explorer::mapping
