#include "entropy_explorer/core/planning/rrt_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/path_smoothing.h"

namespace entropy_explorer::planning {

namespace {

template <typename T>
std::string Describe(const char* field, const T& value, const char* requirement) {
  return entropy_explorer::Describe(std::string("RrtConfig.") + field, value, requirement);
}

}  // namespace

ValidationErrors RrtConfig::Validate() const {
  ValidationErrors errors;
  if (!(goal_bias >= 0.0 && goal_bias <= 1.0)) {
    errors.push_back(Describe("goal_bias", goal_bias, "in [0, 1]"));
  }
  if (!std::isfinite(step_m) || step_m <= 0.0) {
    errors.push_back(Describe("step_m", step_m, "finite and > 0"));
  }
  if (max_iterations <= 0) errors.push_back(Describe("max_iterations", max_iterations, "> 0"));
  return errors;
}

RrtPlanner::RrtPlanner(const RrtConfig& config)
    : config_(config), rng_(DeriveSeed(config.seed, "rrt")) {
  const ValidationErrors errors = config_.Validate();
  ThrowIfErrors(errors, "invalid RrtConfig:");
}

bool RrtPlanner::EdgeFree(const PlanningGrid& grid, const Vec2& a, const Vec2& b) const {
  const double spacing = 0.5 * grid.info.resolution_m;
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  for (int i = 0; i <= steps; ++i) {
    const Vec2 p = a + (b - a) * (static_cast<double>(i) / steps);
    if (grid.IsBlocked(grid.info.WorldToCell(p))) return false;
  }
  return true;
}

PlanResult RrtPlanner::Plan(const PlanningGrid& grid, const Cell& start, const Cell& goal) {
  PlanResult result;
  result.status = CheckEndpoints(grid, start, goal);
  if (result.status != PlanStatus::kOk) return result;
  return PlanWorld(grid, grid.info.CellCenter(start), grid.info.CellCenter(goal));
}

PlanResult RrtPlanner::PlanWorld(const PlanningGrid& grid, const Vec2& start, const Vec2& goal) {
  const ValidationErrors grid_errors = grid.Validate();
  ThrowIfErrors(grid_errors, "RRT: invalid PlanningGrid:");
  PlanResult result;
  const GridInfo& info = grid.info;
  if (!start.allFinite() || !info.Contains(info.WorldToCell(start))) {
    result.status = PlanStatus::kStartOutside;
    return result;
  }
  if (!goal.allFinite() || !info.Contains(info.WorldToCell(goal))) {
    result.status = PlanStatus::kGoalOutside;
    return result;
  }
  const Cell start_cell = info.WorldToCell(start);
  const Cell goal_cell = info.WorldToCell(goal);
  result.status = CheckEndpoints(grid, start_cell, goal_cell);
  if (result.status != PlanStatus::kOk) return result;
  if (!Reachable(grid, start_cell, goal_cell)) {
    result.status = PlanStatus::kNoPath;
    return result;
  }

  std::vector<Vec2> nodes = {start};
  std::vector<int> parent = {-1};
  int goal_node = -1;
  if (EdgeFree(grid, start, goal) && (goal - start).norm() <= config_.step_m) {
    nodes.push_back(goal);
    parent.push_back(0);
    goal_node = 1;
  }
  const Vec2 extent(info.width * info.resolution_m, info.height * info.resolution_m);
  long iterations = 0;
  while (goal_node < 0 && iterations < config_.max_iterations) {
    ++iterations;
    Vec2 sample;
    if (NormalSampler::Uniform(rng_) < config_.goal_bias) {
      sample = goal;
    } else {
      const double ux = NormalSampler::Uniform(rng_);
      const double uy = NormalSampler::Uniform(rng_);
      sample = info.origin + Vec2(ux * extent.x(), uy * extent.y());
    }
    int nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const double d2 = (nodes[i] - sample).squaredNorm();
      if (d2 < best) {
        best = d2;
        nearest = static_cast<int>(i);
      }
    }
    const double distance = std::sqrt(best);
    if (distance <= 0.0) continue;
    const Vec2 from = nodes[nearest];
    const Vec2 to =
        distance <= config_.step_m ? sample : from + (sample - from) * (config_.step_m / distance);
    if (!EdgeFree(grid, from, to)) continue;
    nodes.push_back(to);
    parent.push_back(nearest);
    const int added = static_cast<int>(nodes.size()) - 1;
    if (to == goal) {
      goal_node = added;
    } else if ((goal - to).norm() <= config_.step_m && EdgeFree(grid, to, goal)) {
      nodes.push_back(goal);
      parent.push_back(added);
      goal_node = added + 1;
    }
  }
  result.expansions = iterations;
  if (goal_node < 0) {
    result.status = PlanStatus::kIterationLimit;
    return result;
  }
  std::vector<Vec2> raw;
  for (int i = goal_node; i >= 0; i = parent[i]) raw.push_back(nodes[i]);
  std::reverse(raw.begin(), raw.end());
  for (const Vec2& p : raw) result.cells.push_back(info.WorldToCell(p));
  result.raw_length_m = PolylineLength(raw);
  result.cost = result.raw_length_m;
  if (config_.smooth) {
    for (int i : ShortcutPointIndices(grid, raw)) result.path_m.push_back(raw[i]);
  } else {
    result.path_m = raw;
  }
  result.length_m = PolylineLength(result.path_m);
  result.status = PlanStatus::kOk;
  return result;
}

}  // namespace entropy_explorer::planning
