#pragma once

#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::planning {

/// True when the straight segment between the centres of cells `a` and `b` touches no blocked
/// cell. Conservative supercover traversal: every cell the closed segment meets is checked,
/// including both neighbours where it passes exactly through a cell corner, so a segment that
/// clips the corner of a blocked cell counts as blocked. Cells outside the grid are blocked.
bool LineOfSight(const PlanningGrid& grid, const Cell& a, const Cell& b);

/// Continuous version for arbitrary points (map frame, metres): true when the closed segment ab
/// touches no blocked cell, by a grid traversal that checks both side cells wherever the
/// segment passes a cell corner (its two edge crossings within 1e-9 of the segment parameter). False for non-finite points.
bool SegmentClear(const PlanningGrid& grid, const Vec2& a, const Vec2& b);

/// Greedy line-of-sight shortcutting (SPEC section 6): from each kept point jump to the farthest
/// later point with LineOfSight(); consecutive points are always kept. On a grid with a soft
/// band a shortcut must also touch no more soft cells than the cells it replaces. Returns the
/// indices of the kept points of `cells` (first and last included; empty for an empty input).
std::vector<int> ShortcutIndices(const PlanningGrid& grid, const std::vector<Cell>& cells);

/// The same greedy shortcutting for arbitrary points, with SegmentClear().
std::vector<int> ShortcutPointIndices(const PlanningGrid& grid, const std::vector<Vec2>& points);

/// Length of a polyline, metres.
double PolylineLength(const std::vector<Vec2>& points);

}  // namespace entropy_explorer::planning
