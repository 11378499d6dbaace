#include "entropy_explorer/core/world/world_raster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::world {
namespace {

// Fills the cells whose centre lies in `poly` (even-odd rule, edges inside, as PointInPolygon).
// Rows whose centre line passes through a vertex take the exact per-cell test, since there the
// crossing count alone misses centres on horizontal edges and on upper vertices.
void FillPolygon(const Polygon& poly, const GridInfo& g, std::vector<std::uint8_t>* occ) {
  const auto& v = poly.vertices;
  const size_t n = v.size();
  if (n < 3) return;
  double min_x = v[0].x(), max_x = v[0].x(), min_y = v[0].y(), max_y = v[0].y();
  for (const Vec2& p : v) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  const double res = g.resolution_m;
  // Cell c has its centre at origin + (c + 0.5) * res.
  auto first_index = [&](double lo, double o) {
    return static_cast<int>(std::ceil((lo - o) / res - 0.5 - 1e-9));
  };
  auto last_index = [&](double hi, double o) {
    return static_cast<int>(std::floor((hi - o) / res - 0.5 + 1e-9));
  };
  const int y0 = std::max(0, first_index(min_y, g.origin.y()));
  const int y1 = std::min(g.height - 1, last_index(max_y, g.origin.y()));
  const int bx0 = std::max(0, first_index(min_x, g.origin.x()));
  const int bx1 = std::min(g.width - 1, last_index(max_x, g.origin.x()));
  std::vector<double> crossings;
  for (int y = y0; y <= y1; ++y) {
    const double yc = g.origin.y() + (y + 0.5) * res;
    bool vertex_row = false;
    for (const Vec2& p : v) {
      if (std::abs(p.y() - yc) < 1e-9) vertex_row = true;
    }
    if (vertex_row) {
      for (int x = bx0; x <= bx1; ++x) {
        if (PointInPolygon(g.CellCenter(Cell(x, y)), poly)) (*occ)[g.Index(Cell(x, y))] = 1;
      }
      continue;
    }
    crossings.clear();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      if ((v[i].y() > yc) != (v[j].y() > yc)) {
        crossings.push_back(v[j].x() +
                            (yc - v[j].y()) * (v[i].x() - v[j].x()) / (v[i].y() - v[j].y()));
      }
    }
    std::sort(crossings.begin(), crossings.end());
    for (size_t k = 0; k + 1 < crossings.size(); k += 2) {
      const int x0 = std::max(bx0, first_index(crossings[k], g.origin.x()));
      const int x1 = std::min(bx1, last_index(crossings[k + 1], g.origin.x()));
      for (int x = x0; x <= x1; ++x) (*occ)[g.Index(Cell(x, y))] = 1;
    }
  }
}

}  // namespace

double WorldGridCellCount(const World& world, double resolution_m, double margin_m) {
  const Vec2 size = world.boundary_max - world.boundary_min;
  const double nx = std::ceil((size.x() + 2.0 * margin_m) / resolution_m - 1e-9);
  const double ny = std::ceil((size.y() + 2.0 * margin_m) / resolution_m - 1e-9);
  if (!std::isfinite(nx) || !std::isfinite(ny) || nx <= 0.0 || ny <= 0.0) {
    return std::numeric_limits<double>::infinity();
  }
  return nx * ny;
}

GridInfo WorldGridInfo(const World& world, double resolution_m, double margin_m) {
  const Vec2 size = world.boundary_max - world.boundary_min;
  GridInfo g;
  g.resolution_m = resolution_m;
  // The small tolerance keeps a size that is an exact multiple of the resolution from gaining a
  // cell through rounding (20.0 / 0.1 = 200.00000000000003).
  g.width = static_cast<int>(std::ceil((size.x() + 2.0 * margin_m) / resolution_m - 1e-9));
  g.height = static_cast<int>(std::ceil((size.y() + 2.0 * margin_m) / resolution_m - 1e-9));
  g.origin = world.boundary_min - Vec2(margin_m, margin_m);
  return g;
}

std::vector<std::uint8_t> RasterizeOccupied(const World& world, const GridInfo& g) {
  std::vector<std::uint8_t> occ(static_cast<size_t>(g.NumCells()), 0);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 c = g.CellCenter(Cell(x, y));
      const bool inside = c.x() > world.boundary_min.x() && c.y() > world.boundary_min.y() &&
                          c.x() < world.boundary_max.x() && c.y() < world.boundary_max.y();
      bool solid = !inside;
      if (!solid && world.raster) solid = world.raster->IsSolid(world.raster->info.WorldToCell(c));
      if (solid) occ[g.Index(Cell(x, y))] = 1;
    }
  }
  for (const Polygon& poly : world.obstacles) FillPolygon(poly, g, &occ);
  return occ;
}

std::vector<float> WallClearance(const World& world, const GridInfo& g) {
  std::vector<float> out(static_cast<size_t>(g.NumCells()), 0.0f);
  if (g.NumCells() == 0) return out;
  const std::vector<std::uint8_t> occ = RasterizeOccupied(world, g);
  // One ring of occupied cells around the grid: cells outside the grid count as walls.
  cv::Mat free_mask(g.height + 2, g.width + 2, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < g.height; ++y) {
    auto* row = free_mask.ptr<std::uint8_t>(y + 1);
    for (int x = 0; x < g.width; ++x) row[x + 1] = occ[g.Index(Cell(x, y))] ? 0 : 255;
  }
  cv::Mat dist;
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const float res = static_cast<float>(g.resolution_m);
  for (int y = 0; y < g.height; ++y) {
    const float* row = dist.ptr<float>(y + 1);
    for (int x = 0; x < g.width; ++x) {
      const float d = row[x + 1];
      out[g.Index(Cell(x, y))] = d > 0.0f ? (d - 0.5f) * res : 0.0f;
    }
  }
  return out;
}

std::vector<std::uint8_t> ReachableFreeCells(const World& world, const GridInfo& g,
                                             double robot_radius_m) {
  std::vector<std::uint8_t> reach(static_cast<size_t>(g.NumCells()), 0);
  const Cell start = g.WorldToCell(world.start);
  if (!g.Contains(start)) return reach;
  const std::vector<float> clearance = WallClearance(world, g);
  // A float distance compared with a double radius: allow float rounding so that a cell at
  // exactly the radius (e.g. 0.25 m from an axis-aligned wall) counts as clear.
  const double tol = 1e-5 * std::max(1.0, robot_radius_m);
  auto clear = [&](int idx) {
    return clearance[idx] > 0.0f && static_cast<double>(clearance[idx]) >= robot_radius_m - tol;
  };
  std::vector<std::uint8_t> blocked(reach.size());
  for (size_t i = 0; i < blocked.size(); ++i) blocked[i] = clear(static_cast<int>(i)) ? 0 : 1;
  // 8-connected, corners included: the coverage metric's denominator has always counted so.
  planning::FloodRuns({blocked.data(), g.width, g.height}, start, planning::Connectivity::kEight,
                      &reach, nullptr);
  return reach;
}

}  // namespace entropy_explorer::world
