#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/exploration/frontier_selector.h"
#include "entropy_explorer/core/exploration/goal_selector.h"
#include "entropy_explorer/core/exploration/planning_grid_cache.h"
#include "entropy_explorer/core/exploration/selection_cache.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::exploration {

/// The nearest-frontier fallback's defaults: min_cluster_size 1, the other
/// FrontierSelectorConfig defaults.
inline FrontierSelectorConfig DefaultFallbackConfig() {
  FrontierSelectorConfig config;
  config.min_cluster_size = 1;
  return config;
}

/// The narrow-passage fallback's defaults: min_cluster_size 10.
inline FrontierSelectorConfig DefaultNarrowFallbackConfig() {
  FrontierSelectorConfig config;
  config.min_cluster_size = 10;
  return config;
}

/// When to choose a new goal and when to stop (SPEC section 6, step 7). Times are the ring's
/// step stamps, seconds.
struct ExplorationConfig {
  double reached_tolerance_m = 0.3;  ///< goal reached when the robot is this close; > 0
  double goal_timeout_s = 30.0;      ///< a goal not reached by then is blacklisted; > 0
  /// A far goal gets longer: its timeout is max(goal_timeout_s, path length at selection /
  /// goal_timeout_speed_mps), the path being the selector's A* plan (the straight line when
  /// it has none). 30 s alone is shorter than the drive to a goal 30 m away: on intel_lab two
  /// small pockets 24 m apart timed out in turn for 750 s, neither ever reached. m/s; > 0;
  /// +inf = goal_timeout_s for every goal.
  double goal_timeout_speed_mps = 0.3;
  /// The goal "became known" when no never-observed cell is left within this radius of it
  /// (checked only for goals that had one when chosen); >= 0.
  double goal_known_radius_m = 0.2;
  /// Stop with kCoverageReached once the coverage passed to Step() reaches this; 0 = off;
  /// in [0, 1].
  double coverage_target = 0.0;
  double time_limit_s = 0.0;  ///< stop with kTimeLimit after this long; 0 = off; >= 0
  /// Consecutive selection cycles without candidates before stopping with kNoCandidates
  /// (one empty cycle can be a map that is still filling in); >= 1.
  int empty_cycles_to_stop = 3;
  /// The truthful stop. Every selection cycle counts the frontier cells (FrontierMask)
  /// reachable from the robot in the planning grid, the whole map at any distance (one flood
  /// fill). A cycle is empty (no candidates) exactly when fewer than this many are left: every
  /// gradient left is then a pocket behind walls (obstacle interiors, the margin outside the
  /// boundary) that no sensor can ever observe. While at least this many are left, a selector
  /// that finds nothing in its own window (kNoCandidates: distance window, P filter,
  /// blacklist, cluster size) falls back to the nearest reachable frontier cluster
  /// (`fallback`), and a cycle without a goal is never empty. Truth-free, so it also ends
  /// real runs. 1 = stop only when no reachable frontier cell is left; 0 = off (the selector
  /// alone decides, no fallback: the report's way); >= 0.
  int min_reachable_frontier_cells = 1;
  /// The nearest-frontier fallback: clusters of at least fallback.min_cluster_size cells (1:
  /// every reachable frontier cell counts, as the stop rule does), with its own blacklist
  /// (goals it chose that failed), not the main selector's.
  FrontierSelectorConfig fallback = DefaultFallbackConfig();
  /// The narrow-passage fallback (inflation.narrow_margin_m >= 0): when no frontier is reachable
  /// with the usual inflation, the nearest cluster of at least narrow_fallback.min_cluster_size
  /// cells reachable on the narrow grid. Its clusters must be large (default 10 cells, 1 m of
  /// frontier at 0.1 m): a door to unexplored rooms, not the pockets by the walls that the usual
  /// margin leaves unobserved. Smaller ones do not keep the run going (no_candidates).
  FrontierSelectorConfig narrow_fallback = DefaultNarrowFallbackConfig();
  /// A goal whose cell the map now puts in the planning grid's inflation band (or on an
  /// obstacle) moves to the nearest reachable free cell within this radius (checked every
  /// step, also when the planner reports the goal unreachable) instead of being blacklisted,
  /// m; 0 = off (the goal fails and is blacklisted); >= 0.
  double goal_move_radius_m = 1.0;
  /// After a cycle that produced no goal, the next attempt waits this long; >= 0.
  double retry_period_s = 1.0;
  /// Inflation of the planning grid the selector checks reachability on (use the planner's).
  planning::InflationConfig inflation;

