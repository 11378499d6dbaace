#include "entropy_explorer/core/exploration/entropy_gain_selector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/exploration/entropy_layers.h"
#include "entropy_explorer/core/exploration/frontier_selector.h"
#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::exploration {
ValidationErrors EntropyGainSelectorConfig::Validate() const {
  ValidationErrors errors;
  if (!std::isfinite(footprint_radius_m) || footprint_radius_m <= 0.0) {
    errors.push_back(Describe("footprint_radius_m", footprint_radius_m, "finite and > 0"));
  }
  if (!FiniteAtLeast(path_cost_per_m, 0.0)) {
    errors.push_back(Describe("path_cost_per_m", path_cost_per_m, "finite and >= 0"));
  }
  if (!FiniteAtLeast(min_distance_m, 0.0)) {
    errors.push_back(Describe("min_distance_m", min_distance_m, "finite and >= 0"));
  }
  if (min_cluster_size < 1) {
    errors.push_back(Describe("min_cluster_size", min_cluster_size, ">= 1"));
  }
  if (!FiniteAtLeast(commit_radius_m, 0.0)) {
    errors.push_back(Describe("commit_radius_m", commit_radius_m, "finite and >= 0"));
  }
  if (!FiniteAtLeast(commit_bonus, 1.0)) {
    errors.push_back(Describe("commit_bonus", commit_bonus, "finite and >= 1"));
  }
  for (const std::string& e : search.Validate("search.")) errors.push_back(e);
  return errors;
}

EntropyGainSelector::EntropyGainSelector(const EntropyGainSelectorConfig& config)
    : SearchingGoalSelector(Validated(config, "EntropyGainSelectorConfig").search),
      config_(config) {}

SelectionResult EntropyGainSelector::Select(const mapping::OccupancyGrid& map,
                                            const planning::PlanningGrid& planning_grid,
                                            const Vec2& robot, const std::vector<Vec2>&) {
  BeginCycle(map, planning_grid);
  const GridInfo& info = map.info();

  SelectionResult result;
  Cell start = Cell::Zero();
  result.status = ResolveStart(planning_grid, robot, config_.search.start_search_radius_m, &start);
  if (result.status != SelectionStatus::kOk) return result;

  // Entropy of the cells a scan could still reach, and its footprint sums.
  const std::vector<float>& log_odds = map.log_odds();
  open_.info = info;
  open_.blocked.resize(log_odds.size());
  for (size_t i = 0; i < log_odds.size(); ++i) open_.blocked[i] = log_odds[i] > 0.0f ? 1 : 0;
  ReachableCells(open_, start, &observable_);
  entropy_.create(info.height, info.width, CV_32FC1);
  for (int y = 0; y < info.height; ++y) {
    float* e = entropy_.ptr<float>(y);
    const size_t row = static_cast<size_t>(y) * info.width;
    for (int x = 0; x < info.width; ++x) {
      e[x] = observable_[row + x] ? EntropyOfLogOdds(log_odds[row + x]) : 0.0f;
    }
  }
  const int r =
      std::max(1, static_cast<int>(std::lround(config_.footprint_radius_m / info.resolution_m)));
  // Outside the grid counts as nothing to learn (a zero border).
  cv::boxFilter(entropy_, gain_, CV_32F, cv::Size(2 * r + 1, 2 * r + 1), cv::Point(-1, -1), false,
                cv::BORDER_CONSTANT);
  const double full_gain = std::log(2.0) * (2 * r + 1) * (2 * r + 1);

  // Frontier cells in clusters of at least min_cluster_size.
  frontier_ = cache().Frontier(map);
  cv::Mat mask(info.height, info.width, CV_8UC1, frontier_.data());
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);

  planner().PathLengths(planning_grid, start, &path_length_);
  blacklisted_.assign(static_cast<size_t>(info.NumCells()), 0);
  blacklist().Rasterize(info, config_.search.blacklist_radius_m, &blacklisted_);

  struct Option {
    double utility;
    int index;
    double gain;
  };
  std::vector<Option> options;
  const double min_d2 = config_.min_distance_m * config_.min_distance_m;
  const double commit_r2 = config_.commit_radius_m * config_.commit_radius_m;
  for (int y = 0; y < info.height; ++y) {
    const int* label = labels.ptr<int>(y);
    const float* g = gain_.ptr<float>(y);
    for (int x = 0; x < info.width; ++x) {
      const int i = y * info.width + x;
      if (!frontier_[i] || blacklisted_[i] || !std::isfinite(path_length_[i])) continue;
      if (stats.at<int>(label[x], cv::CC_STAT_AREA) < config_.min_cluster_size) continue;
      const Vec2 center = info.CellCenter(Cell(x, y));
      if ((center - robot).squaredNorm() < min_d2) continue;
      double utility = double{g[x]} * std::exp(-config_.path_cost_per_m * path_length_[i]);
      if (has_previous_goal_ && (center - previous_goal_).squaredNorm() <= commit_r2) {
        utility *= config_.commit_bonus;
      }
      options.push_back({utility, i, double{g[x]}});
    }
  }
  result.candidates = static_cast<int>(options.size());
  if (options.empty()) {
    result.status = SelectionStatus::kNoCandidates;
    result.stop_reason = StopReason::kNoCandidates;
    return result;
  }
  std::sort(options.begin(), options.end(), [](const Option& a, const Option& b) {
    return a.utility > b.utility || (a.utility == b.utility && a.index < b.index);
  });

  result.status = SelectionStatus::kNoReachableCandidate;
  for (const Option& o : options) {
    if (result.plans_tried >= config_.search.max_plans_per_cycle) break;
    const Cell cell = info.CellOfIndex(o.index);
    std::optional<planning::PlanResult> plan =
        TryCandidate(map, planning_grid, start, cell, &result);
    if (!plan) continue;
    const Vec2 center = info.CellCenter(cell);
    result.status = SelectionStatus::kOk;
    result.goal_cell = cell;
    result.goal = center;
    result.cluster_size = stats.at<int>(labels.at<int>(cell.y(), cell.x()), cv::CC_STAT_AREA);
    result.terms.gradient = o.gain / full_gain;
    result.terms.distance_m = path_length_[o.index];
    result.terms.score = o.utility;
    result.plan = std::move(*plan);
    has_previous_goal_ = true;
    previous_goal_ = center;
    break;
  }
  return result;
}

}  // namespace entropy_explorer::exploration
