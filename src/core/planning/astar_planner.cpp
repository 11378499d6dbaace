#include "entropy_explorer/core/planning/astar_planner.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/planning/grid_moves.h"
#include "entropy_explorer/core/planning/path_smoothing.h"

namespace entropy_explorer::planning {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kOctileDiagonalExtra = kSqrt2 - 1.0;
// Search state of a padded cell that never opens (blocked, or the border).
constexpr double kBlocked = -std::numeric_limits<double>::infinity();
constexpr double kUnreached = std::numeric_limits<double>::infinity();

void ThrowIfInvalid(const PlanningGrid& grid) {
  ThrowIfErrors(grid.Validate(), "A*: invalid PlanningGrid:");
}

double Octile(int dx, int dy, double resolution) {
  const int ax = std::abs(dx);
  const int ay = std::abs(dy);
  return resolution * (std::max(ax, ay) + kOctileDiagonalExtra * std::min(ax, ay));
}

// Length through the cell centres of an 8-connected cell path.
double CellPathLength(const std::vector<Cell>& cells, double resolution) {
  long straight = 0;
  long diagonal = 0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const Cell d = (cells[i] - cells[i - 1]).abs();
    if (d.x() == 1 && d.y() == 1) {
      ++diagonal;
    } else {
      ++straight;
    }
  }
  return resolution * (static_cast<double>(straight) + kSqrt2 * static_cast<double>(diagonal));
}

// Fills path_m, length_m and raw_length_m of a successful result from its cells.
void FinishPath(const PlanningGrid& grid, bool smooth, PlanResult* result) {
  result->status = PlanStatus::kOk;
  result->raw_length_m = CellPathLength(result->cells, grid.info.resolution_m);
  result->path_m.clear();
  if (smooth) {
    for (int i : ShortcutIndices(grid, result->cells)) {
      result->path_m.push_back(grid.info.CellCenter(result->cells[i]));
    }
  } else {
    for (const Cell& c : result->cells) result->path_m.push_back(grid.info.CellCenter(c));
  }
  result->length_m = PolylineLength(result->path_m);
}

}  // namespace

ValidationErrors AStarConfig::Validate() const {
  ValidationErrors errors;
  if (max_expansions <= 0) {
    errors.push_back("AStarConfig.max_expansions = " + std::to_string(max_expansions) +
                     " must be > 0");
  }
  return errors;
}

PlanStatus CheckEndpoints(const PlanningGrid& grid, const Cell& start, const Cell& goal) {
  if (!grid.info.Contains(start)) return PlanStatus::kStartOutside;
  if (!grid.info.Contains(goal)) return PlanStatus::kGoalOutside;
  if (grid.IsBlocked(start)) return PlanStatus::kStartBlocked;
  if (grid.IsBlocked(goal)) return PlanStatus::kGoalBlocked;
  return PlanStatus::kOk;
}

AStarPlanner::AStarPlanner(const AStarConfig& config) : config_(config) {
  const ValidationErrors errors = config_.Validate();
  ThrowIfErrors(errors, "invalid AStarConfig:");
}

