#include "entropy_explorer/core/exploration/frontier_selector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/byte_scan.h"
#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::exploration {
ValidationErrors FrontierSelectorConfig::Validate() const {
  ValidationErrors errors;
  if (min_cluster_size < 1) {
    errors.push_back("min_cluster_size = " + std::to_string(min_cluster_size) + " must be >= 1");
  }
  if (!std::isfinite(min_distance_m) || min_distance_m < 0.0) {
    std::ostringstream s;
    s << "min_distance_m = " << min_distance_m << " must be finite and >= 0";
    errors.push_back(s.str());
  }
  for (const std::string& e : search.Validate("search.")) errors.push_back(e);
  return errors;
}

namespace {

// Collects into *members the 8-connected component of frontier cells that holds `seed`, marking
// them in *visited (`stack` is scratch).
void GrowComponent(int seed, const GridInfo& info, const std::vector<std::uint8_t>& frontier,
                   std::vector<std::uint8_t>* visited, std::vector<int>* stack,
                   std::vector<int>* members) {
  const int w = info.width;
  const int h = info.height;
  members->clear();
  (*visited)[seed] = 1;
  stack->push_back(seed);
  while (!stack->empty()) {
    const int i = stack->back();
    stack->pop_back();
    members->push_back(i);
    const int x = i % w;
    const int y = i / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx;
        const int ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int n = ny * w + nx;
        if (!frontier[n] || (*visited)[n]) continue;
        (*visited)[n] = 1;
        stack->push_back(n);
      }
    }
  }
}

// The cluster of `members`: its size, centroid and goal, the eligible member nearest the
// centroid (not blacklisted, not closer than sqrt(min_d2) to the robot, in *reachable unless
// that is null), ties to the lower index.
FrontierCluster ClusterOf(const std::vector<int>& members, const GridInfo& info, const Vec2& robot,
                          double min_d2, const std::vector<std::uint8_t>& blacklisted,
                          const std::vector<std::uint8_t>* reachable) {
  const int w = info.width;
  FrontierCluster cluster;
  cluster.size = static_cast<int>(members.size());
  // The centroid in integer cell sums, so that equidistant cells tie exactly and the lower
  // index wins: |n c - sum|^2 orders cells like their distance to the centroid.
  const long n = static_cast<long>(members.size());
  long sx = 0;
  long sy = 0;
  for (int i : members) {
    sx += i % w;
    sy += i / w;
  }
  cluster.centroid = info.origin + Vec2((static_cast<double>(sx) / n + 0.5) * info.resolution_m,
                                        (static_cast<double>(sy) / n + 0.5) * info.resolution_m);
  long best_d2 = std::numeric_limits<long>::max();
  int best_index = -1;
  for (int i : members) {
    if (blacklisted[i] || (reachable != nullptr && !(*reachable)[i])) continue;
    if ((info.CellCenter(info.CellOfIndex(i)) - robot).squaredNorm() < min_d2) continue;
    const long ex = n * (i % w) - sx;
    const long ey = n * (i / w) - sy;
    const long d2 = ex * ex + ey * ey;
    if (d2 < best_d2) {  // members come in no index order: ties need the index check
      best_d2 = d2;
      best_index = i;
    } else if (d2 == best_d2 && i < best_index) {
      best_index = i;
    }
  }
  if (best_index >= 0) {
    cluster.has_goal = true;
    cluster.goal_cell = info.CellOfIndex(best_index);
  }
  return cluster;
}

// A cluster's goal with the straight-line distance between cell centres from the start, a
// lower bound of the A* path length.
struct Option {
  double bound;
  int index;
  int cluster;
};

// The goals of the clusters that have one, by bound (ties to the lower cell index).
std::vector<Option> GoalsByBound(const std::vector<FrontierCluster>& clusters, const GridInfo& info,
                                 const Cell& start) {
  std::vector<Option> options;
  const Vec2 start_center = info.CellCenter(start);
  for (size_t k = 0; k < clusters.size(); ++k) {
    if (!clusters[k].has_goal) continue;
    const Cell g = clusters[k].goal_cell;
    options.push_back(
        {(info.CellCenter(g) - start_center).norm(), info.Index(g), static_cast<int>(k)});
  }
  std::sort(options.begin(), options.end(), [](const Option& a, const Option& b) {
    return a.bound < b.bound || (a.bound == b.bound && a.index < b.index);
  });
  return options;
}

}  // namespace

