#include "entropy_explorer/core/exploration/goal_selector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::exploration {
const char* ToString(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "";
    case StopReason::kNoCandidates:
      return "no_candidates";
    case StopReason::kCoverageReached:
      return "coverage_reached";
    case StopReason::kTimeLimit:
      return "time_limit";
    case StopReason::kStoppedByUser:
      return "stopped_by_user";
  }
  return "";
}

const char* ToString(SelectionStatus status) {
  switch (status) {
    case SelectionStatus::kOk:
      return "ok";
    case SelectionStatus::kNoCandidates:
      return "no_candidates";
    case SelectionStatus::kNoReachableCandidate:
      return "no_reachable_candidate";
    case SelectionStatus::kRobotOutsideMap:
      return "robot_outside_map";
    case SelectionStatus::kRobotBlocked:
      return "robot_blocked";
  }
  return "";
}

const char* ToString(SelectionSource source) {
  switch (source) {
    case SelectionSource::kSelector:
      return "selector";
    case SelectionSource::kWiderWindow:
      return "wider_window";
    case SelectionSource::kNearestFrontier:
      return "nearest_frontier";
    case SelectionSource::kNarrowPassage:
      return "narrow_passage";
  }
  return "";
}

ValidationErrors GoalSearchConfig::Validate(const std::string& prefix) const {
  ValidationErrors errors;
  if (max_plans_per_cycle < 1) {
    errors.push_back(Describe(prefix + "max_plans_per_cycle", max_plans_per_cycle, ">= 1"));
  }
  if (blacklist_duration_cycles < 1) {
    errors.push_back(
        Describe(prefix + "blacklist_duration_cycles", blacklist_duration_cycles, ">= 1"));
  }
  if (!std::isfinite(blacklist_radius_m) || blacklist_radius_m < 0.0) {
    errors.push_back(
        Describe(prefix + "blacklist_radius_m", blacklist_radius_m, "finite and >= 0"));
  }
  if (blacklist_changed_cells < 0) {
    errors.push_back(Describe(prefix + "blacklist_changed_cells", blacklist_changed_cells,
                              ">= 0 (0 = off)"));
  }
  if (!std::isfinite(blacklist_change_radius_m) || blacklist_change_radius_m <= 0.0) {
    errors.push_back(Describe(prefix + "blacklist_change_radius_m", blacklist_change_radius_m,
                              "finite and > 0"));
  }
  if (!std::isfinite(start_search_radius_m) || start_search_radius_m < 0.0) {
    errors.push_back(
        Describe(prefix + "start_search_radius_m", start_search_radius_m, "finite and >= 0"));
  }
  for (std::string e : astar.Validate()) {
    const std::string own = "AStarConfig.";
    if (e.rfind(own, 0) == 0) e = e.substr(own.size());
    errors.push_back(prefix + "astar." + e);
  }
  return errors;
}

CellRange CellsAround(const GridInfo& info, const Vec2& p, double radius_m) {
  CellRange range;
  const double reach = radius_m / info.resolution_m + 1.0;
  const double cx = (p.x() - info.origin.x()) / info.resolution_m;
  const double cy = (p.y() - info.origin.y()) / info.resolution_m;
  const double lo_x = std::floor(cx - reach);
  const double hi_x = std::ceil(cx + reach);
  const double lo_y = std::floor(cy - reach);
  const double hi_y = std::ceil(cy + reach);
  if (!(hi_x >= 0.0 && lo_x <= info.width - 1.0 && hi_y >= 0.0 && lo_y <= info.height - 1.0)) {
    return range;
  }
  range.x0 = static_cast<int>(std::max(0.0, lo_x));
  range.y0 = static_cast<int>(std::max(0.0, lo_y));
  range.x1 = static_cast<int>(std::min(info.width - 1.0, hi_x));
  range.y1 = static_cast<int>(std::min(info.height - 1.0, hi_y));
  return range;
}

void GoalBlacklist::Add(const Vec2& position, int current_cycle, int duration_cycles) {
  if (!position.allFinite()) return;
  Entry entry;
  entry.position = position;
  entry.expires_at_cycle = current_cycle + duration_cycles;
  entries_.push_back(std::move(entry));
}

void GoalBlacklist::Add(const Vec2& position, int current_cycle, int duration_cycles,
                        const mapping::OccupancyGrid& map, double change_radius_m) {
  const int before = size();
  Add(position, current_cycle, duration_cycles);
  if (size() > before) Record(map, change_radius_m, &entries_.back());
}