void AStarPlanner::PrepareGrid(const PlanningGrid& grid) {
  if (has_grid_ && grid.info == cached_info_ && grid.blocked.size() == cached_blocked_.size() &&
      grid.extra_cost.size() == cached_extra_.size()) {
    // Same shape: refresh only the rows that changed (a map update touches a band of rows).
    const int w = grid.info.width;
    bool validated = false;
    for (int y = 0; y < grid.info.height; ++y) {
      const std::size_t from = static_cast<std::size_t>(y) * w;
      const bool same_blocked =
          std::memcmp(grid.blocked.data() + from, cached_blocked_.data() + from, w) == 0;
      const bool same_extra =
          cached_extra_.empty() || std::memcmp(grid.extra_cost.data() + from,
                                               cached_extra_.data() + from,
                                               sizeof(float) * static_cast<std::size_t>(w)) == 0;
      if (same_blocked && same_extra) continue;
      if (!validated) {
        ThrowIfInvalid(grid);  // before anything cached changes
        validated = true;
      }
      std::copy(grid.blocked.begin() + from, grid.blocked.begin() + from + w,
                cached_blocked_.begin() + from);
      const std::size_t to = static_cast<std::size_t>(y + 1) * padded_width_ + 1;
      for (int x = 0; x < w; ++x) g_[to + x] = grid.blocked[from + x] == 0 ? kUnreached : kBlocked;
      if (!cached_extra_.empty()) {
        std::copy(grid.extra_cost.begin() + from, grid.extra_cost.begin() + from + w,
                  cached_extra_.begin() + from);
        std::copy(grid.extra_cost.begin() + from, grid.extra_cost.begin() + from + w,
                  extra_.begin() + to);
      }
    }
    return;
  }
  ThrowIfInvalid(grid);
  cached_info_ = grid.info;
  cached_blocked_ = grid.blocked;
  cached_extra_ = grid.extra_cost;
  has_grid_ = true;

  const int w = grid.info.width;
  const int h = grid.info.height;
  padded_width_ = w + 2;
  const std::size_t padded_cells = static_cast<std::size_t>(w + 2) * (h + 2);
  if (padded_cells >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("A*: grid too large for 32-bit node indices");
  }
  g_.assign(padded_cells, kBlocked);
  parent_direction_.assign(padded_cells, 0);
  extra_.clear();
  if (!grid.extra_cost.empty()) extra_.assign(padded_cells, 0.0f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t from = static_cast<std::size_t>(y) * w + x;
      const std::size_t to = static_cast<std::size_t>(y + 1) * padded_width_ + x + 1;
      if (grid.blocked[from] == 0) g_[to] = kUnreached;
      if (!extra_.empty()) extra_[to] = grid.extra_cost[from];
    }
  }
}

inline int AStarPlanner::QueueBucket(std::uint64_t key) const {
  const int level = (63 - __builtin_clzll(key ^ queue_last_)) / kQueueDigitBits;
  const int digit = static_cast<int>(key >> (level * kQueueDigitBits)) & (kQueueDigits - 1);
  return level * kQueueDigits + digit;
}

inline void AStarPlanner::QueuePush(std::uint64_t key, std::uint32_t node, std::uint32_t row) {
  // A consistent heuristic never pushes below the last key popped; rounding may by an ulp, and
  // such a node is a minimum anyway.
  if (key <= queue_last_) {
    queue_equal_.push_back({queue_last_, node, row});
    return;
  }
  const int bucket = QueueBucket(key);
  buckets_[bucket].push_back({key, node, row});
  bucket_bits_[bucket / 64] |= std::uint64_t{1} << (bucket % 64);
  bucket_words_ |= std::uint64_t{1} << (bucket / 64);
}

inline const AStarPlanner::QueueEntry* AStarPlanner::QueuePop() {
  while (queue_equal_.empty()) {
    if (bucket_words_ == 0) return nullptr;
    const int word = __builtin_ctzll(bucket_words_);
    const int first = word * 64 + __builtin_ctzll(bucket_bits_[word]);
    bucket_bits_[word] &= bucket_bits_[word] - 1;
    if (bucket_bits_[word] == 0) bucket_words_ &= bucket_words_ - 1;
    std::vector<QueueEntry>& from = buckets_[first];
    std::uint64_t smallest = from.front().key;
    for (const QueueEntry& e : from) smallest = std::min(smallest, e.key);
    queue_last_ = smallest;
    const double* g_of = g_.data();
    for (const QueueEntry& e : from) {
      if (std::signbit(g_of[e.node])) continue;  // closed since it was pushed: stale
      if (e.key == smallest) {
        queue_equal_.push_back(e);
      } else {
        const int bucket = QueueBucket(e.key);
        buckets_[bucket].push_back(e);
        bucket_bits_[bucket / 64] |= std::uint64_t{1} << (bucket % 64);
        bucket_words_ |= std::uint64_t{1} << (bucket / 64);
      }
    }
    from.clear();
  }
  queue_equal_.pop_back();
  return queue_equal_.data() + queue_equal_.size();
}

