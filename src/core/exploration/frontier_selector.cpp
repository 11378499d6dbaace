#include "entropy_explorer/core/exploration/frontier_selector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace entropy_explorer::exploration {
namespace {

const FrontierSelectorConfig& Checked(const FrontierSelectorConfig& config) {
  const ValidationErrors errors = config.Validate();
  if (!errors.empty()) {
    std::string message = "FrontierSelectorConfig is invalid:";
    for (const std::string& e : errors) message += "\n  " + e;
    throw std::invalid_argument(message);
  }
  return config;
}

}  // namespace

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

void FrontierMask(const mapping::OccupancyGrid& map, std::vector<std::uint8_t>* mask) {
  const GridInfo& info = map.info();
  const std::vector<float>& l = map.log_odds();
  cv::Mat unknown(info.height, info.width, CV_8UC1);
  for (int y = 0; y < info.height; ++y) {
    const float* row = l.data() + static_cast<size_t>(y) * info.width;
    std::uint8_t* u = unknown.ptr<std::uint8_t>(y);
    for (int x = 0; x < info.width; ++x) u[x] = row[x] == 0.0f ? 1 : 0;
  }
  // 3x3 dilation = "some 8-neighbour (or the cell) is unknown"; the constant border of
  // cv::dilate is the minimum, so outside the grid counts as not unknown.
  cv::Mat near_unknown;
  cv::dilate(unknown, near_unknown, cv::Mat());
  mask->resize(static_cast<size_t>(info.NumCells()));
  for (int y = 0; y < info.height; ++y) {
    const float* row = l.data() + static_cast<size_t>(y) * info.width;
    const std::uint8_t* n = near_unknown.ptr<std::uint8_t>(y);
    std::uint8_t* out = mask->data() + static_cast<size_t>(y) * info.width;
    for (int x = 0; x < info.width; ++x) out[x] = (row[x] < 0.0f && n[x]) ? 1 : 0;
  }
}

FrontierSelector::FrontierSelector(const FrontierSelectorConfig& config)
    : config_(Checked(config)), planner_(config.search.astar) {}

void FrontierSelector::Blacklist(const Vec2& goal) {
  blacklist_.Add(goal, cycle_, config_.search.blacklist_duration_cycles);
}

SelectionResult FrontierSelector::Select(const mapping::OccupancyGrid& map,
                                         const planning::PlanningGrid& planning_grid,
                                         const Vec2& robot, const std::vector<Vec2>&) {
  RequireMatchingGrids(map, planning_grid, "FrontierSelector");
  const GridInfo& info = map.info();
  blacklist_.Expire(cycle_);
  ++cycle_;
  clusters_.clear();
  FrontierMask(map, &frontier_);

  SelectionResult result;
  Cell start = Cell::Zero();
  result.status = ResolveStart(planning_grid, robot, config_.search.start_search_radius_m, &start);
  if (result.status != SelectionStatus::kOk) return result;
  const bool prefilter = config_.search.reachability_prefilter;
  if (prefilter) ReachableCells(planning_grid, start, &reachable_);
  blacklisted_.assign(static_cast<size_t>(info.NumCells()), 0);
  blacklist_.Rasterize(info, config_.search.blacklist_radius_m, &blacklisted_);
  const double min_d2 = config_.min_distance_m * config_.min_distance_m;

  // 8-connected components of the frontier mask, seeded in index order.
  const int w = info.width;
  const int h = info.height;
  visited_.assign(static_cast<size_t>(info.NumCells()), 0);
  std::vector<int> stack;
  std::vector<int> members;
  for (int seed = 0; seed < info.NumCells(); ++seed) {
    if (!frontier_[seed] || visited_[seed]) continue;
    members.clear();
    visited_[seed] = 1;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      members.push_back(i);
      const int x = i % w;
      const int y = i / w;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx;
          const int ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const int n = ny * w + nx;
          if (!frontier_[n] || visited_[n]) continue;
          visited_[n] = 1;
          stack.push_back(n);
        }
      }
    }
    if (static_cast<int>(members.size()) < config_.min_cluster_size) continue;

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
      if (blacklisted_[i] || (prefilter && !reachable_[i])) continue;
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
    clusters_.push_back(cluster);
  }

  // Straight-line distance between cell centres is a lower bound of the A* path length.
  struct Option {
    double bound;
    int index;
    int cluster;
  };
  std::vector<Option> options;
  const Vec2 start_center = info.CellCenter(start);
  for (size_t k = 0; k < clusters_.size(); ++k) {
    if (!clusters_[k].has_goal) continue;
    const Cell g = clusters_[k].goal_cell;
    options.push_back(
        {(info.CellCenter(g) - start_center).norm(), info.Index(g), static_cast<int>(k)});
  }
  result.candidates = static_cast<int>(options.size());
  if (options.empty()) {
    result.status = SelectionStatus::kNoCandidates;
    result.stop_reason = StopReason::kNoCandidates;
    return result;
  }
  std::sort(options.begin(), options.end(), [](const Option& a, const Option& b) {
    return a.bound < b.bound || (a.bound == b.bound && a.index < b.index);
  });

  const double radius = config_.search.blacklist_radius_m;
  double best_length = std::numeric_limits<double>::infinity();
  int best_cluster = -1;
  for (const Option& o : options) {
    if (o.bound >= best_length) break;
    if (result.plans_tried >= config_.search.max_plans_per_cycle) break;
    const FrontierCluster& cluster = clusters_[o.cluster];
    const Vec2 goal = info.CellCenter(cluster.goal_cell);
    if (result.blacklisted > 0 && blacklist_.Contains(goal, radius)) continue;
    ++result.plans_tried;
    planning::PlanResult plan = planner_.Plan(planning_grid, start, cluster.goal_cell);
    if (!plan.ok()) {
      blacklist_.Add(goal, cycle_, config_.search.blacklist_duration_cycles);
      ++result.blacklisted;
      continue;
    }
    if (plan.raw_length_m < best_length) {
      best_length = plan.raw_length_m;
      best_cluster = o.cluster;
      result.plan = std::move(plan);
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
