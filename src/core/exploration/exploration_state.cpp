#include "entropy_explorer/core/exploration/exploration_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/exploration/cell_search.h"
#include "entropy_explorer/core/exploration/frontier_selector.h"
#include "entropy_explorer/core/exploration/searching_goal_selector.h"
#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::exploration {
ValidationErrors ExplorationConfig::Validate() const {
  ValidationErrors errors;
  if (!std::isfinite(reached_tolerance_m) || reached_tolerance_m <= 0.0) {
    errors.push_back(Describe("reached_tolerance_m", reached_tolerance_m, "finite and > 0"));
  }
  if (!std::isfinite(goal_timeout_s) || goal_timeout_s <= 0.0) {
    errors.push_back(Describe("goal_timeout_s", goal_timeout_s, "finite and > 0"));
  }
  if (!(goal_timeout_speed_mps > 0.0)) {
    errors.push_back(Describe("goal_timeout_speed_mps", goal_timeout_speed_mps, "> 0 (+inf = off)"));
  }
  if (!std::isfinite(goal_known_radius_m) || goal_known_radius_m < 0.0) {
    errors.push_back(Describe("goal_known_radius_m", goal_known_radius_m, "finite and >= 0"));
  }
  if (!(coverage_target >= 0.0 && coverage_target <= 1.0)) {
    errors.push_back(Describe("coverage_target", coverage_target, "in [0, 1] (0 = off)"));
  }
  if (!std::isfinite(time_limit_s) || time_limit_s < 0.0) {
    errors.push_back(Describe("time_limit_s", time_limit_s, "finite and >= 0 (0 = off)"));
  }
  if (min_reachable_frontier_cells < 0) {
    errors.push_back(Describe("min_reachable_frontier_cells", min_reachable_frontier_cells, ">= 0"));
  }
  if (empty_cycles_to_stop < 1) {
    errors.push_back(Describe("empty_cycles_to_stop", empty_cycles_to_stop, ">= 1"));
  }
  if (!std::isfinite(retry_period_s) || retry_period_s < 0.0) {
    errors.push_back(Describe("retry_period_s", retry_period_s, "finite and >= 0"));
  }
  if (!FiniteAtLeast(goal_move_radius_m, 0.0)) {
    errors.push_back(Describe("goal_move_radius_m", goal_move_radius_m, "finite and >= 0"));
  }
  for (const std::string& e : fallback.Validate()) errors.push_back("fallback." + e);
  for (const std::string& e : narrow_fallback.Validate()) {
    errors.push_back("narrow_fallback." + e);
  }
  for (const std::string& e : inflation.Validate()) errors.push_back("inflation: " + e);
  return errors;
}

const char* ToString(ExplorationPhase phase) {
  switch (phase) {
    case ExplorationPhase::kExploring:
      return "exploring";
    case ExplorationPhase::kPaused:
      return "paused";
    case ExplorationPhase::kStopped:
      return "stopped";
  }
  return "";
}

const char* ToString(ReselectReason reason) {
  switch (reason) {
    case ReselectReason::kNone:
      return "";
    case ReselectReason::kNoGoal:
      return "no_goal";
    case ReselectReason::kReached:
      return "reached";
    case ReselectReason::kGoalKnown:
      return "goal_known";
    case ReselectReason::kUnreachable:
      return "unreachable";
    case ReselectReason::kTimeout:
      return "timeout";
  }
  return "";
}

ExplorationState::ExplorationState(std::unique_ptr<GoalSelector> selector,
                                   const ExplorationConfig& config)
    : selector_(std::move(selector)), config_(config) {
  ValidationErrors errors = config_.Validate();
  if (!selector_) errors.push_back("selector must not be null");
  ThrowIfErrors(errors, "ExplorationState: invalid arguments:");
  fallback_ = std::make_unique<FrontierSelector>(config_.fallback);
  narrow_fallback_ = std::make_unique<FrontierSelector>(config_.narrow_fallback);
  selector_->UseCache(cache_.get());
  fallback_->UseCache(cache_.get());
  narrow_fallback_->UseCache(cache_.get());
}

void ExplorationState::ReportUnreachable() {
  if (has_goal_) unreachable_reported_ = true;
}

