#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/mapping/hit_counts.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::localization {

/// The LiDAR likelihood field model (Probabilistic Robotics, 6.4; amcl's `likelihood_field`),
/// against the robot's own log-odds map (SPEC section 9).
struct LikelihoodFieldConfig {
  /// sigma_hit: standard deviation of a beam endpoint around the nearest obstacle, metres (the
  /// map's cell size and the sensor noise both count).
  double sigma_hit_m = 0.1;
  /// Mixture weights of the hit Gaussian and of the uniform random-return density over
  /// [0, z_max]; both >= 0 and z_rand > 0 (so no endpoint has probability 0).
  double z_hit = 0.9;
  double z_rand = 0.1;
  /// z_max of z_rand / z_max: the sensor's range, metres.
  double z_max_m = 5.0;
  /// Distances are clamped here, metres (beyond it N(d) is below z_rand / z_max anyway); it
  /// also bounds the window an incremental update recomputes.
  double max_distance_m = 0.5;
  /// A cell is an obstacle when its log-odds L >= this (L = 2: P = 0.88, i.e. at least three
  /// hits more than misses with the report's increments). The map is built from the estimate
  /// itself, so weak evidence must not weigh.
  double occupied_log_odds = 2.0;
  /// A cell is known when it is an obstacle or free with L <= -known_log_odds; endpoints on
  /// other cells (unknown, or evidence of a hit too weak to be an obstacle yet) and outside the
  /// grid score as if at `unknown_distance_m` from an obstacle: neither confirmed nor refuted.
  /// (Scoring a fresh wall cell by its distance to the nearest confirmed obstacle would punish
  /// the particles that see the wall where it is.)
  double known_log_odds = 1.0;
  double unknown_distance_m = 0.2;
  /// 0: a cell is an obstacle when L >= occupied_log_odds. N > 0: when at least N scan
  /// endpoints fell in it (Update's `hits`, mapping::HitCounts) and L > -known_log_odds (the
  /// rays have not made it known free: a filter that has just lost track must not redraw its
  /// map in a few steps); the log-odds still tell the known free cells. Rays crossing a wall at
  /// grazing incidence lower the log-odds of its face and never of the cells behind it, so a
  /// log-odds wall is drawn behind its face; endpoint counts stay on the face.
  int obstacle_hits = 0;
  /// Beams whose endpoint, at the estimate, lies within this of a frontier cell (a cell no ray
  /// has touched, next to one known free cell: the edge of the mapped area) are not scored
  /// (Slam's beam selection; the field only answers NearFrontier). Near that edge a particle
  /// lagging behind the robot puts its endpoints on older, established cells, one at the true
  /// pose on cells the scans have only begun to draw, so scoring them favours lag: along a
  /// corridor the estimate fell 0.95 m behind in 37 m while odometry was 0.05 m off. The test
  /// covers a square window of ceil(radius / cell) cells around the endpoint's cell; 0 = off.
  double frontier_radius_m = 0.0;
  /// An untouched cell (see NearFrontier) with known free cells on both sides along a row, a
  /// column or a diagonal, each within 2 cells, is a gap between rays, not unknown ground: with
  /// this on it is known free. At 0.05 m cells the rays of a 120-beam scan leave such gaps from
  /// 1 m out, where an endpoint would otherwise score the unknown value, nearly a hit, and a
  /// filter fed scans that fit nowhere raised no alarm.
  bool fill_ray_gaps = false;
  /// The field is used only once the map holds at least this many obstacle cells.
  int min_obstacle_cells = 100;
  /// Beams scored per scan (evenly spaced over the scan), and the weight of each beam's
  /// log-likelihood (< 1: neighbouring beams are correlated, not independent evidence).
  int beams = 30;
  double beam_weight = 0.3;
  ValidationErrors Validate() const;
};

/// Beam endpoints in the sensor frame, metres: the subsample of one scan that is scored.
struct BeamEndpoints {
  std::vector<double> x;
  std::vector<double> y;
  int size() const { return static_cast<int>(x.size()); }
};