namespace {

std::uint64_t DoubleBits(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

}  // namespace

void AStarPlanner::StartSearch(std::uint32_t start_node, std::uint32_t start_row,
                               double start_key) {
  for (std::vector<QueueEntry>& bucket : buckets_) bucket.clear();
  queue_equal_.clear();
  for (std::uint64_t& bits : bucket_bits_) bits = 0;
  bucket_words_ = 0;
  queue_last_ = 0;
  touched_.clear();
  g_[start_node] = 0.0;
  touched_.push_back(start_node);
  QueuePush(DoubleBits(start_key), start_node, start_row);
}

template <bool kToGoal, bool kHasExtra>
AStarPlanner::SearchOutcome AStarPlanner::Search(double resolution, std::uint32_t goal_node,
                                                 int goal_x, int goal_y) {
  SearchOutcome outcome;
  const int pw = padded_width_;
  const double diagonal = resolution * kSqrt2;
  double* g_of = g_.data();
  std::uint8_t* parent_of = parent_direction_.data();
  const float* extra = extra_.data();
  const long max_expansions = config_.max_expansions;
  while (const QueueEntry* entry = QueuePop()) {
    const std::uint32_t node = entry->node;
    const int row = static_cast<int>(entry->row);
    double* const g_at = g_of + node;
    const double g = *g_at;
    if (std::signbit(g)) continue;  // stale entry of a node improved after it was pushed
    *g_at = -g;
    ++outcome.expansions;
    int dx = 0;
    int dy = 0;
    if constexpr (kToGoal) {
      if (node == goal_node) {
        outcome.found = true;
        return outcome;
      }
      if (outcome.expansions >= max_expansions) {
        outcome.limit = true;
        return outcome;
      }
      dx = goal_x - (static_cast<int>(node) - row * pw);
      dy = goal_y - row;
    }
    // Opens move k to `offset` (step sx, sy) when it improves the neighbour's g; blocked
    // and closed neighbours hold negative values, so the one comparison rejects them.
    const auto relax = [&](int k, int offset, int sx, int sy, double step,
                           double g_old) __attribute__((always_inline)) {
      double g_next = g + step;
      if constexpr (kHasExtra) g_next += extra[node + offset];
      if (!(g_next < g_old)) return;
      const std::uint32_t next = node + offset;
      g_of[next] = g_next;
      if constexpr (kToGoal) {
        if (g_old == kUnreached) touched_.push_back(next);
        parent_of[next] = static_cast<std::uint8_t>(k);
        const double f = g_next + Octile(dx - sx, dy - sy, resolution);
        QueuePush(DoubleBits(f), next, static_cast<std::uint32_t>(row + sy));
      } else {
        QueuePush(DoubleBits(g_next), next, static_cast<std::uint32_t>(row + sy));
      }
    };
    // Orthogonal moves E, W, N, S, then diagonals NE, NW, SE, SW; a diagonal needs both of
    // its orthogonal neighbours unblocked (no corner cutting).
    const double g_e = g_at[1];
    const double g_w = g_at[-1];
    const double g_n = g_at[pw];
    const double g_s = g_at[-pw];
    relax(0, 1, 1, 0, resolution, g_e);
    relax(1, -1, -1, 0, resolution, g_w);
    relax(2, pw, 0, 1, resolution, g_n);
    relax(3, -pw, 0, -1, resolution, g_s);
    const bool open_e = g_e != kBlocked;
    const bool open_w = g_w != kBlocked;
    const bool open_n = g_n != kBlocked;
    const bool open_s = g_s != kBlocked;
    if (open_e && open_n) relax(4, pw + 1, 1, 1, diagonal, g_at[pw + 1]);
    if (open_w && open_n) relax(5, pw - 1, -1, 1, diagonal, g_at[pw - 1]);
    if (open_e && open_s) relax(6, -pw + 1, 1, -1, diagonal, g_at[-pw + 1]);
    if (open_w && open_s) relax(7, -pw - 1, -1, -1, diagonal, g_at[-pw - 1]);
  }
  return outcome;
}

PlanResult AStarPlanner::Plan(const PlanningGrid& grid, const Cell& start, const Cell& goal) {
  PrepareGrid(grid);
  PlanResult result;
  result.status = CheckEndpoints(grid, start, goal);
  if (result.status != PlanStatus::kOk) return result;

  const int pw = padded_width_;
  const double resolution = grid.info.resolution_m;
  const std::uint32_t start_node =
      static_cast<std::uint32_t>((start.y() + 1) * pw + start.x() + 1);
  const std::uint32_t goal_node = static_cast<std::uint32_t>((goal.y() + 1) * pw + goal.x() + 1);
  StartSearch(start_node, static_cast<std::uint32_t>(start.y() + 1),
              Octile(goal.x() - start.x(), goal.y() - start.y(), resolution));
  const SearchOutcome outcome =
      extra_.empty()
          ? Search<true, false>(resolution, goal_node, goal.x() + 1, goal.y() + 1)
          : Search<true, true>(resolution, goal_node, goal.x() + 1, goal.y() + 1);
  result.expansions = outcome.expansions;
  double* g_of = g_.data();
  const double goal_cost = std::abs(g_of[goal_node]);
  for (std::uint32_t node : touched_) g_of[node] = kUnreached;
  if (!outcome.found) {
    result.status = outcome.limit ? PlanStatus::kIterationLimit : PlanStatus::kNoPath;
    return result;
  }
  const std::uint8_t* parent_of = parent_direction_.data();
  const int offsets[8] = {1, -1, pw, -pw, pw + 1, pw - 1, -pw + 1, -pw - 1};
  for (std::uint32_t node = goal_node;; node -= offsets[parent_of[node]]) {
    result.cells.push_back(Cell(static_cast<int>(node % pw) - 1, static_cast<int>(node / pw) - 1));
    if (node == start_node) break;
  }
  std::reverse(result.cells.begin(), result.cells.end());
  result.cost = goal_cost;
  FinishPath(grid, config_.smooth, &result);
  return result;
}

void AStarPlanner::PathLengths(const PlanningGrid& grid, const Cell& start,
                               std::vector<double>* length) {
  PrepareGrid(grid);
  const int w = grid.info.width;
  const int h = grid.info.height;
  length->assign(static_cast<std::size_t>(grid.info.NumCells()), kUnreached);
  if (grid.IsBlocked(start)) return;
  const int pw = padded_width_;
  StartSearch(static_cast<std::uint32_t>((start.y() + 1) * pw + start.x() + 1),
              static_cast<std::uint32_t>(start.y() + 1), 0.0);
  if (extra_.empty()) {
    Search<false, false>(grid.info.resolution_m, 0, 0, 0);
  } else {
    Search<false, true>(grid.info.resolution_m, 0, 0, 0);
  }
  // The queue ran empty, so every cell reached is closed (sign bit set, not -inf): one sweep
  // reads the lengths and resets those cells (touched_ is not kept in this mode).
  double* out = length->data();
  for (int y = 0; y < h; ++y) {
    double* g_row = g_.data() + static_cast<std::size_t>(y + 1) * pw + 1;
    double* out_row = out + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const double v = g_row[x];
      if (std::signbit(v) && v != kBlocked) {
        out_row[x] = -v;
        g_row[x] = kUnreached;
      }
    }
  }
}

PlanResult AStarPlanner::PlanWorld(const PlanningGrid& grid, const Vec2& start, const Vec2& goal) {
  PrepareGrid(grid);
  PlanResult result;
  if (!start.allFinite() || !grid.info.Contains(grid.info.WorldToCell(start))) {
    result.status = PlanStatus::kStartOutside;
    return result;
  }
  if (!goal.allFinite() || !grid.info.Contains(grid.info.WorldToCell(goal))) {
    result.status = PlanStatus::kGoalOutside;
    return result;
  }
  return Plan(grid, grid.info.WorldToCell(start), grid.info.WorldToCell(goal));
}

}  // namespace entropy_explorer::planning