void ExplorationState::Pause() {
  if (phase_ == ExplorationPhase::kExploring) phase_ = ExplorationPhase::kPaused;
}

void ExplorationState::Resume() {
  if (phase_ == ExplorationPhase::kPaused) phase_ = ExplorationPhase::kExploring;
}

void ExplorationState::Stop() { StopWith(StopReason::kStoppedByUser); }

void ExplorationState::StopWith(StopReason reason) {
  if (phase_ == ExplorationPhase::kStopped) return;
  phase_ = ExplorationPhase::kStopped;
  stop_reason_ = reason;
  has_goal_ = false;
}

ExplorationStep ExplorationState::Snapshot() const {
  ExplorationStep s;
  s.phase = phase_;
  s.stop_reason = stop_reason_;
  s.has_goal = has_goal_;
  s.goal = goal_;
  s.terms = terms_;
  s.source = source_;
  s.reachable_frontier_cells = reachable_frontier_cells_;
  s.robot_in_inflation = robot_in_inflation_;
  return s;
}

int ExplorationState::UnknownCellsNearGoal(const mapping::OccupancyGrid& map) const {
  const GridInfo& info = map.info();
  const double r = config_.goal_known_radius_m;
  const int reach = static_cast<int>(std::ceil(r / info.resolution_m)) + 1;
  const Cell c = info.WorldToCell(goal_);
  int unknown = 0;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const Cell n(c.x() + dx, c.y() + dy);
      if (!info.Contains(n) || (info.CellCenter(n) - goal_).norm() > r) continue;
      if (map.LogOdds(n) == 0.0f) ++unknown;
    }
  }
  // The goal's own cell counts even when the radius is below half a cell.
  if (unknown == 0 && info.Contains(c) && map.LogOdds(c) == 0.0f) unknown = 1;
  return unknown;
}

int ExplorationState::ReachableFrontierCells(const mapping::OccupancyGrid& map,
                                             const planning::PlanningGrid& planning_grid,
                                             const Vec2& robot) {
  Cell start;
  const SelectionStatus status =
      ResolveStart(planning_grid, robot, kFrontierStartSearchRadiusM, &start);
  robot_in_inflation_ = status == SelectionStatus::kRobotBlocked ||
                        (status == SelectionStatus::kOk &&
                         !(start == planning_grid.info.WorldToCell(robot)).all());
  if (status != SelectionStatus::kOk) return 0;
  return cache_->CountReachableFrontier(map, planning_grid, start);
}

planning::InflationConfig ExplorationState::GoalInflation() const {
  return source_ == SelectionSource::kNarrowPassage ? config_.inflation.Narrow()
                                                    : config_.inflation;
}

bool ExplorationState::GoalNearObstacle(const mapping::OccupancyGrid& map,
                                        const planning::InflationConfig& inflation) const {
  const GridInfo& info = map.info();
  // The planning grid's rule (planning::BuildPlanningGrid): blocked when an obstacle centre
  // lies within the inflation disc, P > occupied_threshold compared as L > the largest float
  // <= logit(threshold).
  const double r = (inflation.robot_radius_m + inflation.margin_m) / info.resolution_m + 1e-4;
  const int reach = static_cast<int>(std::floor(r));
  const double t = inflation.occupied_threshold;
  const double logit =
      t <= 0.0 ? -std::numeric_limits<double>::infinity() : std::log(t / (1.0 - t));
  float threshold = static_cast<float>(logit);
  if (double{threshold} > logit) threshold = std::nextafter(threshold, -INFINITY);
  const Cell c = info.WorldToCell(goal_);
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const Cell n(c.x() + dx, c.y() + dy);
      if (static_cast<double>(dx * dx + dy * dy) > r * r || !info.Contains(n)) continue;
      if (map.LogOdds(n) > threshold) return true;
    }
  }
  return false;
}

