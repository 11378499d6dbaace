#include "entropy_explorer/core/world/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace entropy_explorer::world {
namespace {

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

int Orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double v = Cross(b - a, c - a);
  const double eps = 1e-12 * std::max(1.0, (b - a).squaredNorm() + (c - a).squaredNorm());
  if (v > eps) return 1;
  if (v < -eps) return -1;
  return 0;
}

bool OnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return p.x() <= std::max(a.x(), b.x()) + 1e-12 && p.x() >= std::min(a.x(), b.x()) - 1e-12 &&
         p.y() <= std::max(a.y(), b.y()) + 1e-12 && p.y() >= std::min(a.y(), b.y()) - 1e-12;
}

// Outline of the solid cells: horizontal edges between vertically adjacent cells of different
// solidity, and vertical edges likewise, merged into maximal runs.
void AppendRasterSegments(const OccupancyRaster& r, std::vector<Segment>* out) {
  const GridInfo& g = r.info;
  const double res = g.resolution_m;
  for (int y = 0; y <= g.height; ++y) {
    int run_start = -1;
    for (int x = 0; x <= g.width; ++x) {
      bool edge = false;
      if (x < g.width) {
        const bool below = r.IsSolid(Cell(x, y - 1));
        const bool above = r.IsSolid(Cell(x, y));
        edge = below != above;
      }
      if (edge && run_start < 0) run_start = x;
      if (!edge && run_start >= 0) {
        out->push_back({g.origin + Vec2(run_start * res, y * res), g.origin + Vec2(x * res, y * res)});
        run_start = -1;
      }
    }
  }
  for (int x = 0; x <= g.width; ++x) {
    int run_start = -1;
    for (int y = 0; y <= g.height; ++y) {
      bool edge = false;
      if (y < g.height) {
        const bool left = r.IsSolid(Cell(x - 1, y));
        const bool right = r.IsSolid(Cell(x, y));
        edge = left != right;
      }
      if (edge && run_start < 0) run_start = y;
      if (!edge && run_start >= 0) {
        out->push_back({g.origin + Vec2(x * res, run_start * res), g.origin + Vec2(x * res, y * res)});
        run_start = -1;
      }
    }
  }
}

}  // namespace

bool PointInPolygon(const Vec2& p, const Polygon& polygon) {
  const auto& v = polygon.vertices;
  const size_t n = v.size();
  if (n < 3) return false;
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    if (PointSegmentDistance(p, {v[i], v[j]}) < 1e-12) return true;
    if ((v[i].y() > p.y()) != (v[j].y() > p.y())) {
      const double x_cross = v[j].x() + (p.y() - v[j].y()) * (v[i].x() - v[j].x()) / (v[i].y() - v[j].y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

double PointSegmentDistance(const Vec2& p, const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double len2 = d.squaredNorm();
  double t = len2 > 0.0 ? (p - s.a).dot(d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (s.a + t * d - p).norm();
}

bool SegmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = Orientation(a, b, c);
  const int o2 = Orientation(a, b, d);
  const int o3 = Orientation(c, d, a);
  const int o4 = Orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && OnSegment(a, b, c)) return true;
  if (o2 == 0 && OnSegment(a, b, d)) return true;
  if (o3 == 0 && OnSegment(c, d, a)) return true;
  if (o4 == 0 && OnSegment(c, d, b)) return true;
  return false;
}

std::vector<Segment> World::WallSegments() const {
  std::vector<Segment> out;
  const Vec2 a = boundary_min, c = boundary_max;
  const Vec2 b(c.x(), a.y()), d(a.x(), c.y());
  out.push_back({a, b});
  out.push_back({b, c});
  out.push_back({c, d});
  out.push_back({d, a});
  for (const Polygon& poly : obstacles) {
    const size_t n = poly.vertices.size();
    for (size_t i = 0; i < n; ++i) out.push_back({poly.vertices[i], poly.vertices[(i + 1) % n]});
  }
  if (raster) AppendRasterSegments(*raster, &out);
  return out;
}

bool World::IsFree(const Vec2& p) const {
  if (!(p.x() > boundary_min.x() && p.y() > boundary_min.y() && p.x() < boundary_max.x() &&
        p.y() < boundary_max.y())) {
    return false;
  }
  for (const Polygon& poly : obstacles) {
    if (PointInPolygon(p, poly)) return false;
  }
  if (raster && raster->IsSolid(raster->info.WorldToCell(p))) return false;
  return true;
}

double World::DistanceToWalls(const Vec2& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : WallSegments()) best = std::min(best, PointSegmentDistance(p, s));
  return best;
}

}  // namespace entropy_explorer::world
