#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/planning/planning_grid.h"
#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::planning {

struct QuerySamplerConfig {
  int count = 50;               ///< queries to sample, > 0
  double min_distance_m = 1.0;  ///< straight-line start-goal distance at least this, >= 0
  long max_attempts = 100000;   ///< draws before giving up (fewer queries returned), > 0

  /// Every problem found, each naming the field and its value; empty when valid.
  ValidationErrors Validate() const;
};

struct PlanningQuery {
  Cell start;
  Cell goal;
};

/// Random start/goal pairs for comparing planners on a built map (the report's appendix: A* vs
/// RRT). Both cells are drawn uniformly from `candidates` (cells with candidates[i] != 0, e.g.
/// the observed free cells) that are not blocked in `grid`; a pair is kept when the goal is
/// reachable from the start on the 8-connected grid without corner cutting (the reachability
/// of Reachable(), by one LabelFreeComponents instead of a fill per pair) and
/// the two are at least min_distance_m apart. Reproducible: the stream is
/// DeriveSeed(seed, "planning_queries"). Returns fewer than `count` pairs (possibly none) when
/// max_attempts draws do not find them. Throws std::invalid_argument when the config is invalid,
/// `candidates` does not have grid.info.NumCells() entries or the grid is malformed.
std::vector<PlanningQuery> SampleReachableQueries(const PlanningGrid& grid,
                                                  const std::vector<std::uint8_t>& candidates,
                                                  const QuerySamplerConfig& config,
                                                  std::uint64_t seed);

}  // namespace entropy_explorer::planning