ExplorationState::GoalCheck ExplorationState::MoveGoalOutOfObstacles(
    const mapping::OccupancyGrid& map, const Vec2& robot) {
  const planning::InflationConfig inflation = GoalInflation();
  if (config_.goal_move_radius_m <= 0.0 || !GoalNearObstacle(map, inflation)) {
    return GoalCheck::kUnchanged;
  }
  const planning::PlanningGrid& grid = source_ == SelectionSource::kNarrowPassage
                                           ? narrow_grid_.Update(map, inflation)
                                           : planning_grid_.Update(map, inflation);
  const GridInfo& info = grid.info;
  const Cell goal_cell = info.WorldToCell(goal_);
  if (info.Contains(goal_cell) && !grid.IsBlocked(goal_cell)) return GoalCheck::kUnchanged;
  Cell start;
  if (ResolveStart(grid, robot, kFrontierStartSearchRadiusM, &start) != SelectionStatus::kOk) {
    return GoalCheck::kUnreachable;
  }
  const std::optional<Cell> moved = NearestReachableCell(
      info, cache_->Reachable(grid, start), goal_cell,
      static_cast<int>(std::floor(config_.goal_move_radius_m / info.resolution_m)));
  if (!moved) return GoalCheck::kUnreachable;
  goal_ = info.CellCenter(*moved);
  ++goals_moved_;
  return GoalCheck::kMoved;
}

SelectionResult ExplorationState::SelectWithFallback(const mapping::OccupancyGrid& map,
                                                     const planning::PlanningGrid& planning_grid,
                                                     const Vec2& robot,
                                                     const std::vector<Vec2>& beacons) {
  SelectionResult selection;
  if (config_.min_reachable_frontier_cells == 0) {
    return selector_->Select(map, planning_grid, robot, beacons);
  }
  reachable_frontier_cells_ = ReachableFrontierCells(map, planning_grid, robot);
  if (reachable_frontier_cells_ < config_.min_reachable_frontier_cells) {
    if (config_.inflation.HasNarrow()) {
      // A door the usual margin closes: is frontier reachable through it on the narrow grid?
      const bool in_inflation = robot_in_inflation_;
      const planning::PlanningGrid& narrow = narrow_grid_.Update(map, config_.inflation.Narrow());
      const int through_narrow = ReachableFrontierCells(map, narrow, robot);
      robot_in_inflation_ = in_inflation;
      if (through_narrow >= config_.min_reachable_frontier_cells) {
        SelectionResult squeeze = narrow_fallback_->Select(map, narrow, robot, beacons);
        if (squeeze.ok()) {
          reachable_frontier_cells_ = through_narrow;
          squeeze.source = SelectionSource::kNarrowPassage;
          return squeeze;
        }
        if (squeeze.status != SelectionStatus::kNoCandidates) {
          // Large clusters there, but every one blacklisted for now: retried when they expire.
          reachable_frontier_cells_ = through_narrow;
          squeeze.status = SelectionStatus::kNoReachableCandidate;
          squeeze.stop_reason = StopReason::kNone;
          return squeeze;
        }
        // Only small pockets behind the narrow margin: nothing worth squeezing for.
      }
    }
    selection.status = SelectionStatus::kNoCandidates;
    selection.stop_reason = StopReason::kNoCandidates;
    return selection;
  }
  selection = selector_->Select(map, planning_grid, robot, beacons);
  if (selection.status != SelectionStatus::kNoCandidates) return selection;
  // The selector's window is empty, but reachable frontier is left: the nearest cluster.
  SelectionResult nearest = fallback_->Select(map, planning_grid, robot, beacons);
  nearest.blacklisted += selection.blacklisted;
  nearest.plans_tried += selection.plans_tried;
  if (nearest.ok()) {
    nearest.source = SelectionSource::kNearestFrontier;
    return nearest;
  }
  // Nothing eligible even there (every reachable cluster blacklisted, or too close): no goal
  // this cycle, but not empty; blacklist entries expire and are retried.
  nearest.status = SelectionStatus::kNoReachableCandidate;
  nearest.stop_reason = StopReason::kNone;
  return nearest;
}

