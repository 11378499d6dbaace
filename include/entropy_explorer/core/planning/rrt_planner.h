#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/plan_result.h"
#include "entropy_explorer/core/planning/planning_grid.h"
#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::planning {

struct RrtConfig {
  double goal_bias = 0.1;     ///< probability of sampling the goal instead of a uniform point
  double step_m = 0.5;        ///< longest tree edge, metres
  long max_iterations = 5000; ///< samples drawn before giving up with kIterationLimit
  std::uint64_t seed = 0;     ///< master seed; the stream is DeriveSeed(seed, "rrt")
  bool smooth = true;         ///< shortcut the path by line of sight (path_smoothing.h)

  ValidationErrors Validate() const;
};

/// RRT on a PlanningGrid (SPEC section 6 "RRT"): samples uniformly over the grid's extent (the
/// goal with probability goal_bias), extends the nearest tree node by at most step_m, and keeps
/// the edge when points interpolated every resolution / 2 along it all lie in free cells. The
/// goal is joined when a new node is within step_m of it with a free edge. The path is then
/// shortcut greedily with SegmentClear() (supercover), so shortcuts are conservative while the
/// remaining tree edges are as safe as the interpolation.
///
/// Before sampling, a flood fill on the 8-connected grid without corner cutting decides
/// reachability: kNoPath when the goal cell is not reachable (no samples are drawn), otherwise
/// kIterationLimit when max_iterations samples do not connect. Extra cell costs are ignored.
/// The random stream persists across calls (reproducible for a fixed sequence of queries).
/// Not thread-safe.
class RrtPlanner {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit RrtPlanner(const RrtConfig& config = RrtConfig());

  /// Plans between the centres of cells `start` and `goal`.
  PlanResult Plan(const PlanningGrid& grid, const Cell& start, const Cell& goal);
  /// Plans between points in the map frame, metres; the path starts at `start` and ends at
  /// `goal` exactly. A malformed grid is a broken contract: std::invalid_argument.
  PlanResult PlanWorld(const PlanningGrid& grid, const Vec2& start, const Vec2& goal);

  const RrtConfig& config() const { return config_; }

 private:
  /// The SPEC's edge check: samples every resolution / 2 from a to b (both ends included).
  bool EdgeFree(const PlanningGrid& grid, const Vec2& a, const Vec2& b) const;

  RrtConfig config_;
  std::mt19937_64 rng_;
};

}  // namespace entropy_explorer::planning