/// Picks `config.beams` evenly spaced rays of a scan (ScanView conventions: angles in the
/// sensor frame, REP 117 ranges) and returns the endpoints of those that returned: +Inf, NaN,
/// -Inf and ranges outside [range_min, range_max) carry no information here and are skipped.
BeamEndpoints SelectBeams(const mapping::ScanView& scan, int beams);

/// The per-cell log-likelihood table log(z_hit N(d; 0, sigma_hit^2) + z_rand / z_max) of a
/// log-odds map, d the Euclidean distance from the cell's centre to the nearest obstacle cell's
/// centre (cv::distanceTransform, exact L2, clamped at max_distance_m). Update() keeps it up to
/// date: only cells whose obstacle or known state changed are looked at, and the distance
/// transform is recomputed on their bounding box grown by max_distance (from the obstacles in
/// that window grown once more), which equals a full transform because clamped distances only
/// depend on obstacles within max_distance. Not thread-safe.
class LikelihoodField {
 public:
  /// Throws std::invalid_argument listing every problem when `config` does not validate.
  explicit LikelihoodField(const LikelihoodFieldConfig& config);

  /// Brings the field up to `grid`. `touched_cells` are the cells changed since the last
  /// call (OccupancyGrid::IntegrateScan's list); nullptr, a first call or a grid whose
  /// GridInfo changed (growth) rebuild everything.
  /// `hits` are the endpoint counts on grid.info() (required when obstacle_hits > 0, else
  /// ignored); `touched_cells` must then also list the cells whose count changed. Throws
  /// std::invalid_argument when obstacle_hits > 0 and `hits` is missing or on another grid.
  void Update(const mapping::OccupancyGrid& grid, const std::vector<int>* touched_cells,
              const mapping::HitCounts* hits = nullptr);

  /// True once the map holds min_obstacle_cells obstacle cells.
  bool Active() const { return obstacle_cells_ >= config_.min_obstacle_cells; }
  int obstacle_cells() const { return obstacle_cells_; }

  /// out[i] = beam_weight * sum over beams of the cell table at the endpoint of pose i
  /// (x[i], y[i], yaw: the same heading for every pose, or yaw_per_pose[i] when given).
  /// Poses are in the map frame; `beams` in the sensor frame, which is the pose's frame.
  void LogLikelihoods(const double* x, const double* y, int n, double yaw,
                      const double* yaw_per_pose, const BeamEndpoints& beams,
                      double* out) const;

  /// The same sum computed without the table: for each endpoint, a brute-force search over
  /// every obstacle cell of the last Update's grid. The reference for tests and benchmarks.
  void LogLikelihoodsBruteForce(const double* x, const double* y, int n, double yaw,
                                const BeamEndpoints& beams, double* out) const;

  /// Log-likelihood of one endpoint at clamped distance d, metres (the table's formula).
  double LogLikelihoodAt(double distance_m) const;
  /// The table value at a map-frame point (unknown value outside the grid).
  double LogLikelihoodAtPoint(const Vec2& p) const;
  /// The per-beam log-likelihood of an endpoint on an unknown cell (before beam_weight).
  float unknown_value() const { return unknown_value_; }
  /// True when the point lies on a known cell of the field's grid.
  bool KnownAt(const Vec2& p) const;
  /// True when a frontier cell (no ray has touched it: log-odds exactly 0 and no endpoint
  /// counted; and exactly one of its 4-neighbours is known free, L <= -known_log_odds and no
  /// obstacle: with two or more it is a gap between rays) lies within
  /// config().frontier_radius_m of the point's cell (see there). Cells outside the grid count as
  /// untouched and never as known free. False when frontier_radius_m is 0 or before Update.
  bool NearFrontier(const Vec2& p) const;
  /// True when a point of the segment from `from` to `to` that lies more than `end_margin_m`
  /// before `to` falls in an obstacle cell of the field: a beam that would have to see through a
  /// mapped wall to end where it does. Sampled every half cell, up to that point; cells outside
  /// the grid block nothing. False before Update or when the segment is not longer than the
  /// margin.
  bool RayCrossesObstacle(const Vec2& from, const Vec2& to, double end_margin_m) const;
  /// True when every cell mapping::TraceLine visits from the cell of `from` to the cell of the
  /// point `end_margin_m` before `to` is a known free cell of the field (known, no obstacle): a
  /// line of sight the map has seen clear. Cells outside the grid are not known free. True when
  /// the segment is not longer than the margin; false before Update.
  bool LineOfSightKnownFree(const Vec2& from, const Vec2& to, double end_margin_m) const;
  /// Clamped distance from cell `c`'s centre to the nearest obstacle, metres
  /// (max_distance_m outside the grid or without obstacles in range).
  double Distance(const Cell& c) const;

