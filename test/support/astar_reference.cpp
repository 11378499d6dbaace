#include "support/astar_reference.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <tuple>
#include <utility>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/planning/grid_moves.h"
#include "entropy_explorer/core/planning/path_smoothing.h"

namespace entropy_explorer::planning {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kOctileDiagonalExtra = kSqrt2 - 1.0;

void ThrowIfInvalid(const PlanningGrid& grid) {
  ThrowIfErrors(grid.Validate(), "A*: invalid PlanningGrid:");
}

// The octile distance: the 8-connected length between two cells in open space.
double Octile(int dx, int dy, double resolution) {
  const int ax = std::abs(dx);
  const int ay = std::abs(dy);
  return resolution * (std::max(ax, ay) + kOctileDiagonalExtra * std::min(ax, ay));
}

// Length through the cell centres of an 8-connected cell path.
double CellPathLength(const std::vector<Cell>& cells, double resolution) {
  long straight = 0;
  long diagonal = 0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const Cell d = (cells[i] - cells[i - 1]).abs();
    if (d.x() == 1 && d.y() == 1) {
      ++diagonal;
    } else {
      ++straight;
    }
  }
  return resolution * (static_cast<double>(straight) + kSqrt2 * static_cast<double>(diagonal));
}

// Fills path_m (the cell centres), length_m and raw_length_m of a successful result.
void FinishPath(const PlanningGrid& grid, PlanResult* result) {
  result->status = PlanStatus::kOk;
  result->raw_length_m = CellPathLength(result->cells, grid.info.resolution_m);
  result->path_m.clear();
  for (const Cell& c : result->cells) result->path_m.push_back(grid.info.CellCenter(c));
  result->length_m = PolylineLength(result->path_m);
}

}  // namespace

PlanResult AStarReference::Plan(const PlanningGrid& grid, const Cell& start,
                                const Cell& goal) const {
  ThrowIfInvalid(grid);
  PlanResult result;
  result.status = CheckEndpoints(grid, start, goal);
  if (result.status != PlanStatus::kOk) return result;

  const GridInfo& info = grid.info;
  const double resolution = info.resolution_m;
  const int n = info.NumCells();
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<bool> closed(n, false);
  using Entry = std::tuple<double, double, int>;  // f, -g, index: smallest first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int start_index = info.Index(start);
  const int goal_index = info.Index(goal);
  g[start_index] = 0.0;
  open.emplace(Octile(goal.x() - start.x(), goal.y() - start.y(), resolution), -0.0, start_index);
  long expansions = 0;
  bool found = false;
  bool limit = false;
  while (!open.empty()) {
    const auto [f, negative_g, index] = open.top();
    open.pop();
    if (closed[index]) continue;
    closed[index] = true;
    ++expansions;
    if (index == goal_index) {
      found = true;
      break;
    }
    if (expansions >= max_expansions_) {
      limit = true;
      break;
    }
    ForEachMove(grid, info.CellOfIndex(index), [&](int k, const Cell& next, int next_index) {
      if (closed[next_index]) return;
      double g_next = g[index] + (IsDiagonalMove(k) ? resolution * kSqrt2 : resolution);
      if (!grid.extra_cost.empty()) g_next += grid.extra_cost[next_index];
      if (g_next < g[next_index]) {
        g[next_index] = g_next;
        parent[next_index] = index;
        open.emplace(g_next + Octile(goal.x() - next.x(), goal.y() - next.y(), resolution), -g_next,
                     next_index);
      }
    });
  }
  result.expansions = expansions;
  if (!found) {
    result.status = limit ? PlanStatus::kIterationLimit : PlanStatus::kNoPath;
    return result;
  }
  for (int index = goal_index; index != -1; index = parent[index]) {
    result.cells.push_back(info.CellOfIndex(index));
  }
  std::reverse(result.cells.begin(), result.cells.end());
  result.cost = g[goal_index];
  FinishPath(grid, &result);
  return result;
}

void AStarReference::PathLengths(const PlanningGrid& grid, const Cell& start,
                                 std::vector<double>* length) const {
  ThrowIfInvalid(grid);
  const GridInfo& info = grid.info;
  length->assign(static_cast<std::size_t>(info.NumCells()),
                 std::numeric_limits<double>::infinity());
  if (grid.IsBlocked(start)) return;
  const double resolution = info.resolution_m;
  using Entry = std::pair<double, int>;  // length, index: smallest first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  (*length)[info.Index(start)] = 0.0;
  open.emplace(0.0, info.Index(start));
  while (!open.empty()) {
    const auto [d, index] = open.top();
    open.pop();
    if (d > (*length)[index]) continue;
    ForEachMove(grid, info.CellOfIndex(index), [&](int k, const Cell&, int next_index) {
      double d_next = d + (IsDiagonalMove(k) ? resolution * kSqrt2 : resolution);
      if (!grid.extra_cost.empty()) d_next += grid.extra_cost[next_index];
      if (d_next < (*length)[next_index]) {
        (*length)[next_index] = d_next;
        open.emplace(d_next, next_index);
      }
    });
  }
}

}  // namespace entropy_explorer::planning