namespace {

// 0 unknown (never observed, or outside the grid), 1 free, 2 occupied.
std::uint8_t CellState(const mapping::OccupancyGrid& map, const Cell& c) {
  if (!map.info().Contains(c)) return 0;
  const float l = map.LogOdds(c);
  return l == 0.0f ? 0 : (l < 0.0f ? 1 : 2);
}

}  // namespace

void GoalBlacklist::Record(const mapping::OccupancyGrid& map, double radius_m, Entry* entry) {
  const GridInfo& info = map.info();
  entry->resolution_m = info.resolution_m;
  entry->half = static_cast<int>(std::ceil(radius_m / info.resolution_m));
  const int side = 2 * entry->half + 1;
  entry->states.assign(static_cast<size_t>(side) * side, 0);
  const Cell centre = info.WorldToCell(entry->position);
  for (int dy = -entry->half; dy <= entry->half; ++dy) {
    for (int dx = -entry->half; dx <= entry->half; ++dx) {
      entry->states[static_cast<size_t>(dy + entry->half) * side + (dx + entry->half)] =
          CellState(map, Cell(centre.x() + dx, centre.y() + dy));
    }
  }
}

int GoalBlacklist::ChangedCells(const mapping::OccupancyGrid& map, double radius_m,
                                const Entry& entry) {
  const GridInfo& info = map.info();
  const double r_cells = radius_m / info.resolution_m;
  const double r2 = r_cells * r_cells;
  const int half = std::min(entry.half, static_cast<int>(std::ceil(r_cells)));
  const int side = 2 * entry.half + 1;
  const Cell centre = info.WorldToCell(entry.position);
  int changed = 0;
  for (int dy = -half; dy <= half; ++dy) {
    for (int dx = -half; dx <= half; ++dx) {
      if (static_cast<double>(dx * dx + dy * dy) > r2) continue;
      const std::uint8_t was =
          entry.states[static_cast<size_t>(dy + entry.half) * side + (dx + entry.half)];
      if (CellState(map, Cell(centre.x() + dx, centre.y() + dy)) != was) ++changed;
    }
  }
  return changed;
}

int GoalBlacklist::ExpireChanged(const mapping::OccupancyGrid& map, double radius_m,
                                 int min_changed_cells) {
  const size_t before = entries_.size();
  const double resolution = map.info().resolution_m;
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [&](Entry& e) {
                                  if (e.states.empty() || e.resolution_m != resolution) {
                                    Record(map, radius_m, &e);
                                    return false;
                                  }
                                  return ChangedCells(map, radius_m, e) >= min_changed_cells;
                                }),
                 entries_.end());
  return static_cast<int>(before - entries_.size());
}

void GoalBlacklist::Expire(int current_cycle) {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [current_cycle](const Entry& e) {
                                  return e.expires_at_cycle <= current_cycle;
                                }),
                 entries_.end());
}

bool GoalBlacklist::Contains(const Vec2& p, double radius_m) const {
  const double r2 = radius_m * radius_m;
  for (const Entry& e : entries_) {
    if ((e.position - p).squaredNorm() <= r2) return true;
  }
  return false;
}

void GoalBlacklist::Rasterize(const GridInfo& info, double radius_m,
                              std::vector<std::uint8_t>* mask) const {
  const double r2 = radius_m * radius_m;
  for (const Entry& e : entries_) {
    const CellRange range = CellsAround(info, e.position, radius_m);
    for (int y = range.y0; y <= range.y1; ++y) {
      for (int x = range.x0; x <= range.x1; ++x) {
        if ((info.CellCenter(Cell(x, y)) - e.position).squaredNorm() <= r2) {
          (*mask)[static_cast<size_t>(y) * info.width + x] = 1;
        }
      }
    }
  }
}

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

std::optional<Cell> NearestReachableCell(const GridInfo& info,
                                         const std::vector<std::uint8_t>& reachable,
                                         const Cell& cell, int radius_cells) {
  std::optional<Cell> best;
  long best_d2 = 0;
  int best_index = 0;
  const long r2 = static_cast<long>(radius_cells) * radius_cells;
  if (reachable.size() != static_cast<size_t>(info.NumCells())) return best;
  for (int dy = -radius_cells; dy <= radius_cells; ++dy) {
    for (int dx = -radius_cells; dx <= radius_cells; ++dx) {
      const long d2 = static_cast<long>(dx) * dx + static_cast<long>(dy) * dy;
      if (d2 > r2) continue;
      const Cell c(cell.x() + dx, cell.y() + dy);
      if (!info.Contains(c)) continue;
      const int index = info.Index(c);
      if (!reachable[static_cast<size_t>(index)]) continue;
      if (!best || d2 < best_d2 || (d2 == best_d2 && index < best_index)) {
        best = c;
        best_d2 = d2;
        best_index = index;
      }
    }
  }
  return best;
}