  ValidationErrors Validate() const;
};

enum class ExplorationPhase { kExploring, kPaused, kStopped };
/// "exploring", "paused", "stopped" (ExplorationStatus.state).
const char* ToString(ExplorationPhase phase);

/// Why a selection cycle ran.
enum class ReselectReason { kNone, kNoGoal, kReached, kGoalKnown, kUnreachable, kTimeout };
/// "", "no_goal", "reached", "goal_known", "unreachable", "timeout".
const char* ToString(ReselectReason reason);

/// Output of one ExplorationState::Step.
struct ExplorationStep {
  ExplorationPhase phase = ExplorationPhase::kExploring;
  StopReason stop_reason = StopReason::kNone;
  bool selection_ran = false;  ///< a selection cycle (the heavy work) ran on this step
  ReselectReason reason = ReselectReason::kNone;  ///< why it ran
  bool goal_changed = false;   ///< this step produced a new goal (or moved the goal)
  bool goal_moved = false;     ///< the goal moved out of the inflation band at this step
  bool has_goal = false;
  Vec2 goal = Vec2::Zero();    ///< map frame, m
  GoalScore terms;             ///< of the current goal
  SelectionSource source = SelectionSource::kSelector;  ///< of the current goal
  /// Frontier cells reachable from the robot at the last selection cycle (or at the stop);
  /// -1 = not counted yet (or min_reachable_frontier_cells = 0).
  int reachable_frontier_cells = -1;
  /// At that count the robot's own cell was blocked in the planning grid (it stands in the
  /// inflation band; plans start from the nearest free cell): a count of 0 then says the
  /// robot is boxed in by the inflation (e.g. a passage narrower than the inflated robot), not
  /// that the map is complete.
  bool robot_in_inflation = false;
  /// The cycle's result when selection_ran (its plan is the path to a new goal).
  SelectionResult selection;
};

/// The re-selection state machine around a GoalSelector: a selection cycle runs when there is
/// no goal (at most every retry_period_s), when the goal is reached, became known, was
/// reported unreachable, or timed out (the last two blacklist it first). A goal the map puts
/// in the inflation band moves to the nearest reachable free cell (goal_move_radius_m).
/// Stops, with a reason, on the time limit, the coverage target, empty_cycles_to_stop empty
/// cycles (no reachable frontier left: min_reachable_frontier_cells), or Stop(). Decisions
/// depend only on the inputs (stamps, not wall time): deterministic. Not thread-safe.
class ExplorationState {
 public:
  /// Throws std::invalid_argument when `config` is invalid or `selector` is null.
  ExplorationState(std::unique_ptr<GoalSelector> selector, const ExplorationConfig& config);

  /// One ring step at stamp `time_s` with the current map, estimated robot position and mapped
  /// beacons; `coverage` (in [0, 1], NaN = unknown) is only used for coverage_target.
  ExplorationStep Step(double time_s, const mapping::OccupancyGrid& map, const Vec2& robot,
                       const std::vector<Vec2>& beacons,
                       double coverage = std::numeric_limits<double>::quiet_NaN());

  /// The planner stage could not reach the current goal: it is blacklisted and the next Step
  /// selects another.
  void ReportUnreachable();
  /// Paused: Step keeps the goal and selects nothing (the time limit still counts).
  void Pause();
  void Resume();
  /// Ends exploration with kStoppedByUser (final).
  void Stop();

