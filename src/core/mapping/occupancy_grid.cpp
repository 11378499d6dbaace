#include "entropy_explorer/core/mapping/occupancy_grid.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/mapping/bresenham.h"

namespace entropy_explorer::mapping {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
constexpr double kMaxAbs = OccupancyGridConfig::kMaxAbsLogOdds;
constexpr double kBinsPerUnit = 128.0;
constexpr double kFixedScale = 4294967296.0;  // 2^32

/// The source of row stamps, shared by every grid in the process (nodelets run grids on
/// several threads). 64 bits do not wrap.
std::atomic<uint64_t> next_row_stamp{1};

uint64_t NewRowStamp() { return next_row_stamp.fetch_add(1, std::memory_order_relaxed); }

double ProbabilityOf(double l) { return 1.0 - 1.0 / (1.0 + std::exp(l)); }

double EntropyOf(double l) {
  // Written with the smaller probability q = P(|L| side) to avoid cancellation: H is even in L.
  const double a = std::abs(l);
  const double q = 1.0 / (1.0 + std::exp(a));
  const double p = 1.0 - q;
  return (q > 0.0 ? -q * std::log(q) : 0.0) - p * std::log(p);
}

/// Inverse of a monotone function on [lo, hi] by bisection: the x where f(x) == y.
template <typename F>
double Solve(F f, double y, double lo, double hi, bool increasing) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if ((f(mid) < y) == increasing) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

/// Exact count of ascending thresholds t with t <= x for x in [lo, hi], from a table of counts
/// at bin edges: the bins (1/128 wide) are narrower than the gap between any two thresholds
/// used here (>= 0.03 in L), so at most one threshold lies inside a bin and one comparison
/// finishes the count.
class StepLookup {
 public:
  StepLookup(std::vector<double> thresholds, double lo, double hi)
      : thresholds_(std::move(thresholds)), lo_(lo) {
    const int bins = static_cast<int>(std::ceil((hi - lo) * kBinsPerUnit)) + 1;
    base_.resize(static_cast<size_t>(bins));
    int count = 0;
    for (int b = 0; b < bins; ++b) {
      const double edge = lo + b / kBinsPerUnit;
      while (count < static_cast<int>(thresholds_.size()) && thresholds_[count] <= edge) ++count;
      base_[b] = static_cast<int8_t>(count);
    }
    // A sentinel so that the one comparison never reads past the end.
    thresholds_.push_back(std::numeric_limits<double>::infinity());
  }

  int Count(double x) const {
    int b = static_cast<int>((x - lo_) * kBinsPerUnit);
    b = std::clamp(b, 0, static_cast<int>(base_.size()) - 1);
    const int count = base_[b];
    return count + (thresholds_[count] <= x ? 1 : 0);
  }

 private:
  std::vector<double> thresholds_;
  double lo_;
  std::vector<int8_t> base_;
};

/// round(100 P(L)) = number of k in 0..99 with P(L) >= (k + 0.5) / 100.
const StepLookup& OccupancyLevels() {
  static const StepLookup lookup = [] {
    std::vector<double> t;
    for (int k = 0; k < 100; ++k) {
      const double p = (k + 0.5) / 100.0;
      t.push_back(std::log(p / (1.0 - p)));
    }
    return StepLookup(std::move(t), -kMaxAbs, kMaxAbs);
  }();
  return lookup;
}

/// round(100 H(L) / ln 2) = number of k in 0..99 with H >= (k + 0.5) / 100 * ln 2, i.e. with
/// |L| <= a_k; counted as thresholds -a_k <= -|L| (ascending in k).
const StepLookup& EntropyLevels() {
  static const StepLookup lookup = [] {
    std::vector<double> t;
    for (int k = 0; k < 100; ++k) {
      const double h = (k + 0.5) / 100.0 * kLn2;
      t.push_back(-Solve(EntropyOf, h, 0.0, kMaxAbs, false));
    }
    return StepLookup(std::move(t), -kMaxAbs, 0.0);
  }();
  return lookup;
}

/// H(|L|) / ln 2 * 2^32 at |L| = i / kBinsPerUnit, for linear interpolation.
const std::vector<double>& EntropyFixedTable() {
  static const std::vector<double> table = [] {
    std::vector<double> v(static_cast<size_t>(kMaxAbs * kBinsPerUnit) + 2);
    for (size_t i = 0; i < v.size(); ++i) {
      v[i] = EntropyOf(static_cast<double>(i) / kBinsPerUnit) / kLn2 * kFixedScale;
    }
    return v;
  }();
  return table;
}

uint64_t EntropyFixed(float l) {
  const std::vector<double>& table = EntropyFixedTable();
  const double x = std::abs(static_cast<double>(l)) * kBinsPerUnit;
  const size_t i = std::min(static_cast<size_t>(x), table.size() - 2);
  const double frac = x - static_cast<double>(i);
  return static_cast<uint64_t>(std::llround(table[i] + frac * (table[i + 1] - table[i])));
}

int8_t OccupancyLevel(float l) {
  return l == 0.0f ? int8_t{-1}
                   : static_cast<int8_t>(OccupancyLevels().Count(static_cast<double>(l)));
}

int8_t EntropyLevel(float l) {
  return static_cast<int8_t>(EntropyLevels().Count(-std::abs(static_cast<double>(l))));
}

}  // namespace