FrontierSelector::FrontierSelector(const FrontierSelectorConfig& config)
    : SearchingGoalSelector(Validated(config, "FrontierSelectorConfig").search), config_(config) {}

SelectionResult FrontierSelector::Select(const mapping::OccupancyGrid& map,
                                         const planning::PlanningGrid& planning_grid,
                                         const Vec2& robot, const std::vector<Vec2>&) {
  BeginCycle(map, planning_grid);
  const GridInfo& info = map.info();
  clusters_.clear();
  const std::vector<std::uint8_t>& frontier = cache().Frontier(map);
  frontier_ = &frontier;

  SelectionResult result;
  Cell start = Cell::Zero();
  result.status = ResolveStart(planning_grid, robot, config_.search.start_search_radius_m, &start);
  if (result.status != SelectionStatus::kOk) return result;
  const bool prefilter = config_.search.reachability_prefilter;
  const std::vector<std::uint8_t>* reachable =
      prefilter ? &cache().Reachable(planning_grid, start) : nullptr;
  blacklisted_.assign(static_cast<size_t>(info.NumCells()), 0);
  blacklist().Rasterize(info, config_.search.blacklist_radius_m, &blacklisted_);
  const double min_d2 = config_.min_distance_m * config_.min_distance_m;

  // 8-connected components of the frontier mask, seeded in index order. The mask is scanned
  // eight cells at a time (frontier cells are few); visited_ is all zero between cycles: the
  // cells marked in it are cleared again below.
  const int n = info.NumCells();
  visited_.resize(static_cast<size_t>(n), 0);
  std::vector<int> stack;
  std::vector<int> members;
  visited_cells_.clear();
  const std::uint8_t* f = frontier.data();
  for (int seed = FirstNonZero(f, 0, n); seed < n; seed = FirstNonZero(f, seed + 1, n)) {
    if (visited_[seed]) continue;
    GrowComponent(seed, info, frontier, &visited_, &stack, &members);
    visited_cells_.insert(visited_cells_.end(), members.begin(), members.end());
    if (static_cast<int>(members.size()) < config_.min_cluster_size) continue;
    clusters_.push_back(ClusterOf(members, info, robot, min_d2, blacklisted_, reachable));
  }
  for (int i : visited_cells_) visited_[static_cast<size_t>(i)] = 0;

  const std::vector<Option> options = GoalsByBound(clusters_, info, start);
  result.candidates = static_cast<int>(options.size());
  if (options.empty()) {
    result.status = SelectionStatus::kNoCandidates;
    result.stop_reason = StopReason::kNoCandidates;
    return result;
  }

  double best_length = std::numeric_limits<double>::infinity();
  int best_cluster = -1;
  for (const Option& o : options) {
    if (o.bound >= best_length) break;
    if (result.plans_tried >= config_.search.max_plans_per_cycle) break;
    std::optional<planning::PlanResult> plan =
        TryCandidate(map, planning_grid, start, clusters_[o.cluster].goal_cell, &result);
    if (plan && plan->raw_length_m < best_length) {
      best_length = plan->raw_length_m;
      best_cluster = o.cluster;
      result.plan = std::move(*plan);
    }
  }
  if (best_cluster < 0) {
    result.status = SelectionStatus::kNoReachableCandidate;
    return result;
  }
  const FrontierCluster& chosen = clusters_[best_cluster];
  result.status = SelectionStatus::kOk;
  result.goal_cell = chosen.goal_cell;
  result.goal = info.CellCenter(chosen.goal_cell);
  result.cluster_size = chosen.size;
  result.terms.distance_m = best_length;
  result.terms.score = -best_length;
  return result;
}

}  // namespace entropy_explorer::exploration
