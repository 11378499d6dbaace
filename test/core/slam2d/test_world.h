#pragma once

// Synthetic worlds for the slam2d tests: wall segments, scans ray cast against them from a
// known pose, and maps built from such scans. Walls lie on cell centres of a 0.05 m grid (the
// SLAM resolution) so that a return on a wall falls in one known cell.

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/localization/likelihood_field.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/sim/segment_index.h"
#include "entropy_explorer/core/slam2d/scan_matcher.h"
#include "entropy_explorer/core/slam2d/se2.h"
#include "entropy_explorer/core/slam2d/slam_2d.h"

namespace entropy_explorer::slam2d::testing {

constexpr double kResolution = 0.05;
constexpr double kDeg = M_PI / 180.0;

/// v moved onto the centre of its 0.05 m cell (origins are multiples of the resolution).
inline double OnCentre(double v) { return std::floor(v / kResolution) * kResolution + 0.025; }

inline Segment Wall(double x0, double y0, double x1, double y1) {
  return Segment{Vec2(OnCentre(x0), OnCentre(y0)), Vec2(OnCentre(x1), OnCentre(y1))};
}

/// A 10 m x 8 m room (x in [-5, 5], y in [-4, 4]) with features that break its symmetries: a
/// pillar, an L-shaped wall, a diagonal wall cutting one corner and a notch in the north wall.
inline std::vector<Segment> RoomWalls() {
  std::vector<Segment> w = {
      // Outer walls; the north wall has a 1 m wide, 0.5 m deep notch at x in [1, 2].
      Wall(-5, -4, 5, -4), Wall(5, -4, 5, 2.5), Wall(5, 2.5, 3.5, 4), Wall(3.5, 4, 2, 4),
      Wall(2, 4, 2, 4.5), Wall(2, 4.5, 1, 4.5), Wall(1, 4.5, 1, 4), Wall(1, 4, -5, 4),
      Wall(-5, 4, -5, -4),
      // Pillar 0.6 m x 1 m.
      Wall(1.5, -1.5, 2.1, -1.5), Wall(2.1, -1.5, 2.1, -0.5), Wall(2.1, -0.5, 1.5, -0.5),
      Wall(1.5, -0.5, 1.5, -1.5),
      // L-shaped wall in the west half.
      Wall(-3, 1, -3, 2.5), Wall(-3, 1, -1.8, 1)};
  return w;
}

/// Two parallel walls 2 m apart along x, 60 m long: from its middle no end is in range.
inline std::vector<Segment> CorridorWalls() { return {Wall(-30, -1, 30, -1), Wall(-30, 1, 30, 1)}; }

/// A scanner at the robot's origin: `beams` rays over a full turn from -pi.
struct ScanGeometry {
  int beams = 360;
  double angle_min_rad = -M_PI;
  double max_range_m = 10.0;
  double angle_increment() const { return 2.0 * M_PI / beams; }
};

/// Ranges seen from `pose` (+Inf without a wall within range), plus Gaussian noise of
/// `noise_m` when `rng` is given.
inline std::vector<float> CastRanges(const sim::SegmentIndex& walls, const Pose2& pose,
                                     const Vec2& laser_origin, const ScanGeometry& g,
                                     double noise_m = 0.0, std::mt19937_64* rng = nullptr) {
  NormalSampler normal;
  std::vector<float> ranges(g.beams);
  const Vec2 origin = Transform(pose, laser_origin);
  for (int i = 0; i < g.beams; ++i) {
    const double a = pose.yaw + g.angle_min_rad + i * g.angle_increment();
    const auto hit = walls.CastRay(origin, Vec2(std::cos(a), std::sin(a)), g.max_range_m);
    double r = hit ? *hit : std::numeric_limits<double>::infinity();
    if (hit && rng) r += noise_m * normal(*rng);
    ranges[i] = static_cast<float>(r);
  }
  return ranges;
}

/// The returns of CastRanges as points in the robot's frame.
inline PointCloud2 CastPoints(const sim::SegmentIndex& walls, const Pose2& pose,
                              const ScanGeometry& g, double noise_m = 0.0,
                              std::mt19937_64* rng = nullptr) {
  const std::vector<float> ranges = CastRanges(walls, pose, Vec2::Zero(), g, noise_m, rng);
  PointCloud2 points;
  for (int i = 0; i < g.beams; ++i) {
    if (!std::isfinite(ranges[i])) continue;
    const double a = g.angle_min_rad + i * g.angle_increment();
    points.push_back(ranges[i] * Vec2(std::cos(a), std::sin(a)));
  }
  return points;
}

/// Integrates the scan seen from `pose` into `grid` (map-frame ray angles, as Slam2d does).
inline void IntegrateAt(const sim::SegmentIndex& walls, const Pose2& pose, const ScanGeometry& g,
                        mapping::OccupancyGrid* grid, std::vector<int>* touched = nullptr) {
  const std::vector<float> ranges = CastRanges(walls, pose, Vec2::Zero(), g);
  mapping::ScanView view;
  view.origin = pose.position();
  view.angle_min_rad = pose.yaw + g.angle_min_rad;
  view.angle_increment_rad = g.angle_increment();
  view.ranges = ranges.data();
  view.count = g.beams;
  view.range_min_m = 0.05;
  view.range_max_m = g.max_range_m;
  grid->IntegrateScan(view, touched);
}

/// Poses spread over the room from which its map is built.
inline std::vector<Pose2> RoomMappingPoses() {
  return {{0.0, 0.0, 0.0},  {-3.5, -2.5, 0.5}, {3.5, -2.8, 2.0}, {3.8, 1.5, -2.5},
          {-1.0, 2.8, 1.0}, {-4.0, 3.0, -1.0}, {0.5, -3.0, 3.0}, {-2.0, -0.5, -0.3}};
}

/// The occupancy grid of `walls` seen from `poses` (noise-free scans), on a 0.05 m grid
/// covering `lo`..`hi` plus 1 m.
inline mapping::OccupancyGrid MapFrom(const sim::SegmentIndex& walls,
                                      const std::vector<Pose2>& poses, const ScanGeometry& g,
                                      const Vec2& lo, const Vec2& hi) {
  mapping::OccupancyGrid grid(mapping::OccupancyGrid::GridForBounds(lo, hi, 1.0, kResolution));
  for (const Pose2& p : poses) IntegrateAt(walls, p, g, &grid);
  return grid;
}

/// The score grid of `grid` through the likelihood field Slam2d scores submaps with.
inline ScoreGrid ScoreOf(const mapping::OccupancyGrid& grid) {
  localization::LikelihoodField field(Slam2dConfig::SlamFieldDefaults());
  field.Update(grid, nullptr);
  ScoreGrid score;
  std::vector<float> last_table;
  UpdateScoreGrid(field, &last_table, &score);
  return score;
}

}  // namespace entropy_explorer::slam2d::testing
