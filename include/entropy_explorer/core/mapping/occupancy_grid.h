#pragma once

#include <cmath>

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::mapping {

/// Log-odds increments and limits of the occupancy grid (SPEC section 6, the report's values).
/// Log-odds are dimensionless: L = ln(P / (1 - P)).
struct OccupancyGridConfig {
  double l_free = -0.4;  ///< added to every cell a ray traverses before its endpoint; < 0
  double l_occ = 0.85;   ///< added to the endpoint cell of a ray that returned; > 0
  double l_min = -10.0;  ///< lower clamp; in [-kMaxAbsLogOdds, 0)
  double l_max = 10.0;   ///< upper clamp; in (0, kMaxAbsLogOdds]

  /// Largest accepted |l_min|, |l_max| (P = 1 - 2e-22 already; keeps float and exp() sane).
  static constexpr double kMaxAbsLogOdds = 50.0;

  /// Every problem found, each naming the field and its value; empty when valid.
  ValidationErrors Validate() const;
};

/// One laser scan in the map frame, as a view on caller-owned ranges (not copied; must outlive
/// the call). Ray i points along angle_min_rad + i * angle_increment_rad (map frame: the robot
/// does not rotate, so base_link angles are map angles). Range conventions follow REP 117:
/// NaN = invalid (skipped); +Inf = no return (free ray up to range_max_m); -Inf = too close
/// (skipped); finite values below range_min_m are skipped; finite values >= range_max_m count
/// as no return.
struct ScanView {
  Vec2 origin = Vec2::Zero();  ///< sensor position (the ESTIMATED pose), map frame, m
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;  ///< any sign
  const float* ranges = nullptr;     ///< `count` ranges, m
  int count = 0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
};

/// Calls f(i, end) for every ray i of `scan` that returned (a finite range in [range_min_m,
/// range_max_m)), end = origin + r (cos a, sin a) at the ray's angle a.
template <typename F>
void ForEachReturn(const ScanView& scan, F&& f) {
  if (scan.ranges == nullptr) return;
  for (int i = 0; i < scan.count; ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min_m || r >= scan.range_max_m) continue;
    const double angle = scan.angle_min_rad + i * scan.angle_increment_rad;
    f(i, Vec2(scan.origin + r * Vec2(std::cos(angle), std::sin(angle))));
  }
}

/// Outcome of OccupancyGrid::IntegrateScan.
enum class ScanStatus {
  kOk,
  kInvalidScan,         ///< non-finite origin/angles/limits, range_max <= range_min, count < 0,
                        ///< null ranges, or a range_max longer than the grid can index
  kOriginOutsideGrid,   ///< the sensor origin is not inside the grid: nothing integrated
};

/// Counters of one IntegrateScan call.
struct ScanIntegrationStats {
  ScanStatus status = ScanStatus::kOk;
  int rays_hit = 0;        ///< rays that returned (endpoint cell got l_occ)
  int rays_no_return = 0;  ///< +Inf or >= range_max: free up to range_max
  int rays_skipped = 0;    ///< NaN, -Inf or below range_min
  int rays_clipped = 0;    ///< rays that left the grid before their endpoint
  int cells_updated = 0;   ///< cell updates, counting a cell once per ray that crossed it
};

/// A 2D log-odds occupancy grid (SPEC section 6). Every cell starts at L = 0 (unknown,
/// P = 0.5). For each ray of a scan, the cells Bresenham traverses before the endpoint get
/// l_free, the endpoint cell gets l_occ if the ray returned, else l_free; values are clamped to
/// [l_min, l_max]. A cell is updated at most once per ray (but once by every ray crossing it).
/// Values are stored as float; every update is a float add and clamp, so an OctoMap mirror
/// storing float log-odds can agree bit for bit.
///
/// Derived values are cached per cell on write (the nav_msgs occupancy value, the 0..100
/// entropy level, a running entropy sum), so ToOccupancy(), EntropyLayer() and
/// NormalizedEntropy() cost no exp/log: a copy, or O(1). Memory: 7 bytes per cell and 8 per
/// row.
/// Not thread-safe.
class OccupancyGrid {
 public:
  /// Largest number of cells a grid may have (GridForBounds, the constructor and
  /// GrowToContain refuse more): 25 M cells, e.g. 500 m x 500 m at 0.1 m, ~150 MB.
  static constexpr int64_t kMaxCells = 25'000'000;

  /// Throws std::invalid_argument when `config` is invalid (the message lists every error) or
  /// `info` is empty, has a non-positive/non-finite resolution, a non-finite origin, or more
  /// than kMaxCells cells.
  explicit OccupancyGrid(const GridInfo& info, const OccupancyGridConfig& config = {});

