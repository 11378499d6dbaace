#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::planning {

/// The grid a planner plans on. Cells are row-major as in GridInfo; cells outside the grid are
/// blocked.
struct PlanningGrid {
  GridInfo info;
  /// 1 = the robot's centre may not be in this cell (obstacle grown by the robot's size).
  std::vector<std::uint8_t> blocked;
  /// Optional additive cost, metres, charged when a path enters the cell (e.g. an unknown-cell
  /// penalty); >= 0. Empty = none.
  std::vector<float> extra_cost;
  /// Optional soft band: 1 = free, but within the soft margin of an obstacle (charged
  /// InflationConfig::soft_cost_m in extra_cost). Path smoothing does not cut through it.
  /// Empty = none.
  std::vector<std::uint8_t> soft;

  bool IsBlocked(const Cell& c) const { return !info.Contains(c) || blocked[info.Index(c)] != 0; }
  bool IsSoft(const Cell& c) const {
    return !soft.empty() && info.Contains(c) && soft[info.Index(c)] != 0;
  }
  /// Empty when the vectors match info (blocked has NumCells() entries, extra_cost none or
  /// NumCells() finite values >= 0, resolution > 0); otherwise every problem found.
  ValidationErrors Validate() const;
};

struct InflationConfig {
  double robot_radius_m = 0.1;
  double margin_m = 0.2;           ///< clearance kept beyond the robot radius
  double occupied_threshold = 0.5; ///< a cell is an obstacle when P(occupied) > this
  double unknown_penalty = 0.0;    ///< extra cost, metres, per unknown cell entered; 0 = none
  /// A soft band beyond the blocked disc: free cells within robot_radius_m + margin_m +
  /// soft_margin_m of an obstacle cost soft_cost_m (metres) more to enter, so paths keep to the
  /// middle of a corridor but still pass a door the hard margin alone would leave open by one
  /// cell. 0 = no band.
  double soft_margin_m = 0.0;
  double soft_cost_m = 0.0;
  /// Narrow passages: when nothing can be planned (or no frontier is reachable) on this grid, the
  /// planner and the exploration try again on the grid of Narrow(): blocked only within
  /// robot_radius_m + narrow_margin_m, and the rest of the usual disc a soft band costing
  /// narrow_soft_cost_m per cell, so such a path keeps the usual clearance wherever it can and
  /// squeezes only through the door the usual margin closed. -1 = off; else in [0, margin_m).
  double narrow_margin_m = -1.0;
  double narrow_soft_cost_m = 0.5;

  /// The radius, metres, up to which an obstacle changes the grid (blocked or soft).
  double OuterRadiusM() const { return robot_radius_m + margin_m + soft_margin_m; }
  bool HasSoftBand() const { return soft_margin_m > 0.0; }
  bool HasExtraCost() const { return unknown_penalty > 0.0 || (HasSoftBand() && soft_cost_m > 0.0); }
  bool HasNarrow() const { return narrow_margin_m >= 0.0; }
  /// The narrow-passage grid's config (requires HasNarrow()): margin narrow_margin_m, a soft band
  /// out to this config's outer radius at max(soft_cost_m, narrow_soft_cost_m), no narrow of its
  /// own.
  InflationConfig Narrow() const;
  ValidationErrors Validate() const;
};

/// Builds the planning grid from an occupancy probability grid (SPEC section 6 "A*"):
/// a cell is an obstacle when P > occupied_threshold; every cell whose centre lies within
/// robot_radius_m + margin_m of an obstacle cell's centre is blocked (exact Euclidean disc,
/// stamped once per horizontal run of obstacle cells). Unknown cells (known == 0) are free, as
/// in the report; with unknown_penalty > 0 they carry that extra cost. NaN probabilities count
/// as unknown.
/// `known` may be empty, meaning every cell is known.
/// Throws std::invalid_argument when the config is invalid or the vector sizes do not match
/// `info`.
PlanningGrid BuildPlanningGrid(const GridInfo& info, const std::vector<float>& probability,
                               const std::vector<std::uint8_t>& known,
                               const InflationConfig& config);

/// The same grid from masks: `obstacle` (1 = obstacle, info.NumCells() entries) and `unknown`
/// (1 = unknown, charged unknown_penalty; empty = none unknown). Throws std::invalid_argument
/// as BuildPlanningGrid does.
PlanningGrid BuildPlanningGridFromMasks(const GridInfo& info,
                                        const std::vector<std::uint8_t>& obstacle,
                                        const std::vector<std::uint8_t>& unknown,
                                        const InflationConfig& config);

/// Recomputes rows y0..y1 (inclusive, clipped to the grid) of `grid` from the masks, exactly as
/// BuildPlanningGridFromMasks computes them, for a grid built by it with the same config: after
/// the masks changed only in rows r0..r1, rebuilding rows r0 - reach .. r1 + reach (reach =
/// config.OuterRadiusM() / resolution_m, rounded up) gives the full
/// build's grid. Throws
/// std::invalid_argument as BuildPlanningGridFromMasks does, or when the grid's vectors do not
/// match its GridInfo and the config.
void RebuildPlanningGridRows(const std::vector<std::uint8_t>& obstacle,
                             const std::vector<std::uint8_t>& unknown,
                             const InflationConfig& config, int y0, int y1, PlanningGrid* grid);

}  // namespace entropy_explorer::planning
