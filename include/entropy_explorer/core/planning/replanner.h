#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/plan_result.h"
#include "entropy_explorer/core/planning/planning_grid.h"
#include "entropy_explorer/core/planning/rrt_planner.h"

namespace entropy_explorer::planning {

enum class PlannerType { kAStar, kRrt };

/// "astar", "rrt".
const char* ToString(PlannerType type);
/// The type named `name` ("astar", "rrt"); nullopt for any other string.
std::optional<PlannerType> ParsePlannerType(const std::string& name);

struct ReplannerConfig {
  PlannerType planner = PlannerType::kAStar;
  AStarConfig astar;
  RrtConfig rrt;
  InflationConfig inflation;
  /// Replan every this many steps even without an event (also retries a failed goal); 0 = only
  /// on events (new goal, path blocked by the new map).
  int replan_every_n_steps = 20;
  /// A goal that moved less than this, metres, is the same goal (no replan).
  double goal_tolerance_m = 0.01;
  /// When the robot's cell is blocked in the inflated grid (it drifted into the margin), plan
  /// from the nearest free cell centre within this distance, metres, and prepend the robot's
  /// position; 0 = fail with kStartBlocked.
  double start_escape_radius_m = 0.5;
  /// With planner kRrt: a query that RRT ends at its iteration limit (it found no path in
  /// max_iterations samples, though the goal is reachable on the grid) is planned again with A*
  /// on the same grid, and counted (astar_fallbacks()). false = RRT's failure is the answer.
  bool rrt_astar_fallback = true;

  /// Every problem found; fields of the nested configs are named as parameter paths
  /// ("rrt/step_m = 0 must be ...", "inflation/...", "astar/...").
  ValidationErrors Validate() const;
};

/// Why Replanner::Step() planned.
enum class ReplanReason {
  kNone,         ///< kept the last plan (or the empty plan)
  kNewGoal,      ///< the goal changed, or the first query for this goal after a map arrived
  kPathBlocked,  ///< the new map blocks the rest of the current path
  kPeriodic,     ///< replan_every_n_steps steps since the last plan (or failure)
};

/// "none", "new goal", "path blocked", "periodic".
const char* ToString(ReplanReason reason);

/// What one Step() did.
struct ReplanOutcome {
  ReplanReason reason = ReplanReason::kNone;
  /// The planner's result when reason != kNone (path_m = the path now followed on success).
  PlanResult result;
};

/// The planning stage of the step ring: holds the inflated planning grid of the latest map and
/// the current path, and decides per step whether to plan again (new goal, the remaining path
/// blocked by a new map, or every replan_every_n_steps steps). All decisions depend on the
/// inputs and the step sequence only (no clocks), so runs are reproducible.
///
/// A successful plan runs from the robot's position to the goal exactly whenever a straight join
/// is clear: the planner's first (last) point is replaced by it when the segment to the second
/// (second-last) point is clear, else the point is added when the segment to the first (last)
/// point is; otherwise the A* path starts (ends) at the cell centre. A failed plan clears the path
/// (the robot stops) and is counted by status. Not thread-safe.
class Replanner {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit Replanner(const ReplannerConfig& config);

  /// Replaces the map: a probability grid (row-major as `info`; `known` empty = all known), as
  /// BuildPlanningGrid() takes it. Throws std::invalid_argument when the sizes do not match.
  void SetMap(const GridInfo& info, const std::vector<float>& probability,
              const std::vector<std::uint8_t>& known);

  /// One step of the ring: the robot's estimated `position` (map frame, metres) and the goal
  /// (nullopt = no goal: the path is cleared). Without a map nothing is planned and the path
  /// stays empty. A non-finite position or goal is refused (kNone, state unchanged).
  ReplanOutcome Step(const Vec2& position, const std::optional<Vec2>& goal);

  /// The path to follow (map frame, metres); empty when there is none.
  const std::vector<Vec2>& path() const { return path_; }
  /// Incremented whenever path() changes (a new plan, or cleared).
  std::uint64_t path_version() const { return path_version_; }
  bool has_map() const { return has_map_; }
  const std::optional<Vec2>& goal() const { return goal_; }
  const PlanningGrid& grid() const { return grid_; }
  /// The narrow-passage grid (InflationConfig::Narrow()) as the last plan that needed it built
  /// it (it is built lazily, from the latest map, when a plan or a narrow path's check first
  /// needs it); empty without narrow_margin_m or before such a plan.
  const PlanningGrid& narrow_grid() const { return narrow_grid_; }
  /// Whether the current path was planned on the narrow-passage grid (the usual one had none).
  bool path_narrow() const { return path_narrow_; }
  /// Successful plans that needed the narrow-passage grid.
  long narrow_plans() const { return narrow_plans_; }
  /// Successful A* plans after RRT ended at its iteration limit (rrt_astar_fallback).
  long astar_fallbacks() const { return astar_fallbacks_; }
  /// Status of the last planning query (kNoPath before any).
  PlanStatus last_status() const { return last_status_; }
  long plans() const { return plans_; }
  long failures() const { return failures_; }
  /// Failures per status.
  const std::map<PlanStatus, long>& failures_by_status() const { return failures_by_status_; }
  const ReplannerConfig& config() const { return config_; }

 private:
  /// On the usual grid, then (narrow_margin_m set, no path, start or goal blocked) on the narrow
  /// one; the usual grid's failure is reported when both fail.
  PlanResult Plan(const Vec2& position, const Vec2& goal);
  PlanResult PlanOn(const PlanningGrid& grid, const Vec2& position, const Vec2& goal);
  /// True when the path from the point nearest `position` onwards crosses a blocked cell (of the
  /// grid the path was planned on).
  bool RemainingPathBlocked(const Vec2& position);
  /// The narrow-passage grid of the latest map, built now if that map has not needed it yet.
  const PlanningGrid& NarrowGrid();
  /// The nearest free cell centre of `grid` within start_escape_radius_m of `position`.
  std::optional<Vec2> EscapePoint(const PlanningGrid& grid, const Vec2& position) const;
  void SetPath(std::vector<Vec2> path);

  ReplannerConfig config_;
  AStarPlanner astar_;
  RrtPlanner rrt_;
  PlanningGrid grid_;
  PlanningGrid narrow_grid_;
  /// The latest map, kept for building narrow_grid_ lazily (only with narrow_margin_m).
  GridInfo map_info_;
  std::vector<float> map_probability_;
  std::vector<std::uint8_t> map_known_;
  bool narrow_stale_ = false;
  bool last_plan_narrow_ = false;
  bool path_narrow_ = false;
  long narrow_plans_ = 0;
  long astar_fallbacks_ = 0;
  bool has_map_ = false;
  bool map_changed_ = false;
  std::optional<Vec2> goal_;
  bool planned_for_goal_ = false;
  int steps_since_plan_ = 0;
  std::vector<Vec2> path_;
  std::uint64_t path_version_ = 0;
  PlanStatus last_status_ = PlanStatus::kNoPath;
  long plans_ = 0;
  long failures_ = 0;
  std::map<PlanStatus, long> failures_by_status_;
};

}  // namespace entropy_explorer::planning
