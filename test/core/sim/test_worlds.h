#pragma once

#include <cmath>
#include <random>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::sim::testing {

/// A box world with `num_polygons` random convex polygons (3..8 vertices on a circle of radius
/// 0.2..0.8 m, possibly overlapping), a fixed function of `seed`.
inline world::World RandomPolygonWorld(std::uint64_t seed, int num_polygons, double size_m = 20.0) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * NormalSampler::Uniform(rng);
  };
  world::World w;
  w.name = "random_polygons";
  w.boundary_min = Vec2(0.0, 0.0);
  w.boundary_max = Vec2(size_m, size_m);
  for (int p = 0; p < num_polygons; ++p) {
    const Vec2 centre(uniform(1.0, size_m - 1.0), uniform(1.0, size_m - 1.0));
    const double radius = uniform(0.2, 0.8);
    const int k = 3 + static_cast<int>(rng() % 6);
    const double base = uniform(0.0, 2.0 * M_PI);
    world::Polygon poly;
    for (int i = 0; i < k; ++i) {
      const double a = base + (i + uniform(0.0, 0.8)) * 2.0 * M_PI / k;
      poly.vertices.push_back(centre + radius * Vec2(std::cos(a), std::sin(a)));
    }
    w.obstacles.push_back(poly);
  }
  return w;
}

inline size_t NumWallSegments(const world::World& w) { return w.WallSegments().size(); }

/// A free point at least `clearance_m` from every wall, drawn from `rng`.
inline Vec2 RandomFreePoint(const world::World& w, std::mt19937_64& rng, double clearance_m) {
  while (true) {
    const Vec2 p(w.boundary_min.x() +
                     (w.boundary_max.x() - w.boundary_min.x()) * NormalSampler::Uniform(rng),
                 w.boundary_min.y() +
                     (w.boundary_max.y() - w.boundary_min.y()) * NormalSampler::Uniform(rng));
    if (w.IsFree(p) && w.DistanceToWalls(p) > clearance_m) return p;
  }
}

/// An axis-aligned box world [0, sx] x [0, sy] with optional rectangular obstacles.
inline world::World BoxWorld(double sx, double sy) {
  world::World w;
  w.boundary_min = Vec2(0.0, 0.0);
  w.boundary_max = Vec2(sx, sy);
  w.start = Vec2(sx / 2.0, sy / 2.0);
  return w;
}

inline world::Polygon Rect(double x0, double y0, double x1, double y1) {
  world::Polygon p;
  p.vertices = {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
  return p;
}

}  // namespace entropy_explorer::sim::testing
