#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/planning/astar_planner.h"
#include "entropy_explorer/core/planning/plan_result.h"
#include "entropy_explorer/core/planning/planning_grid.h"
#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::exploration {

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

  /// Selection cycles run so far.
  virtual int cycle() const = 0;
  virtual const char* name() const = 0;
};

/// Goals kept out of selection for a number of cycles, by position (survives grid growth), or
/// until the map around them changed. Not thread-safe.
class GoalBlacklist {
 public:
  /// Keeps `position` out until cycle current_cycle + duration_cycles; non-finite positions
  /// are ignored. The map around it is recorded by the next ExpireChanged (or by the overload
  /// with a map).
  void Add(const Vec2& position, int current_cycle, int duration_cycles);
  /// As Add, recording the state of `map`'s cells within `change_radius_m` of `position` now.
  void Add(const Vec2& position, int current_cycle, int duration_cycles,
           const mapping::OccupancyGrid& map, double change_radius_m);
  /// Drops entries whose time is up (expire at cycle added + duration).
  void Expire(int current_cycle);
  /// Drops entries around which at least `min_changed_cells` (>= 1) cells of `map` within
  /// `radius_m` (between cell centres and the entry's cell centre) changed state (unknown L ==
  /// 0, free L < 0, occupied L > 0; cells outside the grid count as unknown) since the entry's
  /// map was recorded; records the map of entries that have none yet (or whose resolution
  /// differs). Returns the number dropped.
  int ExpireChanged(const mapping::OccupancyGrid& map, double radius_m, int min_changed_cells);
  /// True when `p` is within `radius_m` of an active entry.
  bool Contains(const Vec2& p, double radius_m) const;
  /// Marks (sets to 1) every cell of `mask` (row-major over `info`) whose centre lies within
  /// `radius_m` of an active entry; `mask` must have info.NumCells() entries.
  void Rasterize(const GridInfo& info, double radius_m, std::vector<std::uint8_t>* mask) const;
  int size() const { return static_cast<int>(entries_.size()); }

 private:
  struct Entry {
    Vec2 position;
    int expires_at_cycle;
    /// Cell states (0 unknown, 1 free, 2 occupied) of the square of half side `half` cells
    /// around the entry's cell, row-major; empty = not recorded yet.
    std::vector<std::uint8_t> states;
    int half = 0;
    double resolution_m = 0.0;
  };
  static void Record(const mapping::OccupancyGrid& map, double radius_m, Entry* entry);
  static int ChangedCells(const mapping::OccupancyGrid& map, double radius_m, const Entry& entry);
  std::vector<Entry> entries_;
};

/// What the selectors share (entropy, frontier, entropy_gain): the A* planner of their
/// reachability check, the blacklist and the cycle count, with GoalSearchConfig's rules.
/// Not thread-safe.
class SearchingGoalSelector : public GoalSelector {
 public:
  void Blacklist(const Vec2& goal) override;
  int cycle() const override { return cycle_; }

 protected:
  /// `search` must be valid: the derived class validates its whole config first, so that its
  /// error lists every problem.
  explicit SearchingGoalSelector(const GoalSearchConfig& search);

  /// Starts a selection cycle: throws std::invalid_argument (naming name()) when the grids do
  /// not match, drops expired blacklist entries (by cycles and, with
  /// search.blacklist_changed_cells, where the map changed) and counts the cycle.
  void BeginCycle(const mapping::OccupancyGrid& map, const planning::PlanningGrid& planning_grid);
  /// One A* attempt from `start` at the candidate `cell`, counted in result->plans_tried: the
  /// plan when A* reached it. A failure is blacklisted (counted in result->blacklisted) with
  /// `map` as the map it failed on. A cell near a goal blacklisted earlier in this cycle is
  /// skipped without a plan (nullopt, not counted).
  std::optional<planning::PlanResult> TryCandidate(const mapping::OccupancyGrid& map,
                                                   const planning::PlanningGrid& planning_grid,
                                                   const Cell& start, const Cell& cell,
                                                   SelectionResult* result);
  const GoalBlacklist& blacklist() const { return blacklist_; }
  planning::AStarPlanner& planner() { return planner_; }

