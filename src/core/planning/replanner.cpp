#include "entropy_explorer/core/planning/replanner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/planning/path_smoothing.h"

namespace entropy_explorer::planning {

namespace {

// "RrtConfig.step_m = 0 ..." -> "rrt/step_m = 0 ...": the nested field as a parameter path.
void AddPrefixed(const std::string& prefix, const ValidationErrors& from, ValidationErrors* to) {
  for (const std::string& e : from) {
    const std::size_t dot = e.find("Config.");
    const std::size_t space = e.find(' ');
    const bool named = dot != std::string::npos && (space == std::string::npos || dot < space);
    to->push_back(prefix + (named ? e.substr(dot + 7) : e));
  }
}

const ReplannerConfig& CheckedConfig(const ReplannerConfig& config) {
  const ValidationErrors errors = config.Validate();
  ThrowIfErrors(errors, "invalid ReplannerConfig:");
  return config;
}

/// Closest point to `p` on segment ab.
Vec2 ClosestOnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

}  // namespace

const char* ToString(PlannerType type) {
  switch (type) {
    case PlannerType::kAStar:
      return "astar";
    case PlannerType::kRrt:
      return "rrt";
  }
  return "unknown";
}

std::optional<PlannerType> ParsePlannerType(const std::string& name) {
  if (name == "astar") return PlannerType::kAStar;
  if (name == "rrt") return PlannerType::kRrt;
  return std::nullopt;
}

const char* ToString(ReplanReason reason) {
  switch (reason) {
    case ReplanReason::kNone:
      return "none";
    case ReplanReason::kNewGoal:
      return "new goal";
    case ReplanReason::kPathBlocked:
      return "path blocked";
    case ReplanReason::kPeriodic:
      return "periodic";
  }
  return "unknown";
}

ValidationErrors ReplannerConfig::Validate() const {
  ValidationErrors errors;
  AddPrefixed("astar/", astar.Validate(), &errors);
  AddPrefixed("rrt/", rrt.Validate(), &errors);
  AddPrefixed("inflation/", inflation.Validate(), &errors);
  if (replan_every_n_steps < 0) {
    errors.push_back("replan_every_n_steps = " + std::to_string(replan_every_n_steps) +
                     " must be >= 0 (0 = only on events)");
  }
  if (!std::isfinite(goal_tolerance_m) || goal_tolerance_m < 0.0) {
    std::ostringstream out;
    out << "goal_tolerance_m = " << goal_tolerance_m << " must be finite and >= 0";
    errors.push_back(out.str());
  }
  if (!std::isfinite(start_escape_radius_m) || start_escape_radius_m < 0.0) {
    std::ostringstream out;
    out << "start_escape_radius_m = " << start_escape_radius_m << " must be finite and >= 0";
    errors.push_back(out.str());
  }
  return errors;
}

Replanner::Replanner(const ReplannerConfig& config)
    : config_(CheckedConfig(config)), astar_(config.astar), rrt_(config.rrt) {}

void Replanner::SetMap(const GridInfo& info, const std::vector<float>& probability,
                       const std::vector<std::uint8_t>& known) {
  grid_ = BuildPlanningGrid(info, probability, known, config_.inflation);
  if (config_.inflation.HasNarrow()) {
    // The narrow grid (its soft band is a second stamping, ~5x the usual grid's cost) is built
    // from a copy only when a plan first needs it: most map messages never do.
    map_info_ = info;
    map_probability_.assign(probability.begin(), probability.end());
    map_known_.assign(known.begin(), known.end());
    narrow_stale_ = true;
  }
  has_map_ = true;
  map_changed_ = true;
}

ReplanOutcome Replanner::Step(const Vec2& position, const std::optional<Vec2>& goal) {
  ReplanOutcome outcome;
  if (!position.allFinite() || (goal && !goal->allFinite())) return outcome;
  if (!goal) {
    goal_.reset();
    planned_for_goal_ = false;
    if (!path_.empty()) SetPath({});
    return outcome;
  }
  if (!goal_ || (*goal - *goal_).norm() >= config_.goal_tolerance_m) {
    goal_ = goal;
    planned_for_goal_ = false;
  }
  ++steps_since_plan_;
  if (!has_map_) return outcome;

  if (!planned_for_goal_) {
    outcome.reason = ReplanReason::kNewGoal;
  } else if (map_changed_ && !path_.empty() && RemainingPathBlocked(position)) {
    outcome.reason = ReplanReason::kPathBlocked;
  } else if (config_.replan_every_n_steps > 0 &&
             steps_since_plan_ >= config_.replan_every_n_steps) {
    outcome.reason = ReplanReason::kPeriodic;
  }
  map_changed_ = false;
  if (outcome.reason == ReplanReason::kNone) return outcome;

  outcome.result = Plan(position, *goal_);
  planned_for_goal_ = true;
  steps_since_plan_ = 0;
  ++plans_;
  last_status_ = outcome.result.status;
  if (outcome.result.ok()) {
    SetPath(outcome.result.path_m);
    path_narrow_ = last_plan_narrow_;
    if (path_narrow_) ++narrow_plans_;
  } else {
    ++failures_;
    ++failures_by_status_[outcome.result.status];
    SetPath({});
  }
  return outcome;
}

PlanResult Replanner::Plan(const Vec2& position, const Vec2& goal) {
  last_plan_narrow_ = false;
  PlanResult result = PlanOn(grid_, position, goal);
  const bool retry = result.status == PlanStatus::kNoPath ||
                     result.status == PlanStatus::kGoalBlocked ||
                     result.status == PlanStatus::kStartBlocked;
  if (result.ok() || !retry || !config_.inflation.HasNarrow()) return result;
  // A door the usual margin closes: the narrow grid keeps the usual clearance as a soft band.
  PlanResult narrow = PlanOn(NarrowGrid(), position, goal);
  if (!narrow.ok()) return result;  // the usual grid's failure is the one reported
  last_plan_narrow_ = true;
  return narrow;
}

PlanResult Replanner::PlanOn(const PlanningGrid& grid, const Vec2& position, const Vec2& goal) {
  Vec2 from = position;
  bool escaped = false;
  const Cell start_cell = grid.info.WorldToCell(position);
  if (grid.info.Contains(start_cell) && grid.IsBlocked(start_cell)) {
    if (const std::optional<Vec2> escape = EscapePoint(grid, position)) {
      from = *escape;
      escaped = true;
    }
  }
  PlanResult result = config_.planner == PlannerType::kAStar ? astar_.PlanWorld(grid, from, goal)
                                                             : rrt_.PlanWorld(grid, from, goal);
  // RRT's iteration limit is no proof that the goal is out of reach (its own flood said it is
  // reachable): in a 30 x 30 m maze a robot stood 337 s while every frontier goal, 10-18 m away,
  // was refused this way and blacklisted in turn.
  if (result.status == PlanStatus::kIterationLimit && config_.planner == PlannerType::kRrt &&
      config_.rrt_astar_fallback) {
    result = astar_.PlanWorld(grid, from, goal);
    if (result.ok()) ++astar_fallbacks_;
  }
  if (!result.ok()) return result;

  // Join the exact endpoints: replace the planner's first / last point where the shortcut is
  // clear, else add them where the short join to it is.
  std::vector<Vec2>& path = result.path_m;
  if (escaped) {
    path.insert(path.begin(), position);
  } else if (path.size() >= 2 && SegmentClear(grid, position, path[1])) {
    path.front() = position;
  } else if (path.front() != position && SegmentClear(grid, position, path.front())) {
    path.insert(path.begin(), position);
  }
  if (path.back() != goal) {
    if (path.size() >= 2 && SegmentClear(grid, path[path.size() - 2], goal)) {
      path.back() = goal;
    } else if (SegmentClear(grid, path.back(), goal)) {
      path.push_back(goal);
    }
  }
  result.length_m = PolylineLength(path);
  return result;
}

const PlanningGrid& Replanner::NarrowGrid() {
  if (narrow_stale_) {
    narrow_grid_ =
        BuildPlanningGrid(map_info_, map_probability_, map_known_, config_.inflation.Narrow());
    narrow_stale_ = false;
  }
  return narrow_grid_;
}

bool Replanner::RemainingPathBlocked(const Vec2& position) {
  // A narrow-passage path is checked on the grid it was planned on.
  const PlanningGrid& grid = path_narrow_ ? NarrowGrid() : grid_;
  if (path_.size() == 1) return grid.IsBlocked(grid.info.WorldToCell(path_.front()));
  std::size_t nearest = 0;
  Vec2 projection = path_.front();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path_.size(); ++i) {
    const Vec2 q = ClosestOnSegment(path_[i], path_[i + 1], position);
    const double d = (q - position).squaredNorm();
    if (d < best) {
      best = d;
      nearest = i;
      projection = q;
    }
  }
  // The part between the robot and its projection is not checked: a robot that drifted into the
  // inflation margin would otherwise trigger a replan on every new map.
  if (!grid.IsBlocked(grid.info.WorldToCell(projection)) &&
      !SegmentClear(grid, projection, path_[nearest + 1])) {
    return true;
  }
  for (std::size_t j = nearest + 1; j + 1 < path_.size(); ++j) {
    if (!SegmentClear(grid, path_[j], path_[j + 1])) return true;
  }
  return false;
}

std::optional<Vec2> Replanner::EscapePoint(const PlanningGrid& grid, const Vec2& position) const {
  const double radius = config_.start_escape_radius_m;
  if (radius <= 0.0) return std::nullopt;
  const GridInfo& info = grid.info;
  const Cell centre = info.WorldToCell(position);
  const int reach = static_cast<int>(std::ceil(radius / info.resolution_m));
  std::optional<Vec2> best;
  double best_d2 = radius * radius;
  for (int y = centre.y() - reach; y <= centre.y() + reach; ++y) {
    for (int x = centre.x() - reach; x <= centre.x() + reach; ++x) {
      const Cell c(x, y);
      if (grid.IsBlocked(c)) continue;
      const Vec2 p = info.CellCenter(c);
      const double d2 = (p - position).squaredNorm();
      if (d2 <= best_d2 && (!best || d2 < (*best - position).squaredNorm())) {
        best = p;
        best_d2 = d2;
      }
    }
  }
  return best;
}

void Replanner::SetPath(std::vector<Vec2> path) {
  if (path.empty()) path_narrow_ = false;
  path_ = std::move(path);
  ++path_version_;
}

}  // namespace entropy_explorer::planning
