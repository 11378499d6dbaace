#include "entropy_explorer/core/exploration/planning_grid_cache.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace entropy_explorer::exploration {

namespace {

// Obstacle (L > logit(occupied_threshold)) and, with an unknown penalty, unknown (L == 0) masks
// of cells [begin, end) of `log_odds`; the masks have their sizes already (unknown may be
// empty).
void MasksOfCells(const std::vector<float>& log_odds, const planning::InflationConfig& inflation,
                  size_t begin, size_t end, std::vector<std::uint8_t>* obstacle,
                  std::vector<std::uint8_t>* unknown) {
  // P > occupied_threshold  <=>  L > logit(occupied_threshold): no exp per cell. For a float L
  // and a double t, L > t exactly when L > the largest float <= t, so the loop compares floats.
  const double t = inflation.occupied_threshold;
  const double logit =
      t <= 0.0 ? -std::numeric_limits<double>::infinity() : std::log(t / (1.0 - t));
  float threshold = static_cast<float>(logit);
  if (double{threshold} > logit) threshold = std::nextafter(threshold, -INFINITY);
  const float* l = log_odds.data();
  std::uint8_t* o = obstacle->data();
  for (size_t i = begin; i < end; ++i) o[i] = l[i] > threshold ? 1 : 0;
  if (unknown->empty()) return;
  std::uint8_t* u = unknown->data();
  for (size_t i = begin; i < end; ++i) u[i] = l[i] == 0.0f ? 1 : 0;
}

bool SameInflation(const planning::InflationConfig& a, const planning::InflationConfig& b) {
  return a.robot_radius_m == b.robot_radius_m && a.margin_m == b.margin_m &&
         a.occupied_threshold == b.occupied_threshold && a.unknown_penalty == b.unknown_penalty &&
         a.soft_margin_m == b.soft_margin_m && a.soft_cost_m == b.soft_cost_m;
}

}  // namespace

planning::PlanningGrid PlanningGridFromMap(const mapping::OccupancyGrid& map,
                                           const planning::InflationConfig& inflation) {
  const std::vector<float>& log_odds = map.log_odds();
  const size_t n = log_odds.size();
  std::vector<std::uint8_t> obstacle(n);
  std::vector<std::uint8_t> unknown(inflation.unknown_penalty > 0.0 ? n : 0);
  MasksOfCells(log_odds, inflation, 0, n, &obstacle, &unknown);
  return planning::BuildPlanningGridFromMasks(map.info(), obstacle, unknown, inflation);
}

const planning::PlanningGrid& PlanningGridCache::Update(
    const mapping::OccupancyGrid& map, const planning::InflationConfig& inflation) {
  const GridInfo& info = map.info();
  const std::vector<float>& log_odds = map.log_odds();
  const std::vector<std::uint64_t>& stamps = map.row_stamps();
  const size_t n = log_odds.size();
  if (!valid_ || !(grid_.info == info) || !SameInflation(inflation_, inflation) ||
      source_stamps_.size() != stamps.size()) {
    valid_ = false;
    obstacle_.assign(n, 0);
    unknown_.assign(inflation.unknown_penalty > 0.0 ? n : 0, 0);
    MasksOfCells(log_odds, inflation, 0, n, &obstacle_, &unknown_);
    grid_ = planning::BuildPlanningGridFromMasks(info, obstacle_, unknown_, inflation);
    source_stamps_ = stamps;
    inflation_ = inflation;
    valid_ = true;
    last_rebuilt_rows_ = info.height;
    return grid_;
  }
  const size_t w = static_cast<size_t>(info.width);
  int first = info.height;
  int last = -1;
  for (int y = 0; y < info.height; ++y) {
    if (source_stamps_[static_cast<size_t>(y)] == stamps[static_cast<size_t>(y)]) continue;
    source_stamps_[static_cast<size_t>(y)] = stamps[static_cast<size_t>(y)];
    const size_t begin = static_cast<size_t>(y) * w;
    MasksOfCells(log_odds, inflation, begin, begin + w, &obstacle_, &unknown_);
    first = std::min(first, y);
    last = y;
  }
  last_rebuilt_rows_ = 0;
  if (last < 0) return grid_;
  const int reach = static_cast<int>(std::ceil(inflation.OuterRadiusM() / info.resolution_m));
  const int y0 = std::max(0, first - reach);
  const int y1 = std::min(info.height - 1, last + reach);
  planning::RebuildPlanningGridRows(obstacle_, unknown_, inflation, y0, y1, &grid_);
  last_rebuilt_rows_ = y1 - y0 + 1;
  return grid_;
}

}  // namespace entropy_explorer::exploration
