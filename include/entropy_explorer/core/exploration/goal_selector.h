#pragma once

#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/plan_result.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::exploration {

class SelectionCache;

/// Why exploration ended (SPEC section 6, step 7); the strings go into results JSON and the
/// ExplorationStatus message.
enum class StopReason { kNone, kNoCandidates, kCoverageReached, kTimeLimit, kStoppedByUser };

/// "", "no_candidates", "coverage_reached", "time_limit", "stopped_by_user".
const char* ToString(StopReason reason);

/// Outcome of one selection cycle.
enum class SelectionStatus {
  kOk,                    ///< a goal was chosen and A* reached it (result.plan is ok)
  kNoCandidates,          ///< no cell passed the candidate filters: nothing left to explore
  kNoReachableCandidate,  ///< candidates exist, but none tried within the A* budget was
                          ///< reachable (they are blacklisted; the next cycle tries others)
  kRobotOutsideMap,       ///< the robot position is not finite or not inside the grid
  kRobotBlocked,          ///< no free planning cell within start_search_radius_m of the robot
};

/// "ok", "no_candidates", "no_reachable_candidate", "robot_outside_map", "robot_blocked".
const char* ToString(SelectionStatus status);

/// Where a goal came from.
enum class SelectionSource {
  kSelector,         ///< the selector's own window (the normal case)
  kWiderWindow,      ///< the selector's window was empty; its wider window had a candidate
  kNearestFrontier,  ///< the selector found nothing while reachable frontier was left: the
                     ///< nearest reachable frontier cluster (ExplorationState's fallback)
  kNarrowPassage,    ///< no frontier reachable with the usual inflation, but on the narrow-
                     ///< passage grid (InflationConfig::Narrow()): its nearest cluster
};

/// "selector", "wider_window", "nearest_frontier", "narrow_passage"
/// (ExplorationStatus.selection_source).
const char* ToString(SelectionSource source);

/// The terms a goal was scored with (entropy selector: SPEC section 6 step 6; frontier
/// selector: gradient = 0, visit = 0, beacon_term = 0, score = -path length).
struct GoalScore {
  double gradient = 0.0;     ///< G_c in [0, 1]
  double distance_m = 0.0;   ///< d = |p_c - p| (frontier: A* path length), metres
  double visit = 0.0;        ///< V_c in [0, 1]
  double beacon_term = 0.0;  ///< Omega = sum_i 1 / |b_i - p_c|, 1/m
  double score = 0.0;        ///< s
};

/// Result of GoalSelector::Select.
struct SelectionResult {
  SelectionStatus status = SelectionStatus::kNoCandidates;
  SelectionSource source = SelectionSource::kSelector;  ///< of the goal, when status is kOk
  /// kNoCandidates when status is kNoCandidates, else kNone (the selector's view; the
  /// ExplorationState decides when to actually stop).
  StopReason stop_reason = StopReason::kNone;
  Cell goal_cell = Cell::Zero();  ///< valid when status == kOk
  Vec2 goal = Vec2::Zero();       ///< goal cell centre, map frame, m
  GoalScore terms;
  /// A* from the robot's (possibly snapped) start cell to the goal cell (smoothed when the
  /// A* config says so); the planner stage may reuse it or replan.
  planning::PlanResult plan;
  int candidates = 0;    ///< cells scored this cycle (entropy) / clusters kept (frontier)
  int plans_tried = 0;   ///< A* calls this cycle
  int blacklisted = 0;   ///< goals blacklisted this cycle
  int cluster_size = 0;  ///< frontier selector: cells of the chosen cluster

  bool ok() const { return status == SelectionStatus::kOk; }
};

/// Settings shared by the goal selectors for the reachability check and blacklist.
struct GoalSearchConfig {
  /// A* calls per selection cycle at most; candidates are tried in score order.
  int max_plans_per_cycle = 8;
  /// Before scoring, drop candidates that are blocked in the planning grid or not connected
  /// to the robot (one flood fill with A*'s moves, so it is exact for A* without an iteration
  /// limit). Off: the report's way, every unreachable candidate costs a failed A* and is
  /// blacklisted.
  bool reachability_prefilter = true;
  int blacklist_duration_cycles = 20;  ///< selection cycles a blacklisted goal stays out; >= 1
  double blacklist_radius_m = 0.5;     ///< candidates this close to a blacklisted goal are out
  /// A blacklist entry also expires (and its goal is tried again) once at least
  /// blacklist_changed_cells cells within blacklist_change_radius_m of it changed state
  /// (unknown / free / occupied) since it was blacklisted: the map that made it unreachable is
  /// not the map any more. Cells; 0 = off (only the cycle count expires entries); >= 0.
  int blacklist_changed_cells = 20;
  double blacklist_change_radius_m = 1.0;  ///< m; > 0
  /// When the robot's own cell is blocked (inside the inflation), plans start from the
  /// nearest free cell within this radius.
  double start_search_radius_m = 0.5;
  planning::AStarConfig astar;

  /// Every problem, field names prefixed with `prefix` (e.g. "search.").
  ValidationErrors Validate(const std::string& prefix = "search.") const;
};

/// A goal-selection strategy (SPEC section 6): the entropy-gradient selector of the report or
/// the nearest-frontier baseline. Selectors keep state between cycles (cycle counter, blacklist,
/// entropy: visit memory); each Select call is one selection cycle. Not thread-safe.
class GoalSelector {
 public:
  virtual ~GoalSelector() = default;

  /// One selection cycle. `planning_grid` must have `map`'s GridInfo (e.g. PlanningGridFromMap;
  /// otherwise std::invalid_argument: a broken contract). `robot` is the estimated position
  /// (map frame, m), `beacons` the mapped beacon positions. Deterministic: ties are broken by
  /// the lower cell index.
  virtual SelectionResult Select(const mapping::OccupancyGrid& map,
                                 const planning::PlanningGrid& planning_grid, const Vec2& robot,
                                 const std::vector<Vec2>& beacons) = 0;

  /// Keeps goals near `goal` out for the configured number of cycles, counted from the current
  /// one (e.g. the planner stage could not reach it).
  virtual void Blacklist(const Vec2& goal) = 0;

  /// Computes the frontier mask and the robot's reachable cells through `cache` from now on,
  /// shared with whoever else uses it (ExplorationState: its truthful stop and fallbacks), so a
  /// cycle floods the robot's component once. `cache` must outlive this selector's use of it;
  /// nullptr = a cache of the selector's own (the default). The results are the same either
  /// way (SelectionCache's answers are exact); a selector that computes neither ignores it.
  virtual void UseCache(SelectionCache* cache) { (void)cache; }

  /// Selection cycles run so far.
  virtual int cycle() const = 0;
  virtual const char* name() const = 0;
};

}  // namespace entropy_explorer::exploration
