#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/exploration/goal_selector.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::exploration {

/// When to choose a new goal and when to stop (SPEC section 6, step 7). Times are the ring's
/// step stamps, seconds.
struct ExplorationConfig {
  double reached_tolerance_m = 0.3;  ///< goal reached when the robot is this close; > 0
  double goal_timeout_s = 30.0;      ///< a goal not reached by then is blacklisted; > 0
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
  /// A selection cycle counts as empty (no candidates) when fewer than this many frontier
  /// cells (FrontierMask) are reachable from the robot in the planning grid: every gradient
  /// left is then a pocket behind walls (obstacle interiors, the margin outside the boundary)
  /// that no sensor can ever observe. Truth-free, so it also ends real runs. 0 = off; >= 0.
  int min_reachable_frontier_cells = 5;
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
  bool goal_changed = false;   ///< this step produced a new goal
  bool has_goal = false;
  Vec2 goal = Vec2::Zero();    ///< map frame, m
  GoalScore terms;             ///< of the current goal
  /// The cycle's result when selection_ran (its plan is the path to a new goal).
  SelectionResult selection;
};

/// The re-selection state machine around a GoalSelector: a selection cycle runs when there is
/// no goal (at most every retry_period_s), when the goal is reached, became known, was
/// reported unreachable, or timed out (the last two blacklist it first). Stops, with a
/// reason, on the time limit, the coverage target, empty_cycles_to_stop empty cycles, or
/// Stop(). Decisions depend only on the inputs (stamps, not wall time): deterministic.
/// Not thread-safe.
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
  const GoalSelector& selector() const { return *selector_; }
  GoalSelector& selector() { return *selector_; }
  const ExplorationConfig& config() const { return config_; }

 private:
  int UnknownCellsNearGoal(const mapping::OccupancyGrid& map) const;
  /// Frontier cells reachable from the robot with A*'s moves in `planning_grid`, counted up to
  /// min_reachable_frontier_cells.
  int ReachableFrontierCells(const mapping::OccupancyGrid& map,
                             const planning::PlanningGrid& planning_grid, const Vec2& robot);
  static constexpr double kFrontierStartSearchRadiusM = 0.5;
  std::vector<std::uint8_t> reachable_;
  PlanningGridCache planning_grid_;  ///< rebuilt where the map changed, once per cycle
  ExplorationStep Snapshot() const;
  void StopWith(StopReason reason);

  std::unique_ptr<GoalSelector> selector_;
  ExplorationConfig config_;
  ExplorationPhase phase_ = ExplorationPhase::kExploring;
  StopReason stop_reason_ = StopReason::kNone;
  bool started_ = false;
  double start_time_s_ = 0.0;
  bool has_goal_ = false;
  Vec2 goal_ = Vec2::Zero();
  GoalScore terms_;
  double goal_time_s_ = 0.0;
  bool goal_had_unknown_ = false;
  bool unreachable_reported_ = false;
  double next_try_time_s_ = -std::numeric_limits<double>::infinity();
  int empty_cycles_ = 0;
  int goals_selected_ = 0;
  int goals_blacklisted_ = 0;
};

}  // namespace entropy_explorer::exploration