  /// Indices of the known cells that are no obstacle and at least `clearance_m` from every
  /// obstacle (clearances beyond max_distance_m count as max_distance_m).
  std::vector<int> KnownFreeCells(double clearance_m) const;
  /// True when the point lies on a cell KnownFreeCells(clearance_m) would list.
  bool KnownFreeAt(const Vec2& p, double clearance_m) const;

  const GridInfo& info() const { return info_; }
  const LikelihoodFieldConfig& config() const { return config_; }
  /// The per-cell log-likelihood table, row-major on info() (empty before the first Update);
  /// the scan matcher of slam2d reads it directly.
  const std::vector<float>& table() const { return table_; }

 private:
  /// min(clearance_m, max_distance_m), the clearance KnownFreeCells and KnownFreeAt compare with.
  float ClampedClearance(double clearance_m) const;
  /// Cell index i's obstacle and known states under the config's rules.
  bool ObstacleAt(const std::vector<float>& log_odds, const mapping::HitCounts* hits,
                  int i) const;
  bool KnownAt(const std::vector<float>& log_odds, bool obstacle, int i) const;
  std::uint8_t FrontierState(const std::vector<float>& log_odds, const mapping::HitCounts* hits,
                             bool obstacle, int i) const;
  /// Cell (x, y) is in the grid and known free (kKnownFree).
  bool KnownFreeCell(int x, int y) const;
  /// Known free 4-neighbours of cell (x, y) (cells outside the grid are none).
  int KnownFreeNeighbours(int x, int y) const;
  /// Cell index i is an untouched cell between known free ones (fill_ray_gaps).
  bool RayGap(int index) const;
  /// Cell index i is known, no obstacle and at least `clearance` from every obstacle.
  bool KnownFreeIndex(int i, float clearance) const;
  void Rebuild(const mapping::OccupancyGrid& grid, const mapping::HitCounts* hits);
  /// Recomputes distances and table in cells [x0, x1) x [y0, y1) from the obstacle mask.
  void RecomputeWindow(int x0, int y0, int x1, int y1);
  float TableValue(int index) const;

  LikelihoodFieldConfig config_;
  GridInfo info_;
  bool initialised_ = false;
  float occupied_threshold_;
  float known_threshold_;
  float unknown_value_;
  /// 0 where an obstacle is, 255 elsewhere (cv::distanceTransform's input convention).
  std::vector<std::uint8_t> free_mask_;
  std::vector<std::uint8_t> known_;
  /// Per cell: kTouched (log-odds not 0 or an endpoint counted) | kKnownFree.
  static constexpr std::uint8_t kTouched = 1, kKnownFree = 2;
  /// How far a ray gap's known free sides may be, cells.
  static constexpr int kRayGapCells = 2;
  std::vector<std::uint8_t> frontier_state_;
  std::vector<float> distance_m_;
  std::vector<float> table_;
  int obstacle_cells_ = 0;
  /// Scratch of Update: the touched cells whose frontier state changed.
  std::vector<int> state_changed_;
  /// Scratch of LogLikelihoods: the rotated endpoints in cells (no allocation per call).
  mutable std::vector<double> beam_x_;
  mutable std::vector<double> beam_y_;
};

}  // namespace entropy_explorer::localization
