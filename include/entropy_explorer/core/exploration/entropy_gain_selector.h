#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/exploration/searching_goal_selector.h"

namespace entropy_explorer::exploration {

struct EntropyGainSelectorConfig {
  /// Half side of the square sensor footprint whose summed entropy is a candidate's gain, m;
  /// > 0. Smaller than the LiDAR range (5 m): walls occlude most of the far square.
  double footprint_radius_m = 2.0;
  /// lambda of the utility gain * exp(-lambda * path length), 1/m; >= 0 (0 = the largest gain
  /// anywhere, however far). 0.05 (and commit_bonus 1.5) came out best of 0, 0.03, 0.05, 0.07,
  /// 0.1, 0.15, 0.25, 0.5 and 1.0 in time to 95 % coverage over seeds 1-3 of the five
  /// comparison worlds (README, "Comparing goal selectors"; evaluated on seeds 11-20).
  double path_cost_per_m = 0.05;
  /// Candidates closer to the robot than this (straight line) are skipped, m; >= 0.
  double min_distance_m = 0.5;
  /// Frontier cells whose 8-connected frontier cluster has fewer cells are skipped; >= 1.
  int min_cluster_size = 5;
  /// A new goal within this of the previous goal has its utility multiplied by
  /// commit_bonus (keeps the robot on the frontier it was working on), m; >= 0.
  double commit_radius_m = 1.5;
  /// >= 1 (1 = no commitment).
  double commit_bonus = 1.5;
  GoalSearchConfig search;

  /// Every problem found, each naming the field and its value; empty when valid.
  ValidationErrors Validate() const;
};

/// A variant of the entropy selector beside the report's (which stays `entropy`): a goal is
/// worth the entropy it can remove, discounted by the path it takes to get there.
/// - Candidates are frontier cells (FrontierMask: observed free cells next to a never-observed
///   one) in clusters of at least min_cluster_size cells, reachable from the robot in the
///   planning grid, not blacklisted, at least min_distance_m from the robot. (The report's
///   candidates, high-gradient cells, include unknown cells behind walls and on obstacle
///   rims that the robot can never stand on.)
/// - Gain I_c = sum of H over the (2r+1)-cell square around c, r = footprint_radius_m (an
///   unnormalised box filter of the entropy layer: the information a scan from c could remove
///   at most), counting only cells connected to the robot through cells not known to be
///   occupied (4-connected): unknown space behind mapped walls, such as the margin outside
///   the world's boundary, can never be seen and adds nothing.
/// - Path length D_c = the shortest 8-connected path from the robot's start cell in the
///   planning grid (one Dijkstra wavefront per cycle with A*'s moves and costs, so D_c is the
///   length A* would find, extra costs included; the report uses the straight line d).
/// - Utility U_c = I_c exp(-path_cost_per_m D_c) (the next-best-view utility of
///   Gonzalez-Banos and Latombe), times commit_bonus within commit_radius_m of the previous
///   goal. The goal is the best U (ties by lower cell index); A* plans to it (tried in utility
///   order, at most search.max_plans_per_cycle calls; failures are blacklisted).
/// Score terms: distance_m = D_c, score = U_c, gradient = I_c / (ln 2 (2r+1)^2) (the share
/// of the footprint that is unknown), visit = beacon_term = 0.
/// Not thread-safe.
class EntropyGainSelector : public SearchingGoalSelector {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit EntropyGainSelector(const EntropyGainSelectorConfig& config = {});

  SelectionResult Select(const mapping::OccupancyGrid& map,
                         const planning::PlanningGrid& planning_grid, const Vec2& robot,
                         const std::vector<Vec2>& beacons) override;
  const char* name() const override { return "entropy_gain"; }

  const EntropyGainSelectorConfig& config() const { return config_; }
  /// Gain I per cell of the last cycle (CV_32F, nats, map-sized).
  const cv::Mat& gain() const { return gain_; }
  /// Path length from the last cycle's start cell per cell, m; +inf where unreachable
  /// (row-major over the map's GridInfo).
  const std::vector<double>& path_length() const { return path_length_; }

 private:
  EntropyGainSelectorConfig config_;
  bool has_previous_goal_ = false;
  Vec2 previous_goal_ = Vec2::Zero();
  cv::Mat entropy_;
  cv::Mat gain_;
  std::vector<double> path_length_;
  planning::PlanningGrid open_;  ///< blocked = known occupied (no inflation)
  std::vector<std::uint8_t> observable_;
  std::vector<std::uint8_t> frontier_;
  std::vector<std::uint8_t> in_cluster_;
  std::vector<std::uint8_t> blacklisted_;
};

}  // namespace entropy_explorer::exploration
