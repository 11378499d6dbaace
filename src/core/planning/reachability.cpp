#include "entropy_explorer/core/planning/reachability.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "entropy_explorer/core/common/byte_scan.h"

namespace entropy_explorer::planning {

namespace {

struct Run {
  int x0;
  int x1;  // inclusive
};

// The free cells of a mask as runs, rows cut on first use, and a breadth-first search over
// them. Runs are numbered in the order rows are cut; within a row they are sorted by column.
class RunGraph {
 public:
  RunGraph(const BlockedMask& mask, Connectivity connectivity)
      : mask_(mask),
        slack_(connectivity == Connectivity::kEight ? 1 : 0),
        first_run_(static_cast<size_t>(mask.height), -1),
        end_run_(static_cast<size_t>(mask.height), -1) {}

  // Run ids [first, end) of row y.
  std::pair<int, int> RowRuns(int y) {
    Cut(y);
    return {first_run_[static_cast<size_t>(y)], end_run_[static_cast<size_t>(y)]};
  }

  // The run of row y holding column x; -1 when there is none (the cell is blocked).
  int RunAt(int x, int y) {
    const auto [first, end] = RowRuns(y);
    for (int r = first; r < end; ++r) {
      if (runs_[static_cast<size_t>(r)].x0 <= x && x <= runs_[static_cast<size_t>(r)].x1) return r;
    }
    return -1;
  }

  int label(int r) const { return label_[static_cast<size_t>(r)]; }

  // Gives `label` to run `seed` (in row y) and to every unlabelled run connected to it, and
  // passes each to visit(row, run) in breadth-first order (rows above before rows below).
  // Stops when visit returns false.
  template <typename Visit>
  void Search(int seed, int y, int label, Visit&& visit) {
    label_[static_cast<size_t>(seed)] = label;
    queue_.assign(1, {seed, y});
    for (size_t next = 0; next < queue_.size(); ++next) {
      const auto [r, ry] = queue_[next];
      const Run run = runs_[static_cast<size_t>(r)];
      if (!visit(ry, run)) return;
      for (const int ny : {ry - 1, ry + 1}) {
        if (ny < 0 || ny >= mask_.height) continue;
        Cut(ny);
        // The first run of row ny that ends at or after run.x0 - slack_.
        auto begin = runs_.begin() + first_run_[static_cast<size_t>(ny)];
        auto end = runs_.begin() + end_run_[static_cast<size_t>(ny)];
        auto it = std::lower_bound(begin, end, run.x0 - slack_,
                                   [](const Run& a, int x) { return a.x1 < x; });
        for (; it != end && it->x0 <= run.x1 + slack_; ++it) {
          const size_t id = static_cast<size_t>(it - runs_.begin());
          if (label_[id] >= 0) continue;
          label_[id] = label;
          queue_.emplace_back(static_cast<int>(id), ny);
        }
      }
    }
  }

 private:
  void Cut(int y) {
    if (first_run_[static_cast<size_t>(y)] >= 0) return;
    const int w = mask_.width;
    first_run_[static_cast<size_t>(y)] = static_cast<int>(runs_.size());
    const std::uint8_t* b = mask_.blocked + static_cast<size_t>(y) * w;
    int x = FirstZero(b, 0, w);
    while (x < w) {
      const int x1 = FirstNonZero(b, x, w);
      runs_.push_back({x, x1 - 1});
      x = FirstZero(b, x1, w);
    }
    end_run_[static_cast<size_t>(y)] = static_cast<int>(runs_.size());
    label_.resize(runs_.size(), -1);
  }

  BlockedMask mask_;
  int slack_;                    // 1 when runs touching diagonally are connected
  std::vector<Run> runs_;
  std::vector<int> label_;       // per run; -1 = not reached yet
  std::vector<int> first_run_;   // per row; -1 = not cut yet
  std::vector<int> end_run_;
  std::vector<std::pair<int, int>> queue_;  // (run, row)
};

}  // namespace

void FloodRuns(const BlockedMask& mask, const Cell& start, Connectivity connectivity,
               std::vector<std::uint8_t>* reachable, const RunVisitor& on_run) {
  const int w = mask.width;
  reachable->assign(static_cast<size_t>(w) * static_cast<size_t>(mask.height), 0);
  if (start.x() < 0 || start.y() < 0 || start.x() >= w || start.y() >= mask.height) return;
  if (mask.blocked[static_cast<size_t>(start.y()) * w + start.x()] != 0) return;
  RunGraph graph(mask, connectivity);
  std::uint8_t* out = reachable->data();
  graph.Search(graph.RunAt(start.x(), start.y()), start.y(), 0, [&](int y, const Run& run) {
    std::memset(out + static_cast<size_t>(y) * w + run.x0, 1,
                static_cast<size_t>(run.x1 - run.x0 + 1));
    return !on_run || on_run(y, run.x0, run.x1);
  });
}

void FloodReachable(const PlanningGrid& grid, const Cell& start,
                    std::vector<std::uint8_t>* reachable, const RunVisitor& on_run) {
  FloodRuns(BlockedMask::Of(grid), start, Connectivity::kNoCornerCutting, reachable, on_run);
}

void ReachableCells(const PlanningGrid& grid, const Cell& start,
                    std::vector<std::uint8_t>* reachable) {
  FloodReachable(grid, start, reachable, nullptr);
}

bool Reachable(const PlanningGrid& grid, const Cell& start, const Cell& goal) {
  if (grid.IsBlocked(start) || grid.IsBlocked(goal)) return false;
  bool found = false;
  std::vector<std::uint8_t> reachable;
  FloodReachable(grid, start, &reachable, [&](int y, int x0, int x1) {
    found = y == goal.y() && x0 <= goal.x() && goal.x() <= x1;
    return !found;
  });
  return found;
}

std::vector<int> LabelComponents(const BlockedMask& mask, Connectivity connectivity) {
  const int w = mask.width;
  std::vector<int> labels(static_cast<size_t>(w) * static_cast<size_t>(mask.height), -1);
  RunGraph graph(mask, connectivity);
  int next_label = 0;
  // Rows in order, runs in a row by column: the first unlabelled run holds the first cell
  // (row-major) of a new component.
  for (int y = 0; y < mask.height; ++y) {
    const auto [first, end] = graph.RowRuns(y);
    for (int r = first; r < end; ++r) {
      if (graph.label(r) >= 0) continue;
      graph.Search(r, y, next_label, [&](int ry, const Run& run) {
        int* row = labels.data() + static_cast<size_t>(ry) * w;
        std::fill(row + run.x0, row + run.x1 + 1, next_label);
        return true;
      });
      ++next_label;
    }
  }
  return labels;
}

std::vector<int> LabelFreeComponents(const PlanningGrid& grid) {
  return LabelComponents(BlockedMask::Of(grid), Connectivity::kNoCornerCutting);
}

}  // namespace entropy_explorer::planning