ValidationErrors OccupancyGridConfig::Validate() const {
  ValidationErrors errors;
  if (!std::isfinite(l_free) || l_free >= 0.0) {
    errors.push_back("l_free must be finite and < 0, got " + Num(l_free));
  }
  if (!std::isfinite(l_occ) || l_occ <= 0.0) {
    errors.push_back("l_occ must be finite and > 0, got " + Num(l_occ));
  }
  if (!std::isfinite(l_min) || l_min >= 0.0 || l_min < -kMaxAbsLogOdds) {
    errors.push_back("l_min must be in [-" + Num(kMaxAbsLogOdds) + ", 0), got " + Num(l_min));
  }
  if (!std::isfinite(l_max) || l_max <= 0.0 || l_max > kMaxAbsLogOdds) {
    errors.push_back("l_max must be in (0, " + Num(kMaxAbsLogOdds) + "], got " + Num(l_max));
  }
  return errors;
}

OccupancyGrid::OccupancyGrid(const GridInfo& info, const OccupancyGridConfig& config)
    : info_(info), config_(config) {
  std::string problems;
  for (const std::string& e : config.Validate()) problems += "\n  " + e;
  if (info.width <= 0 || info.height <= 0) {
    problems += "\n  grid must have width and height > 0, got " + std::to_string(info.width) +
                " x " + std::to_string(info.height);
  } else if (static_cast<int64_t>(info.width) * info.height > kMaxCells) {
    problems += "\n  grid of " + std::to_string(info.width) + " x " +
                std::to_string(info.height) + " cells exceeds the budget of " +
                std::to_string(kMaxCells);
  }
  if (!std::isfinite(info.resolution_m) || info.resolution_m <= 0.0) {
    problems += "\n  resolution_m must be finite and > 0, got " + Num(info.resolution_m);
  }
  if (!info.origin.allFinite()) problems += "\n  grid origin must be finite";
  if (!problems.empty()) throw std::invalid_argument("invalid OccupancyGrid:" + problems);

  l_free_ = static_cast<float>(config.l_free);
  l_occ_ = static_cast<float>(config.l_occ);
  l_min_ = static_cast<float>(config.l_min);
  l_max_ = static_cast<float>(config.l_max);
  const size_t n = static_cast<size_t>(info.NumCells());
  log_odds_.assign(n, 0.0f);
  entropy_level_.assign(n, EntropyLevel(0.0f));
  occupancy_level_.assign(n, OccupancyLevel(0.0f));
  touch_mark_.assign(n, 0);
  entropy_sum_fixed_ = EntropyFixed(0.0f) * n;
  StampAllRows();
}

void OccupancyGrid::StampAllRows() {
  row_stamps_.resize(static_cast<size_t>(info_.height));
  for (uint64_t& stamp : row_stamps_) stamp = NewRowStamp();
}

GridInfo OccupancyGrid::GridForBounds(const Vec2& min, const Vec2& max, double margin_m,
                                      double resolution_m) {
  // Tolerance so that bounds on an exact multiple of the resolution do not gain a cell from
  // floating-point noise in the division.
  constexpr double kEps = 1e-9;
  if (!min.allFinite() || !max.allFinite() || !std::isfinite(margin_m) || margin_m < 0.0 ||
      !std::isfinite(resolution_m) || resolution_m <= 0.0 || max.x() < min.x() ||
      max.y() < min.y()) {
    return GridInfo{0, 0, resolution_m, Vec2::Zero()};
  }
  const Vec2 lo = (min.array() - margin_m) / resolution_m;
  const Vec2 hi = (max.array() + margin_m) / resolution_m;
  const double w = std::ceil(hi.x() - kEps) - std::floor(lo.x() + kEps);
  const double h = std::ceil(hi.y() - kEps) - std::floor(lo.y() + kEps);
  if (!(w * h <= static_cast<double>(kMaxCells)) || std::abs(lo.x()) > 1e9 ||
      std::abs(lo.y()) > 1e9) {
    return GridInfo{0, 0, resolution_m, Vec2::Zero()};
  }
  GridInfo info;
  info.resolution_m = resolution_m;
  info.width = std::max(1, static_cast<int>(w));
  info.height = std::max(1, static_cast<int>(h));
  info.origin = Vec2(std::floor(lo.x() + kEps) * resolution_m,
                     std::floor(lo.y() + kEps) * resolution_m);
  return info;
}