  ExplorationPhase phase() const { return phase_; }
  StopReason stop_reason() const { return stop_reason_; }
  bool has_goal() const { return has_goal_; }
  const Vec2& goal() const { return goal_; }
  const GoalScore& goal_terms() const { return terms_; }
  int goals_selected() const { return goals_selected_; }
  int goals_blacklisted() const { return goals_blacklisted_; }
  /// Goals chosen by the selector's wider window / by the nearest-frontier fallback.
  int wider_window_selections() const { return wider_window_selections_; }
  int nearest_frontier_selections() const { return nearest_frontier_selections_; }
  int narrow_passage_selections() const { return narrow_passage_selections_; }
  /// Goals moved out of the inflation band.
  int goals_moved() const { return goals_moved_; }
  /// As ExplorationStep::reachable_frontier_cells.
  int reachable_frontier_cells() const { return reachable_frontier_cells_; }
  /// The cache the selector and the fallbacks share (its flood count, for tests and benchmarks).
  const SelectionCache& selection_cache() const { return *cache_; }
  bool robot_in_inflation() const { return robot_in_inflation_; }
  const GoalSelector& selector() const { return *selector_; }
  GoalSelector& selector() { return *selector_; }
  const ExplorationConfig& config() const { return config_; }

 private:
  int UnknownCellsNearGoal(const mapping::OccupancyGrid& map) const;
  /// Frontier cells reachable from the robot with A*'s moves in `planning_grid`, all of them;
  /// sets robot_in_inflation_.
  int ReachableFrontierCells(const mapping::OccupancyGrid& map,
                             const planning::PlanningGrid& planning_grid, const Vec2& robot);
  /// True when an obstacle cell of `map` lies within the inflation radius of the goal's cell
  /// (the planning grid's rule, on a few cells): the test before the planning grid is brought
  /// up to date.
  bool GoalNearObstacle(const mapping::OccupancyGrid& map,
                        const planning::InflationConfig& inflation) const;
  /// The inflation the current goal was selected with (the narrow one for kNarrowPassage).
  planning::InflationConfig GoalInflation() const;
  /// When the goal's cell is blocked in the planning grid of `map`: moves the goal to the
  /// nearest cell reachable from `robot` within goal_move_radius_m and returns kMoved, or
  /// kUnreachable when there is none. kUnchanged when the goal's cell is free.
  enum class GoalCheck { kUnchanged, kMoved, kUnreachable };
  GoalCheck MoveGoalOutOfObstacles(const mapping::OccupancyGrid& map, const Vec2& robot);
  /// The selector's cycle, with the nearest-frontier fallback when its window is empty.
  SelectionResult SelectWithFallback(const mapping::OccupancyGrid& map,
                                     const planning::PlanningGrid& planning_grid,
                                     const Vec2& robot, const std::vector<Vec2>& beacons);
  static constexpr double kFrontierStartSearchRadiusM = 0.5;
  /// The frontier mask and the robot's component, shared with the selector and the fallbacks
  /// (GoalSelector::UseCache); on the heap so that its address survives a move.
  std::unique_ptr<SelectionCache> cache_ = std::make_unique<SelectionCache>();
  PlanningGridCache planning_grid_;  ///< rebuilt where the map changed, once per cycle
  PlanningGridCache narrow_grid_;    ///< the narrow-passage grid, only when it is needed
  ExplorationStep Snapshot() const;
  void StopWith(StopReason reason);

  std::unique_ptr<GoalSelector> selector_;
  ExplorationConfig config_;
  std::unique_ptr<FrontierSelector> fallback_;
  std::unique_ptr<FrontierSelector> narrow_fallback_;
  ExplorationPhase phase_ = ExplorationPhase::kExploring;
  StopReason stop_reason_ = StopReason::kNone;
  bool started_ = false;
  double start_time_s_ = 0.0;
  bool has_goal_ = false;
  Vec2 goal_ = Vec2::Zero();
  GoalScore terms_;
  double goal_time_s_ = 0.0;
  double goal_timeout_for_goal_s_ = 0.0;  ///< the current goal's timeout
  bool goal_had_unknown_ = false;
  bool unreachable_reported_ = false;
  double next_try_time_s_ = -std::numeric_limits<double>::infinity();
  int empty_cycles_ = 0;
  int goals_selected_ = 0;
  int goals_blacklisted_ = 0;
  SelectionSource source_ = SelectionSource::kSelector;
  int wider_window_selections_ = 0;
  int nearest_frontier_selections_ = 0;
  int narrow_passage_selections_ = 0;
  int goals_moved_ = 0;
  int reachable_frontier_cells_ = -1;
  bool robot_in_inflation_ = false;
};

}  // namespace entropy_explorer::exploration