 private:
  GoalSearchConfig search_;
  planning::AStarPlanner planner_;
  GoalBlacklist blacklist_;
  int cycle_ = 0;
};

/// The planning grid of an occupancy grid: planning::BuildPlanningGrid with `inflation` (throws
/// as that does), obstacles where P > occupied_threshold (compared on log-odds, no exp per
/// cell), unknown = never observed (L == 0).
planning::PlanningGrid PlanningGridFromMap(const mapping::OccupancyGrid& map,
                                           const planning::InflationConfig& inflation);

/// PlanningGridFromMap kept up to date across selection cycles: Update rebuilds only the rows
/// within the inflation radius of rows whose row stamp (OccupancyGrid::row_stamps) changed
/// since the previous call (planning::RebuildPlanningGridRows), and the whole grid for a new
/// GridInfo or inflation config, so that the grid equals PlanningGridFromMap(map, inflation)
/// after every call (tested). Throws as PlanningGridFromMap does. Not thread-safe.
class PlanningGridCache {
 public:
  const planning::PlanningGrid& Update(const mapping::OccupancyGrid& map,
                                       const planning::InflationConfig& inflation);
  const planning::PlanningGrid& grid() const { return grid_; }
  /// Rows rebuilt by the last Update (all of them after a full build, 0 when unchanged).
  int last_rebuilt_rows() const { return last_rebuilt_rows_; }

 private:
  planning::PlanningGrid grid_;
  planning::InflationConfig inflation_;
  std::vector<std::uint64_t> source_stamps_;  ///< row stamps of the map grid_ was built from
  std::vector<std::uint8_t> obstacle_;
  std::vector<std::uint8_t> unknown_;
  bool valid_ = false;
  int last_rebuilt_rows_ = 0;
};

// The reachability fills live in planning/reachability.h; the exploration keeps their names.
using planning::FloodReachable;
using planning::ReachableCells;

/// The free cell nearest to `cell` (Euclidean between centres, ties by lower index) within
/// `radius_cells`; `cell` itself when free; nullopt when none.
std::optional<Cell> NearestFreeCell(const planning::PlanningGrid& grid, const Cell& cell,
                                    int radius_cells);

/// The cell nearest to `cell` (Euclidean between centres, ties by lower index) within
/// `radius_cells` whose entry in `reachable` (ReachableCells over `info`) is set; nullopt when
/// none is.
std::optional<Cell> NearestReachableCell(const GridInfo& info,
                                         const std::vector<std::uint8_t>& reachable,
                                         const Cell& cell, int radius_cells);

/// Inclusive cell range x0..x1, y0..y1; empty when x0 > x1.
struct CellRange {
  int x0 = 0;
  int y0 = 0;
  int x1 = -1;
  int y1 = -1;
};

/// The cells of the square circumscribing the disc of `radius_m` around `p` (plus one cell),
/// clipped to the grid; empty when it misses the grid or `p` is not finite. Clipped in
/// doubles, so huge coordinates are safe.
CellRange CellsAround(const GridInfo& info, const Vec2& p, double radius_m);

/// The cell plans start from: the robot's cell when free, else NearestFreeCell within
/// radius_m. Returns kOk and sets `start`, or kRobotOutsideMap / kRobotBlocked.
SelectionStatus ResolveStart(const planning::PlanningGrid& grid, const Vec2& robot, double radius_m,
                             Cell* start);

/// Throws std::invalid_argument naming `selector` when `planning_grid` was not built from a map
/// with `map`'s GridInfo (a broken contract of every selector's Select).
void RequireMatchingGrids(const mapping::OccupancyGrid& map,
                          const planning::PlanningGrid& planning_grid, const char* selector);

}  // namespace entropy_explorer::exploration