void OccupancyGrid::Write(int index, int y, float value, uint64_t stamp) {
  const float old = log_odds_[index];
  row_stamps_[static_cast<size_t>(y)] = stamp;
  entropy_sum_fixed_ += EntropyFixed(value);
  entropy_sum_fixed_ -= EntropyFixed(old);
  log_odds_[index] = value;
  entropy_level_[index] = EntropyLevel(value);
  occupancy_level_[index] = OccupancyLevel(value);
}

ScanIntegrationStats OccupancyGrid::IntegrateScan(const ScanView& scan,
                                                  std::vector<int>* touched_cells) {
  ScanIntegrationStats stats;
  if (touched_cells != nullptr) touched_cells->clear();
  // A ray longer than this many cells could overflow the cell arithmetic.
  constexpr double kMaxRayCells = 1 << 28;
  if (!scan.origin.allFinite() || !std::isfinite(scan.angle_min_rad) ||
      !std::isfinite(scan.angle_increment_rad) || !std::isfinite(scan.range_min_m) ||
      !std::isfinite(scan.range_max_m) || scan.range_min_m < 0.0 ||
      scan.range_max_m <= scan.range_min_m || scan.count < 0 ||
      (scan.count > 0 && scan.ranges == nullptr) ||
      scan.range_max_m / info_.resolution_m > kMaxRayCells) {
    stats.status = ScanStatus::kInvalidScan;
    return stats;
  }
  const Vec2 rel = (scan.origin - info_.origin) / info_.resolution_m;
  if (!(rel.x() >= 0.0 && rel.y() >= 0.0 && rel.x() < info_.width && rel.y() < info_.height)) {
    stats.status = ScanStatus::kOriginOutsideGrid;
    return stats;
  }
  const Cell origin_cell = info_.WorldToCell(scan.origin);
  if (!info_.Contains(origin_cell)) {
    stats.status = ScanStatus::kOriginOutsideGrid;
    return stats;
  }
  // One stamp for every row this call changes: no consumer reads the stamps meanwhile.
  const uint64_t stamp = NewRowStamp();

  for (int i = 0; i < scan.count; ++i) {
    double r = scan.ranges[i];
    bool hit = true;
    if (std::isnan(r) || r == -std::numeric_limits<double>::infinity()) {
      ++stats.rays_skipped;
      continue;
    }
    if (r >= scan.range_max_m) {
      hit = false;
      r = scan.range_max_m;
    } else if (r < scan.range_min_m) {
      ++stats.rays_skipped;
      continue;
    }
    const double angle = scan.angle_min_rad + i * scan.angle_increment_rad;
    const Vec2 end = scan.origin + r * Vec2(std::cos(angle), std::sin(angle));
    const Cell end_cell = info_.WorldToCell(end);
    if (hit) {
      ++stats.rays_hit;
    } else {
      ++stats.rays_no_return;
    }
    const bool reached = TraceLine(origin_cell, end_cell, [&](const Cell& c) {
      if (!info_.Contains(c)) return false;
      const int index = info_.Index(c);
      const float delta = (hit && (c == end_cell).all()) ? l_occ_ : l_free_;
      const float old = log_odds_[index];
      const float value = std::min(std::max(old + delta, l_min_), l_max_);
      ++stats.cells_updated;
      if (value != old) {
        Write(index, c.y(), value, stamp);
        if (touched_cells != nullptr && touch_mark_[index] == 0) {
          touch_mark_[index] = 1;
          touched_cells->push_back(index);
        }
      }
      return true;
    });
    if (!reached) ++stats.rays_clipped;
  }
  if (touched_cells != nullptr) {
    for (int index : *touched_cells) touch_mark_[index] = 0;
  }
  return stats;
}

