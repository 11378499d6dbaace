#include "entropy_explorer/core/localization/likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/mapping/bresenham.h"

namespace entropy_explorer::localization {
namespace {

void Bad(ValidationErrors* errors, const std::string& field, double value,
         const std::string& rule) {
  std::ostringstream out;
  out << "lidar." << field << " = " << value << ": " << rule;
  errors->push_back(out.str());
}

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

ValidationErrors LikelihoodFieldConfig::Validate() const {
  ValidationErrors e;
  if (!(Finite(sigma_hit_m) && sigma_hit_m > 0.0)) Bad(&e, "sigma_hit_m", sigma_hit_m, "must be > 0");
  if (!(Finite(z_hit) && z_hit >= 0.0)) Bad(&e, "z_hit", z_hit, "must be >= 0");
  if (!(Finite(z_rand) && z_rand > 0.0)) Bad(&e, "z_rand", z_rand, "must be > 0");
  if (!(Finite(z_max_m) && z_max_m > 0.0)) Bad(&e, "z_max_m", z_max_m, "must be > 0");
  if (!(Finite(max_distance_m) && max_distance_m > 0.0 && max_distance_m <= 10.0))
    Bad(&e, "max_distance_m", max_distance_m, "must be in (0, 10]");
  if (!(Finite(known_log_odds) && known_log_odds > 0.0))
    Bad(&e, "known_log_odds", known_log_odds, "must be > 0");
  if (!(Finite(occupied_log_odds) && occupied_log_odds >= known_log_odds))
    Bad(&e, "occupied_log_odds", occupied_log_odds, "must be >= known_log_odds");
  if (!(Finite(unknown_distance_m) && unknown_distance_m >= 0.0))
    Bad(&e, "unknown_distance_m", unknown_distance_m, "must be >= 0");
  if (!(Finite(frontier_radius_m) && frontier_radius_m >= 0.0 && frontier_radius_m <= 1.0))
    Bad(&e, "frontier_radius_m", frontier_radius_m, "must be in [0, 1]");
  if (obstacle_hits < 0 || obstacle_hits > mapping::HitCounts::kMaxCount)
    Bad(&e, "obstacle_hits", obstacle_hits, "must be in [0, 65535]");
  if (min_obstacle_cells < 0) Bad(&e, "min_obstacle_cells", min_obstacle_cells, "must be >= 0");
  if (beams < 1) Bad(&e, "beams", beams, "must be >= 1");
  if (!(Finite(beam_weight) && beam_weight > 0.0 && beam_weight <= 1.0))
    Bad(&e, "beam_weight", beam_weight, "must be in (0, 1]");
  return e;
}

BeamEndpoints SelectBeams(const mapping::ScanView& scan, int beams) {
  BeamEndpoints out;
  if (scan.ranges == nullptr || scan.count <= 0 || beams <= 0) return out;
  const int take = std::min(beams, scan.count);
  out.x.reserve(take);
  out.y.reserve(take);
  for (int k = 0; k < take; ++k) {
    const int i = static_cast<int>(static_cast<int64_t>(k) * scan.count / take);
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min_m || r >= scan.range_max_m) continue;
    const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
    out.x.push_back(r * std::cos(a));
    out.y.push_back(r * std::sin(a));
  }
  return out;
}

LikelihoodField::LikelihoodField(const LikelihoodFieldConfig& config)
    : config_(Validated(config, "LikelihoodFieldConfig")) {
  occupied_threshold_ = static_cast<float>(config.occupied_log_odds);
  known_threshold_ = static_cast<float>(config.known_log_odds);
  unknown_value_ = static_cast<float>(LogLikelihoodAt(config.unknown_distance_m));
}

double LikelihoodField::LogLikelihoodAt(double distance_m) const {
  const double d = std::min(distance_m, config_.max_distance_m);
  const double s = config_.sigma_hit_m;
  const double gauss = std::exp(-0.5 * d * d / (s * s)) / (std::sqrt(2.0 * M_PI) * s);
  return std::log(config_.z_hit * gauss + config_.z_rand / config_.z_max_m);
}

float LikelihoodField::TableValue(int index) const {
  return known_[index] ? static_cast<float>(LogLikelihoodAt(distance_m_[index])) : unknown_value_;
}

bool LikelihoodField::ObstacleAt(const std::vector<float>& log_odds,
                                 const mapping::HitCounts* hits, int i) const {
  if (config_.obstacle_hits == 0) return log_odds[i] >= occupied_threshold_;
  // Both kinds of evidence must agree: a cell the rays have made known free is no obstacle
  // for a few endpoints (those of a filter that lost track, which would otherwise redraw the
  // map to fit its wrong pose within two steps).
  return hits->counts()[static_cast<std::size_t>(i)] >= config_.obstacle_hits &&
         log_odds[i] > -known_threshold_;
}

bool LikelihoodField::KnownAt(const std::vector<float>& log_odds, bool obstacle, int i) const {
  return obstacle || log_odds[i] >= occupied_threshold_ || log_odds[i] <= -known_threshold_;
}

std::uint8_t LikelihoodField::FrontierState(const std::vector<float>& log_odds,
                                            const mapping::HitCounts* hits, bool obstacle,
                                            int i) const {
  const bool counted = hits != nullptr && hits->counts()[static_cast<std::size_t>(i)] > 0;
  const bool touched = log_odds[i] != 0.0f || counted;
  const bool known_free = !obstacle && log_odds[i] <= -known_threshold_;
  return static_cast<std::uint8_t>((touched ? kTouched : 0) | (known_free ? kKnownFree : 0));
}

void LikelihoodField::Rebuild(const mapping::OccupancyGrid& grid,
                              const mapping::HitCounts* hits) {
  info_ = grid.info();
  const int n = info_.NumCells();
  const std::vector<float>& l = grid.log_odds();
  free_mask_.assign(n, 255);
  known_.assign(n, 0);
  frontier_state_.assign(n, 0);
  distance_m_.assign(n, static_cast<float>(config_.max_distance_m));
  table_.assign(n, unknown_value_);
  obstacle_cells_ = 0;
  for (int i = 0; i < n; ++i) {
    const bool obstacle = ObstacleAt(l, hits, i);
    if (obstacle) {
      free_mask_[i] = 0;
      ++obstacle_cells_;
    }
    known_[i] = KnownAt(l, obstacle, i);
    frontier_state_[i] = FrontierState(l, hits, obstacle, i);
  }
  if (config_.fill_ray_gaps) {
    for (int i = 0; i < n; ++i) known_[i] = known_[i] || RayGap(i);
  }
  if (n > 0) RecomputeWindow(0, 0, info_.width, info_.height);
  initialised_ = true;
}

void LikelihoodField::RecomputeWindow(int x0, int y0, int x1, int y1) {
  const int cap = static_cast<int>(std::ceil(config_.max_distance_m / info_.resolution_m));
  const int sx0 = std::max(0, x0 - cap), sy0 = std::max(0, y0 - cap);
  const int sx1 = std::min(info_.width, x1 + cap), sy1 = std::min(info_.height, y1 + cap);
  const cv::Mat mask(info_.height, info_.width, CV_8U, free_mask_.data());
  cv::Mat dist;
  cv::distanceTransform(mask(cv::Rect(sx0, sy0, sx1 - sx0, sy1 - sy0)), dist, cv::DIST_L2,
                        cv::DIST_MASK_PRECISE, CV_32F);
  const float res = static_cast<float>(info_.resolution_m);
  const float max_d = static_cast<float>(config_.max_distance_m);
  for (int y = y0; y < y1; ++y) {
    const float* row = dist.ptr<float>(y - sy0);
    for (int x = x0; x < x1; ++x) {
      const int index = y * info_.width + x;
      distance_m_[index] = std::min(row[x - sx0] * res, max_d);
      table_[index] = TableValue(index);
    }
  }
}

void LikelihoodField::Update(const mapping::OccupancyGrid& grid,
                             const std::vector<int>* touched_cells,
                             const mapping::HitCounts* hits) {
  if (config_.obstacle_hits > 0 && (hits == nullptr || !(hits->info() == grid.info()))) {
    throw std::invalid_argument(
        "LikelihoodField::Update: lidar.obstacle_hits > 0 needs the endpoint counts of the "
        "grid (HitCounts on the same GridInfo)");
  }
  if (!initialised_ || touched_cells == nullptr || !(grid.info() == info_)) {
    Rebuild(grid, hits);
    return;
  }
  const std::vector<float>& l = grid.log_odds();
  int x0 = info_.width, y0 = info_.height, x1 = -1, y1 = -1;
  state_changed_.clear();
  for (int index : *touched_cells) {
    const bool obstacle = ObstacleAt(l, hits, index);
    const std::uint8_t state = FrontierState(l, hits, obstacle, index);
    if (state != frontier_state_[index]) {
      frontier_state_[index] = state;
      state_changed_.push_back(index);
    }
    if (obstacle != (free_mask_[index] == 0)) {
      free_mask_[index] = obstacle ? 0 : 255;
      obstacle_cells_ += obstacle ? 1 : -1;
      const int x = index % info_.width, y = index / info_.width;
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  }
  // Known states, after every frontier state is new: a ray gap depends on its 4-neighbours.
  auto refresh_known = [&](int index) {
    const bool known = KnownAt(l, free_mask_[index] == 0, index) ||
                       (config_.fill_ray_gaps && RayGap(index));
    if (known != static_cast<bool>(known_[index])) {
      known_[index] = known;
      table_[index] = TableValue(index);
    }
  };
  for (int index : *touched_cells) refresh_known(index);
  // A ray gap depends on the frontier states within kRayGapCells: only where one changed.
  if (config_.fill_ray_gaps) {
    for (int index : state_changed_) {
      const int x = index % info_.width, y = index / info_.width;
      for (int qy = std::max(0, y - kRayGapCells);
           qy <= std::min(info_.height - 1, y + kRayGapCells); ++qy) {
        for (int qx = std::max(0, x - kRayGapCells);
             qx <= std::min(info_.width - 1, x + kRayGapCells); ++qx) {
          refresh_known(qy * info_.width + qx);
        }
      }
    }
  }
  if (x1 < 0) return;
  const int cap = static_cast<int>(std::ceil(config_.max_distance_m / info_.resolution_m));
  RecomputeWindow(std::max(0, x0 - cap), std::max(0, y0 - cap),
                  std::min(info_.width, x1 + 1 + cap), std::min(info_.height, y1 + 1 + cap));
}

bool LikelihoodField::KnownAt(const Vec2& p) const {
  if (!initialised_) return false;
  const Cell c = info_.WorldToCell(p);
  return info_.Contains(c) && known_[info_.Index(c)];
}

bool LikelihoodField::KnownFreeCell(int x, int y) const {
  const Cell q(x, y);
  return info_.Contains(q) && (frontier_state_[info_.Index(q)] & kKnownFree) != 0;
}

int LikelihoodField::KnownFreeNeighbours(int x, int y) const {
  return KnownFreeCell(x + 1, y) + KnownFreeCell(x - 1, y) + KnownFreeCell(x, y + 1) +
         KnownFreeCell(x, y - 1);
}

bool LikelihoodField::RayGap(int index) const {
  if (frontier_state_[index] & kTouched) return false;
  const int x = index % info_.width, y = index / info_.width;
  // Known free on both sides along one of the four axes, within kRayGapCells each way.
  static constexpr int kAxes[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  for (const auto& a : kAxes) {
    bool plus = false, minus = false;
    for (int k = 1; k <= kRayGapCells && !(plus && minus); ++k) {
      plus = plus || KnownFreeCell(x + k * a[0], y + k * a[1]);
      minus = minus || KnownFreeCell(x - k * a[0], y - k * a[1]);
    }
    if (plus && minus) return true;
  }
  return false;
}

bool LikelihoodField::NearFrontier(const Vec2& p) const {
  if (!initialised_ || config_.frontier_radius_m <= 0.0) return false;
  const int r = static_cast<int>(std::ceil(config_.frontier_radius_m / info_.resolution_m - 1e-9));
  const Cell c = info_.WorldToCell(p);
  for (int y = c.y() - r; y <= c.y() + r; ++y) {
    for (int x = c.x() - r; x <= c.x() + r; ++x) {
      const Cell q(x, y);
      if (info_.Contains(q) && (frontier_state_[info_.Index(q)] & kTouched)) continue;
      // Exactly one known free 4-neighbour: an untouched cell between two known free ones is
      // a gap between rays (at 1.6 m the rays of a 120-beam scan are 0.08 m apart), not the
      // edge of the map.
      if (KnownFreeNeighbours(x, y) == 1) return true;
    }
  }
  return false;
}

double LikelihoodField::Distance(const Cell& c) const {
  if (!initialised_ || !info_.Contains(c)) return config_.max_distance_m;
  return distance_m_[info_.Index(c)];
}

float LikelihoodField::ClampedClearance(double clearance_m) const {
  return static_cast<float>(std::min(clearance_m, config_.max_distance_m));
}

bool LikelihoodField::KnownFreeIndex(int i, float clearance) const {
  return known_[i] && free_mask_[i] != 0 && distance_m_[i] >= clearance;
}

std::vector<int> LikelihoodField::KnownFreeCells(double clearance_m) const {
  std::vector<int> out;
  if (!initialised_) return out;
  const float c = ClampedClearance(clearance_m);
  for (int i = 0; i < info_.NumCells(); ++i) {
    if (KnownFreeIndex(i, c)) out.push_back(i);
  }
  return out;
}

bool LikelihoodField::KnownFreeAt(const Vec2& p, double clearance_m) const {
  if (!initialised_) return false;
  const Cell cell = info_.WorldToCell(p);
  return info_.Contains(cell) && KnownFreeIndex(info_.Index(cell), ClampedClearance(clearance_m));
}

bool LikelihoodField::RayCrossesObstacle(const Vec2& from, const Vec2& to,
                                         double end_margin_m) const {
  if (!initialised_) return false;
  const Vec2 d = to - from;
  const double length = d.norm();
  const double reach = length - end_margin_m;
  if (!(reach > 0.0)) return false;
  const double step = 0.5 * info_.resolution_m;
  const int samples = static_cast<int>(std::ceil(reach / step));
  for (int k = 0; k <= samples; ++k) {
    const double s = std::min(k * step, reach);
    const Cell c = info_.WorldToCell(from + d * (s / length));
    if (!info_.Contains(c)) continue;
    if (free_mask_[info_.Index(c)] == 0) return true;
  }
  return false;
}

bool LikelihoodField::LineOfSightKnownFree(const Vec2& from, const Vec2& to,
                                           double end_margin_m) const {
  if (!initialised_) return false;
  const Vec2 d = to - from;
  const double length = d.norm();
  if (!(length > end_margin_m)) return true;
  const Cell a = info_.WorldToCell(from);
  const Cell b = info_.WorldToCell(from + d * ((length - end_margin_m) / length));
  return mapping::TraceLine(a, b, [this](const Cell& c) {
    return info_.Contains(c) && KnownFreeIndex(info_.Index(c), 0.0f);
  });
}

double LikelihoodField::LogLikelihoodAtPoint(const Vec2& p) const {
  if (!initialised_) return unknown_value_;
  const Cell c = info_.WorldToCell(p);
  return info_.Contains(c) ? table_[info_.Index(c)] : unknown_value_;
}

void LikelihoodField::LogLikelihoods(const double* x, const double* y, int n, double yaw,
                                     const double* yaw_per_pose, const BeamEndpoints& beams,
                                     double* out) const {
  const int m = beams.size();
  if (!initialised_ || m == 0) {
    std::fill(out, out + n, m * config_.beam_weight * static_cast<double>(unknown_value_));
    return;
  }
  const double inv_res = 1.0 / info_.resolution_m;
  const double ox = info_.origin.x(), oy = info_.origin.y();
  const int w = info_.width, h = info_.height;
  const float* table = table_.data();
  const float unknown = unknown_value_;
  const double weight = config_.beam_weight;
  // Endpoints relative to the pose in grid units, rotated once when the heading is shared.
  std::vector<double>& bx = beam_x_;
  std::vector<double>& by = beam_y_;
  bx.resize(m);
  by.resize(m);
  auto rotate = [&](double heading) {
    const double c = std::cos(heading), s = std::sin(heading);
    for (int j = 0; j < m; ++j) {
      bx[j] = (c * beams.x[j] - s * beams.y[j]) * inv_res;
      by[j] = (s * beams.x[j] + c * beams.y[j]) * inv_res;
    }
  };
  if (yaw_per_pose == nullptr) rotate(yaw);
  for (int i = 0; i < n; ++i) {
    if (yaw_per_pose != nullptr) rotate(yaw_per_pose[i]);
    const double px = (x[i] - ox) * inv_res;
    const double py = (y[i] - oy) * inv_res;
    double sum = 0.0;
    for (int j = 0; j < m; ++j) {
      const int cx = static_cast<int>(std::floor(px + bx[j]));
      const int cy = static_cast<int>(std::floor(py + by[j]));
      const bool inside = cx >= 0 && cy >= 0 && cx < w && cy < h;
      sum += inside ? table[cy * w + cx] : unknown;
    }
    out[i] = weight * sum;
  }
}

void LikelihoodField::LogLikelihoodsBruteForce(const double* x, const double* y, int n,
                                               double yaw, const BeamEndpoints& beams,
                                               double* out) const {
  std::vector<Vec2> obstacles;
  for (int i = 0; i < info_.NumCells(); ++i) {
    if (initialised_ && free_mask_[i] == 0) obstacles.push_back(info_.CellCenter(info_.CellOfIndex(i)));
  }
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < beams.size(); ++j) {
      const Vec2 e(x[i] + c * beams.x[j] - s * beams.y[j], y[i] + s * beams.x[j] + c * beams.y[j]);
      const Cell cell = info_.WorldToCell(e);
      if (!initialised_ || !info_.Contains(cell) || !known_[info_.Index(cell)]) {
        sum += unknown_value_;
        continue;
      }
      const Vec2 centre = info_.CellCenter(cell);
      double best = std::numeric_limits<double>::infinity();
      for (const Vec2& o : obstacles) best = std::min(best, (o - centre).squaredNorm());
      sum += LogLikelihoodAt(std::sqrt(best));
    }
    out[i] = config_.beam_weight * sum;
  }
}

}  // namespace entropy_explorer::localization
