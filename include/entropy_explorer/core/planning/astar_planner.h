#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/plan_result.h"
#include "entropy_explorer/core/planning/planning_grid.h"

namespace entropy_explorer::planning {

struct AStarConfig {
  long max_expansions = 5000000;  ///< give up with kIterationLimit after this many expansions
  bool smooth = true;             ///< shortcut the path by line of sight (path_smoothing.h)

  ValidationErrors Validate() const;
};

/// A* on a PlanningGrid (SPEC section 6 "A*"): 8-connected, step cost resolution and
/// sqrt(2) * resolution plus the extra cost of the cell entered, no corner cutting (a diagonal
/// move needs both orthogonal neighbours free), octile heuristic (admissible and consistent
/// because extra costs are >= 0). Ties in f are broken deterministically: among equal f the
/// node pushed last is expanded first (deepest first in open space).
///
/// Speed: the planner keeps its per-cell arrays between queries (only the cells a query touched
/// are reset, so nothing is cleared or allocated per query), plans on a padded copy of the grid
/// whose blocked 1-cell border and blocked cells are marked in the same per-cell word as the
/// search state (one load per neighbour, no bounds checks), and uses a monotone radix heap with
/// 16-way digits and lazy deletion (an improved node is pushed again and its stale entry
/// skipped when popped; that saves decrease-key bookkeeping). Queue entries carry the node's
/// row, so an expansion needs no division. The copy is refreshed only in the rows whose
/// contents changed since the previous call. Not thread-safe.
class AStarPlanner {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit AStarPlanner(const AStarConfig& config = AStarConfig());

  /// Plans from cell `start` to cell `goal`. Failures are statuses (plan_result.h). A malformed
  /// grid (PlanningGrid::Validate() not empty) is a broken contract: std::invalid_argument.
  PlanResult Plan(const PlanningGrid& grid, const Cell& start, const Cell& goal);
  /// Same, for points in the map frame (metres); the path runs through cell centres.
  PlanResult PlanWorld(const PlanningGrid& grid, const Vec2& start, const Vec2& goal);
  /// Cost of the cheapest path from cell `start` to every cell (Dijkstra: Plan's search with
  /// a zero heuristic and no goal, run until the queue is empty; max_expansions does not
  /// apply): `length` gets info.NumCells() entries, row-major, in metres plus the extra costs
  /// of the cells entered; +inf where unreachable and everywhere when `start` is outside or
  /// blocked. Each value is the minimum over the neighbours m of (length[m] + step) + extra,
  /// in that double arithmetic, so it does not depend on the order in which ties pop and
  /// equals a textbook Dijkstra's that adds in the same order bit for bit. A malformed grid
  /// is a broken contract: std::invalid_argument.
  void PathLengths(const PlanningGrid& grid, const Cell& start, std::vector<double>* length);

  const AStarConfig& config() const { return config_; }

 private:
  struct QueueEntry {
    std::uint64_t key;  ///< bits of f, a non-negative double: they order like its value
    std::uint32_t node;
    std::uint32_t row;  ///< padded row of node (saves a division per expansion)
  };

  struct SearchOutcome {
    bool found = false;  ///< the goal was expanded
    bool limit = false;  ///< stopped by max_expansions
    long expansions = 0;
  };

  void PrepareGrid(const PlanningGrid& grid);
  /// Empties the queue and opens `start_node` with g = 0 and key `start_key`.
  void StartSearch(std::uint32_t start_node, std::uint32_t start_row, double start_key);
  /// The search loop shared by Plan (kToGoal: octile heuristic, parents, stop at the goal or
  /// max_expansions, touched_ recorded) and PathLengths (zero heuristic, to exhaustion).
  /// kHasExtra: the grid has extra costs (no per-move test for them).
  template <bool kToGoal, bool kHasExtra>
  SearchOutcome Search(double resolution, std::uint32_t goal_node, int goal_x, int goal_y);
  void QueuePush(std::uint64_t key, std::uint32_t node, std::uint32_t row);
  /// The minimum entry, removed (valid until the next push); nullptr when the queue is empty.
  /// Drops the entries of closed nodes it meets while moving entries between buckets.
  const QueueEntry* QueuePop();

  AStarConfig config_;

  // Cached grid (unpadded, to detect changes) and its padded form.
  GridInfo cached_info_;
  std::vector<std::uint8_t> cached_blocked_;
  std::vector<float> cached_extra_;
  bool has_grid_ = false;
  int padded_width_ = 0;
  std::vector<float> extra_;  ///< padded extra cost, empty when the grid has none

  // Per-node search state in one 8-byte word per padded cell, so that a neighbour costs one
  // memory access: +inf = not reached, g >= 0 = open with cost g, sign bit set = closed with
  // cost -g, -inf = blocked (never opens). A move's cost is > 0, so "new g < stored value"
  // alone rejects closed and blocked neighbours. Only the cells a query touched are reset
  // after it (touched_), so no query clears the whole grid.
  std::vector<double> g_;
  std::vector<std::uint32_t> touched_;
  std::vector<std::uint8_t> parent_direction_;  ///< move (0..7) that reached the node
  // Radix heap (Ahuja, Mehlhorn, Orlin, Tarjan 1990) over the bits of f, with 16-way digits:
  // A* with a consistent heuristic pops non-decreasing f, so an entry lives in the bucket of
  // (highest 4-bit digit where its key differs from the last key popped, its value of that
  // digit) and only moves to lower digits; queue_equal_ holds keys equal to it (LIFO). Equal
  // keys always share a bucket in push order, which gives the tie rule above. An entry moves
  // at most once per digit: with 4-bit digits that is a quarter of the moves of 1-bit buckets.
  // Entries of nodes closed meanwhile (stale) are dropped when their bucket is emptied.
  static constexpr int kQueueDigitBits = 4;
  static constexpr int kQueueDigits = 1 << kQueueDigitBits;
  static constexpr int kQueueBuckets = (63 / kQueueDigitBits + 1) * kQueueDigits;
  int QueueBucket(std::uint64_t key) const;
  std::vector<QueueEntry> queue_equal_;
  std::vector<QueueEntry> buckets_[kQueueBuckets];
  std::uint64_t bucket_bits_[(kQueueBuckets + 63) / 64] = {};  ///< bit b: buckets_[b] not empty
  std::uint64_t bucket_words_ = 0;                              ///< bit w: bucket_bits_[w] != 0
  std::uint64_t queue_last_ = 0;
};

/// Checks start and goal against the grid: kOk or the matching failure status
/// (outside before blocked, start before goal).
PlanStatus CheckEndpoints(const PlanningGrid& grid, const Cell& start, const Cell& goal);

}  // namespace entropy_explorer::planning