bool OccupancyGrid::GrowToContain(const Vec2& min, const Vec2& max, double slack_m) {
  if (!min.allFinite() || !max.allFinite() || !std::isfinite(slack_m) || slack_m < 0.0 ||
      max.x() < min.x() || max.y() < min.y()) {
    return false;
  }
  const double res = info_.resolution_m;
  const Vec2 lo = (min - info_.origin) / res;
  const Vec2 hi = (max - info_.origin) / res;
  const double slack = std::ceil(slack_m / res);
  // New bounds in cells of the current grid, [x0, x1) x [y0, y1).
  double x0 = 0.0, y0 = 0.0, x1 = info_.width, y1 = info_.height;
  if (std::floor(lo.x()) < x0) x0 = std::floor(lo.x()) - slack;
  if (std::floor(lo.y()) < y0) y0 = std::floor(lo.y()) - slack;
  if (std::floor(hi.x()) + 1.0 > x1) x1 = std::floor(hi.x()) + 1.0 + slack;
  if (std::floor(hi.y()) + 1.0 > y1) y1 = std::floor(hi.y()) + 1.0 + slack;
  if (x0 == 0.0 && y0 == 0.0 && x1 == info_.width && y1 == info_.height) return true;
  if ((x1 - x0) * (y1 - y0) > static_cast<double>(kMaxCells)) return false;

  GridInfo grown = info_;
  grown.width = static_cast<int>(x1 - x0);
  grown.height = static_cast<int>(y1 - y0);
  const int dx = static_cast<int>(-x0);
  const int dy = static_cast<int>(-y0);
  grown.origin = info_.origin - Vec2(dx * res, dy * res);
  const size_t n = static_cast<size_t>(grown.NumCells());
  std::vector<float> values(n, 0.0f);
  std::vector<int8_t> levels(n, EntropyLevel(0.0f));
  std::vector<int8_t> occupancy(n, OccupancyLevel(0.0f));
  for (int y = 0; y < info_.height; ++y) {
    const size_t src = static_cast<size_t>(y) * info_.width;
    const size_t dst = static_cast<size_t>(y + dy) * grown.width + dx;
    std::copy_n(log_odds_.begin() + src, info_.width, values.begin() + dst);
    std::copy_n(entropy_level_.begin() + src, info_.width, levels.begin() + dst);
    std::copy_n(occupancy_level_.begin() + src, info_.width, occupancy.begin() + dst);
  }
  entropy_sum_fixed_ += EntropyFixed(0.0f) * (n - log_odds_.size());
  info_ = grown;
  log_odds_ = std::move(values);
  entropy_level_ = std::move(levels);
  occupancy_level_ = std::move(occupancy);
  touch_mark_.assign(n, 0);
  StampAllRows();
  return true;
}

float OccupancyGrid::LogOdds(const Cell& cell) const {
  return info_.Contains(cell) ? log_odds_[info_.Index(cell)] : 0.0f;
}

double OccupancyGrid::Probability(const Cell& cell) const { return ProbabilityOf(LogOdds(cell)); }

double OccupancyGrid::Entropy(const Cell& cell) const { return EntropyOf(LogOdds(cell)); }

void OccupancyGrid::SetLogOdds(const Cell& cell, float log_odds) {
  if (!info_.Contains(cell) || std::isnan(log_odds)) return;
  const int index = info_.Index(cell);
  const float value = std::min(std::max(log_odds, l_min_), l_max_);
  if (std::memcmp(&value, &log_odds_[static_cast<size_t>(index)], sizeof(value)) == 0) return;
  Write(index, cell.y(), value, NewRowStamp());
}

double OccupancyGrid::NormalizedEntropy() const {
  return static_cast<double>(entropy_sum_fixed_) / kFixedScale /
         static_cast<double>(log_odds_.size());
}

void OccupancyGrid::ToOccupancy(std::vector<int8_t>* data) const { *data = occupancy_level_; }

void OccupancyGrid::EntropyLayer(std::vector<int8_t>* data) const { *data = entropy_level_; }

double OccupancyGrid::Coverage(const std::vector<uint8_t>& true_reachable_free) const {
  if (true_reachable_free.size() != log_odds_.size()) return std::nan("");
  size_t reachable = 0;
  size_t observed = 0;
  for (size_t i = 0; i < log_odds_.size(); ++i) {
    if (true_reachable_free[i] != 0) {
      ++reachable;
      if (log_odds_[i] != 0.0f) ++observed;
    }
  }
  if (reachable == 0) return std::nan("");
  return static_cast<double>(observed) / static_cast<double>(reachable);
}

size_t OccupancyGrid::MemoryUsage() const {
  return log_odds_.capacity() * sizeof(float) + entropy_level_.capacity() +
         occupancy_level_.capacity() + touch_mark_.capacity() +
         row_stamps_.capacity() * sizeof(uint64_t) + sizeof(*this);
}

}  // namespace entropy_explorer::mapping
