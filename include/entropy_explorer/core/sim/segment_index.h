#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::sim {

/// Spatial index over wall segments for ray casting, line-of-sight tests and swept-disc
/// collision: a uniform grid of buckets over the segments' bounding box. A segment is listed in
/// every cell it touches (cells padded by 1e-6 m, so a hit on a cell border is never missed).
/// Rays walk the grid cell by cell (Amanatides & Woo 1987, "A fast voxel traversal algorithm"),
/// jumping over squares of empty cells (a Chebyshev distance field over the cells, as in
/// "proximity clouds", Cohen & Sheffer 1994), test each segment at most once per query (visit
/// stamps) and stop as soon as the nearest hit found lies within the cells already traversed,
/// so the result equals BruteForceCastRay.
///
/// Not thread-safe: the const queries share mutable scratch (the visit stamps). Use one index
/// per thread.
class SegmentIndex {
 public:
  /// Throws std::invalid_argument when cell_size_m is not positive and finite or a segment has a
  /// non-finite coordinate. The cell size grows when the grid would exceed about 2 million cells.
  explicit SegmentIndex(std::vector<Segment> segments, double cell_size_m = 0.5);

  /// Distance (m) along the unit direction `dir` from `origin` to the first segment hit, if it
  /// is <= max_range_m; std::nullopt otherwise. A ray along a wall (collinear) hits the wall's
  /// nearest point; a ray that only touches a segment's end point hits it.
  std::optional<double> CastRay(const Vec2& origin, const Vec2& dir, double max_range_m) const;

  /// True when the open segment a->b crosses or touches any wall (line of sight test). Contacts
  /// within 1e-9 m of a or b do not count, so a beacon lying on a wall is not hidden by it.
  bool Blocked(const Vec2& a, const Vec2& b) const;

  /// Swept disc of radius `radius_m` moving from `from` to `to` in a straight line: the largest
  /// t in [0, 1] such that the disc centred at from + t (to - from) touches no wall, minus a
  /// back-off of 1e-6 m along the motion so the disc stops just short of contact (never inside
  /// a wall). 1.0 when the whole sweep is free or when from == to. A disc that already touches
  /// a wall at `from` gets t = 0 unless it moves away from that wall (so a robot in contact can
  /// always back out). Exact: first contact with each segment's offset lines and end-point
  /// circles.
  double SweepDisc(const Vec2& from, const Vec2& to, double radius_m) const;

  const std::vector<Segment>& segments() const { return segments_; }
  /// Side of one grid cell, metres (may exceed the requested size for huge extents).
  double cell_size_m() const { return cell_size_m_; }

 private:
  struct SegmentData {
    Vec2 a;
    Vec2 e;  // b - a
  };

  template <typename Visitor>
  void Traverse(const Vec2& origin, const Vec2& dir, double max_range_m, Visitor&& visit) const;
  void NextStamp() const;
  void ComputeEmptyRadius();

  std::vector<Segment> segments_;
  std::vector<SegmentData> data_;
  double cell_size_m_ = 0.5;
  double inv_cell_size_ = 2.0;
  Vec2 grid_origin_ = Vec2::Zero();
  int nx_ = 0;
  int ny_ = 0;
  std::vector<std::uint32_t> cell_begin_;  // CSR offsets, size nx * ny + 1
  std::vector<std::uint32_t> cell_items_;  // segment indices per cell
  // Per cell: Chebyshev distance in cells to the nearest non-empty cell (0 = non-empty), capped.
  std::vector<std::uint8_t> empty_radius_;
  mutable std::vector<std::uint32_t> stamp_;
  mutable std::uint32_t current_stamp_ = 0;
};

/// Baseline for tests and benchmarks: distance along the unit direction `dir` to the first of
/// `segments` hit within max_range_m, testing every segment; +infinity when none is hit.
double BruteForceCastRay(const std::vector<Segment>& segments, const Vec2& origin, const Vec2& dir,
                         double max_range_m);

}  // namespace entropy_explorer::sim