ExplorationStep ExplorationState::Step(double time_s, const mapping::OccupancyGrid& map,
                                       const Vec2& robot, const std::vector<Vec2>& beacons,
                                       double coverage) {
  if (phase_ == ExplorationPhase::kStopped) return Snapshot();
  if (!started_) {
    started_ = true;
    start_time_s_ = time_s;
  }
  const bool time_up = config_.time_limit_s > 0.0 && time_s - start_time_s_ >= config_.time_limit_s;
  const bool covered = config_.coverage_target > 0.0 && coverage >= config_.coverage_target;
  if (time_up || covered) {
    if (config_.min_reachable_frontier_cells > 0) {
      reachable_frontier_cells_ =
          ReachableFrontierCells(map, planning_grid_.Update(map, config_.inflation), robot);
    }
    StopWith(time_up ? StopReason::kTimeLimit : StopReason::kCoverageReached);
    return Snapshot();
  }
  if (phase_ == ExplorationPhase::kPaused) return Snapshot();

  ReselectReason reason = ReselectReason::kNone;
  if (!has_goal_) {
    if (time_s >= next_try_time_s_) reason = ReselectReason::kNoGoal;
  } else if (unreachable_reported_) {
    reason = ReselectReason::kUnreachable;
  } else if ((robot - goal_).norm() <= config_.reached_tolerance_m) {
    reason = ReselectReason::kReached;
  } else if (goal_had_unknown_ && UnknownCellsNearGoal(map) == 0) {
    reason = ReselectReason::kGoalKnown;
  } else if (time_s - goal_time_s_ >= goal_timeout_for_goal_s_) {
    reason = ReselectReason::kTimeout;
  }
  unreachable_reported_ = false;
  // A goal the map now puts in the inflation band (the planner's "goal blocked") moves.
  if (has_goal_ && (reason == ReselectReason::kNone || reason == ReselectReason::kUnreachable)) {
    const GoalCheck check = MoveGoalOutOfObstacles(map, robot);
    if (check == GoalCheck::kMoved) {
      ExplorationStep step = Snapshot();
      step.goal_changed = true;
      step.goal_moved = true;
      return step;
    }
    if (check == GoalCheck::kUnreachable) reason = ReselectReason::kUnreachable;
  }
  if (reason == ReselectReason::kNone) return Snapshot();

  if (reason == ReselectReason::kUnreachable || reason == ReselectReason::kTimeout) {
    selector_->Blacklist(goal_);
    if (source_ == SelectionSource::kNearestFrontier) fallback_->Blacklist(goal_);
    if (source_ == SelectionSource::kNarrowPassage) narrow_fallback_->Blacklist(goal_);
    ++goals_blacklisted_;
  }
  const planning::PlanningGrid& planning_grid = planning_grid_.Update(map, config_.inflation);
  SelectionResult selection = SelectWithFallback(map, planning_grid, robot, beacons);
  goals_blacklisted_ += selection.blacklisted;

  if (selection.ok()) {
    has_goal_ = true;
    goal_ = selection.goal;
    terms_ = selection.terms;
    source_ = selection.source;
    goal_time_s_ = time_s;
    const double path_m =
        selection.plan.ok() ? selection.plan.raw_length_m : (selection.goal - robot).norm();
    goal_timeout_for_goal_s_ =
        std::max(config_.goal_timeout_s, path_m / config_.goal_timeout_speed_mps);
    goal_had_unknown_ = UnknownCellsNearGoal(map) > 0;
    empty_cycles_ = 0;
    ++goals_selected_;
    if (source_ == SelectionSource::kWiderWindow) ++wider_window_selections_;
    if (source_ == SelectionSource::kNearestFrontier) ++nearest_frontier_selections_;
    if (source_ == SelectionSource::kNarrowPassage) ++narrow_passage_selections_;
  } else {
    has_goal_ = false;
    terms_ = GoalScore();
    source_ = SelectionSource::kSelector;
    next_try_time_s_ = time_s + config_.retry_period_s;
    if (selection.status == SelectionStatus::kNoCandidates) {
      if (++empty_cycles_ >= config_.empty_cycles_to_stop) StopWith(StopReason::kNoCandidates);
    } else {
      empty_cycles_ = 0;
    }
  }
  ExplorationStep step = Snapshot();
  step.selection_ran = true;
  step.reason = reason;
  step.goal_changed = selection.ok();
  step.selection = std::move(selection);
  return step;
}

}  // namespace entropy_explorer::exploration