  /// The grid covering [min, max] plus `margin_m` on every side, with its origin on a multiple
  /// of the resolution (so grids of one resolution share cell boundaries, and an OctoMap key
  /// maps to exactly one cell). Returns an empty GridInfo (width = height = 0) when an input is
  /// non-finite, max < min, margin_m < 0, resolution_m <= 0, or the grid would exceed kMaxCells.
  static GridInfo GridForBounds(const Vec2& min, const Vec2& max, double margin_m = 1.0,
                                double resolution_m = 0.1);

  /// Integrates one scan (see ScanView for the range rules). Rays are clipped at the grid edge:
  /// traversal stops at the first cell outside. When `touched_cells` is given it is cleared and
  /// receives the index of every cell whose value changed during this call, each once, in
  /// first-change order (cells already saturated at a clamp limit are not listed).
  ScanIntegrationStats IntegrateScan(const ScanView& scan,
                                     std::vector<int>* touched_cells = nullptr);

  /// Extends the grid so that it contains the box [min, max] (plus `slack_m` on each side that
  /// has to grow, to amortise repeated growth), keeping the resolution, cell alignment and
  /// every value; new cells are unknown. Cell indices change when the origin moves. Returns
  /// false, leaving the grid unchanged, when an input is non-finite, max < min, slack_m < 0, or
  /// the result would exceed kMaxCells; true otherwise (also when nothing had to grow).
  bool GrowToContain(const Vec2& min, const Vec2& max, double slack_m = 0.0);

  /// Log-odds of a cell; 0 (unknown) for cells outside the grid.
  float LogOdds(const Cell& cell) const;
  /// P = 1 - 1 / (1 + e^L); 0.5 outside the grid.
  double Probability(const Cell& cell) const;
  /// Shannon entropy H = -P ln P - (1 - P) ln(1 - P), nats; ln 2 outside the grid.
  double Entropy(const Cell& cell) const;

  /// Overwrites one cell (clamped to [l_min, l_max]); for tests, tools and map loading.
  /// Ignored for cells outside the grid.
  void SetLogOdds(const Cell& cell, float log_odds);

  /// Mean entropy over all cells divided by ln 2: 1 for an unknown map, 0 for a certain one.
  /// O(1): a running sum of per-cell entropies in fixed point, each from a lookup table with
  /// linear interpolation (|error| < 1e-6 per cell).
  double NormalizedEntropy() const;

  /// nav_msgs/OccupancyGrid data (row-major): -1 where L == 0 exactly, else round(100 P).
  void ToOccupancy(std::vector<int8_t>* data) const;
  /// Entropy scaled to 0..100 per cell, round(100 H / ln 2) (100 = unknown), row-major.
  void EntropyLayer(std::vector<int8_t>* data) const;

  /// Share of the true reachable free cells (1 = reachable free, e.g. from
  /// world::ReachableFreeCells on this grid's GridInfo) that the map has observed (L != 0).
  /// Returns NaN when the vector's size is not info().NumCells() or it marks no cell.
  double Coverage(const std::vector<uint8_t>& true_reachable_free) const;

  const GridInfo& info() const { return info_; }
  const OccupancyGridConfig& config() const { return config_; }
  /// Row-major log-odds of every cell.
  const std::vector<float>& log_odds() const { return log_odds_; }
  /// One stamp per row (info().height entries) that changes whenever a value in the row
  /// changes: every change draws a new stamp from one process-wide counter (thread-safe), and
  /// construction and GrowToContain give every row a new one. So when row y of this grid and
  /// row y of a grid with the same GridInfo seen earlier (this one, a copy, or a copy's
  /// source) have equal stamps, they hold the same values: a consumer that keeps the stamps
  /// it last saw finds the changed rows without comparing values. A write that leaves a cell's
  /// bits as they were changes nothing; a row written back to old values may still get a new
  /// stamp (a false "changed", never a missed change).
  const std::vector<uint64_t>& row_stamps() const { return row_stamps_; }
  /// Bytes held by the grid's per-cell arrays.
  size_t MemoryUsage() const;

 private:
  /// Stores `value` in cell `index` of row `y` (with the derived caches) and gives the row
  /// `stamp`.
  void Write(int index, int y, float value, uint64_t stamp);
  void StampAllRows();

  GridInfo info_;
  OccupancyGridConfig config_;
  float l_free_;
  float l_occ_;
  float l_min_;
  float l_max_;
  std::vector<float> log_odds_;
  std::vector<int8_t> entropy_level_;
  std::vector<int8_t> occupancy_level_;
  std::vector<uint64_t> row_stamps_;
  /// Sum over cells of H / ln 2 in units of 2^-32.
  uint64_t entropy_sum_fixed_ = 0;
  /// Per-cell "already listed in touched_cells" flags, all zero between calls.
  std::vector<uint8_t> touch_mark_;
};

}  // namespace entropy_explorer::mapping
