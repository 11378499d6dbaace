#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::world {

/// A simple polygon (>= 3 vertices, either winding, not self-intersecting), map frame, metres.
struct Polygon {
  std::vector<Vec2> vertices;
};

/// Solid cells from an occupancy image (map_server form), already thresholded: 1 = solid.
/// Row 0 is the bottom row (y = info.origin.y), as in nav_msgs/OccupancyGrid.
struct OccupancyRaster {
  GridInfo info;
  std::vector<std::uint8_t> solid;

  bool IsSolid(const Cell& c) const { return info.Contains(c) && solid[info.Index(c)] != 0; }
};

/// The true world of a simulation (SPEC section 4). Walls lie on the boundary rectangle.
struct World {
  std::string name;
  Vec2 boundary_min = Vec2::Zero();
  Vec2 boundary_max = Vec2::Zero();
  Vec2 start = Vec2::Zero();
  std::vector<Polygon> obstacles;
  std::optional<OccupancyRaster> raster;
  std::vector<Vec2> beacons;

  /// Every wall segment: the 4 boundary edges, every polygon edge, and the outline of the
  /// raster's solid cells (runs of cell edges merged into long segments).
  std::vector<Segment> WallSegments() const;

  /// True when `p` is strictly inside the boundary and in no obstacle polygon or solid raster cell.
  bool IsFree(const Vec2& p) const;

  /// Distance from `p` to the nearest wall segment (boundary included), metres.
  double DistanceToWalls(const Vec2& p) const;
};

/// Point-in-polygon by the even-odd rule (points on an edge count as inside).
bool PointInPolygon(const Vec2& p, const Polygon& polygon);

/// Distance from `p` to segment `s`, metres.
double PointSegmentDistance(const Vec2& p, const Segment& s);

/// True when the closed segments ab and cd share at least one point.
bool SegmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

}  // namespace entropy_explorer::world