std::optional<Cell> NearestFreeCell(const planning::PlanningGrid& grid, const Cell& cell,
                                    int radius_cells) {
  if (!grid.IsBlocked(cell)) return cell;
  std::optional<Cell> best;
  long best_d2 = 0;
  int best_index = 0;
  const long r2 = static_cast<long>(radius_cells) * radius_cells;
  for (int dy = -radius_cells; dy <= radius_cells; ++dy) {
    for (int dx = -radius_cells; dx <= radius_cells; ++dx) {
      const long d2 = static_cast<long>(dx) * dx + static_cast<long>(dy) * dy;
      if (d2 > r2) continue;
      const Cell c(cell.x() + dx, cell.y() + dy);
      if (grid.IsBlocked(c)) continue;
      const int index = grid.info.Index(c);
      if (!best || d2 < best_d2 || (d2 == best_d2 && index < best_index)) {
        best = c;
        best_d2 = d2;
        best_index = index;
      }
    }
  }
  return best;
}

SelectionStatus ResolveStart(const planning::PlanningGrid& grid, const Vec2& robot, double radius_m,
                             Cell* start) {
  const GridInfo& info = grid.info;
  const double fx = (robot.x() - info.origin.x()) / info.resolution_m;
  const double fy = (robot.y() - info.origin.y()) / info.resolution_m;
  // Checked in doubles first: casting a huge or NaN coordinate to int is undefined.
  if (!(fx >= 0.0 && fy >= 0.0 && fx < info.width && fy < info.height)) {
    return SelectionStatus::kRobotOutsideMap;
  }
  const Cell cell = grid.info.WorldToCell(robot);
  if (!grid.info.Contains(cell)) return SelectionStatus::kRobotOutsideMap;
  const std::optional<Cell> free =
      NearestFreeCell(grid, cell, static_cast<int>(std::floor(radius_m / grid.info.resolution_m)));
  if (!free) return SelectionStatus::kRobotBlocked;
  *start = *free;
  return SelectionStatus::kOk;
}

SearchingGoalSelector::SearchingGoalSelector(const GoalSearchConfig& search)
    : search_(search), planner_(search.astar) {}

void SearchingGoalSelector::Blacklist(const Vec2& goal) {
  blacklist_.Add(goal, cycle_, search_.blacklist_duration_cycles);
}

void SearchingGoalSelector::BeginCycle(const mapping::OccupancyGrid& map,
                                       const planning::PlanningGrid& planning_grid) {
  RequireMatchingGrids(map, planning_grid, name());
  blacklist_.Expire(cycle_);
  if (search_.blacklist_changed_cells > 0) {
    blacklist_.ExpireChanged(map, search_.blacklist_change_radius_m,
                             search_.blacklist_changed_cells);
  }
  ++cycle_;
}

std::optional<planning::PlanResult> SearchingGoalSelector::TryCandidate(
    const mapping::OccupancyGrid& map, const planning::PlanningGrid& planning_grid,
    const Cell& start, const Cell& cell, SelectionResult* result) {
  const Vec2 center = planning_grid.info.CellCenter(cell);
  if (result->blacklisted > 0 && blacklist_.Contains(center, search_.blacklist_radius_m)) {
    return std::nullopt;
  }
  ++result->plans_tried;
  planning::PlanResult plan = planner_.Plan(planning_grid, start, cell);
  if (!plan.ok()) {
    blacklist_.Add(center, cycle_, search_.blacklist_duration_cycles, map,
                   search_.blacklist_change_radius_m);
    ++result->blacklisted;
    return std::nullopt;
  }
  return plan;
}

void RequireMatchingGrids(const mapping::OccupancyGrid& map,
                          const planning::PlanningGrid& planning_grid, const char* selector) {
  if (!(planning_grid.info == map.info()) ||
      planning_grid.blocked.size() != static_cast<size_t>(map.info().NumCells())) {
    throw std::invalid_argument(std::string(selector) +
                                ": the planning grid does not match the map's GridInfo (build it "
                                "with PlanningGridFromMap from the same map)");
  }
}

}  // namespace entropy_explorer::exploration
