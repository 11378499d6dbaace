#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/exploration/frontier_cells.h"
#include "entropy_explorer/core/exploration/searching_goal_selector.h"

namespace entropy_explorer::exploration {

struct FrontierSelectorConfig {
  /// Clusters with fewer frontier cells are ignored (explore_lite's min_frontier_size, in
  /// cells); >= 1.
  int min_cluster_size = 5;
  /// Goals closer to the robot than this are not chosen (the robot is already there); >= 0.
  double min_distance_m = 0.5;
  GoalSearchConfig search;

  ValidationErrors Validate() const;
};

/// One frontier cluster of the last cycle.
struct FrontierCluster {
  int size = 0;                   ///< frontier cells
  Vec2 centroid = Vec2::Zero();   ///< mean of the cell centres, m
  bool has_goal = false;          ///< false when no cell of it is eligible (blacklisted, too
                                  ///< close, or unreachable with the prefilter)
  Cell goal_cell = Cell::Zero();  ///< eligible cell of the cluster nearest the centroid
};

/// Nearest-frontier baseline (SPEC section 6, as explore_lite): a frontier cell is an observed
/// cell with P < 0.5 (log-odds < 0) that has an unknown (never observed, L == 0) 8-neighbour
/// inside the grid; frontier cells form 8-connected clusters; clusters smaller than
/// min_cluster_size are dropped; each cluster's goal is its centroid snapped to the nearest
/// eligible frontier cell of the cluster. The goal is the cluster whose goal has the shortest
/// A* path from the robot: clusters are tried in order of straight-line distance (a lower bound
/// of the path length), and the search stops once that bound reaches the best path found, so
/// the answer is exact whenever it finishes within search.max_plans_per_cycle A* calls.
/// Clusters A* cannot reach are blacklisted. Not thread-safe.
class FrontierSelector : public SearchingGoalSelector {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit FrontierSelector(const FrontierSelectorConfig& config = {});

  SelectionResult Select(const mapping::OccupancyGrid& map,
                         const planning::PlanningGrid& planning_grid, const Vec2& robot,
                         const std::vector<Vec2>& beacons) override;
  const char* name() const override { return "frontier"; }

  const FrontierSelectorConfig& config() const { return config_; }
  /// Frontier cells of the last cycle (1 = frontier), row-major over the map's GridInfo; the
  /// cache's (GoalSelector::UseCache), valid until its next frontier mask. Empty before the
  /// first cycle.
  const std::vector<std::uint8_t>& frontier_mask() const { return *frontier_; }
  /// Clusters of the last cycle of at least min_cluster_size cells, in order of their first
  /// cell's index.
  const std::vector<FrontierCluster>& clusters() const { return clusters_; }

 private:
  FrontierSelectorConfig config_;
  const std::vector<std::uint8_t> no_frontier_;
  const std::vector<std::uint8_t>* frontier_ = &no_frontier_;
  std::vector<std::uint8_t> visited_;       ///< all zero between cycles
  std::vector<int> visited_cells_;          ///< the cells this cycle marked in visited_
  std::vector<std::uint8_t> blacklisted_;
  std::vector<FrontierCluster> clusters_;
};

}  // namespace entropy_explorer::exploration
