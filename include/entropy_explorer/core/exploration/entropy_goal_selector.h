#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/exploration/cell_search.h"
#include "entropy_explorer/core/exploration/entropy_layers.h"
#include "entropy_explorer/core/exploration/searching_goal_selector.h"

namespace entropy_explorer::exploration {

/// Parameters of the report's entropy-gradient goal selection (SPEC section 6), with its
/// defaults.
struct EntropyGoalSelectorConfig {
  EntropyLayersConfig layers;
  double visit_decay = 0.995;   ///< V *= visit_decay once per selection cycle; in (0, 1]
  double visit_radius_m = 1.0;  ///< cells within this of the robot get V = 1 each cycle; >= 0
  /// Candidates: the top_k cells by G among those passing the filters; 0 = no limit.
  int top_k = 500;
  /// Candidates also need G >= g_min (G is in [0, 1]); 0 = any G > 0.
  double g_min = 0.0;
  double max_occupancy = 0.7;    ///< skip cells with P > this; in [0, 1]
  double min_distance_m = 0.5;   ///< skip cells closer to the robot than this
  double max_distance_m = 12.0;  ///< and farther than this; > min_distance_m
  /// When no cell passes the filters within max_distance_m, the cycle ranks again with this
  /// distance limit (the result's source is then kWiderWindow), m; 0 = off, else finite and
  /// > max_distance_m.
  double wider_max_distance_m = 36.0;
  double w_info = 1.0;           ///< weight of the information term G / d; >= 0
  double w_visit = 0.8;          ///< visit penalty (1 - w_visit V); in [0, 1] so the factor is >= 0
  double w_beacon = 0.05;        ///< weight of Omega; >= 0
  /// Beacon distances below this count as this in Omega (a beacon on a cell centre would give
  /// 1/0). > 0.
  double beacon_distance_floor_m = 0.1;
  GoalSearchConfig search;

  /// Every problem found, each naming the field and its value; empty when valid.
  ValidationErrors Validate() const;
};

/// One scored candidate cell.
struct EntropyCandidate {
  Cell cell = Cell::Zero();
  int index = 0;  ///< row-major cell index (the tie-breaker)
  GoalScore terms;
};

/// Candidates of one cycle, best first.
struct EntropyRanking {
  SelectionStatus status = SelectionStatus::kNoCandidates;  ///< kOk when candidates exist
  Cell start = Cell::Zero();  ///< the planning start cell (valid unless robot outside/blocked)
  std::vector<EntropyCandidate> candidates;
};

/// The report's "entropy-informed exploration goal selection with visit memory" (SPEC
/// section 6): H per cell, 3x3 mean, Sobel magnitude G scaled to [0, 1]; visit grid V decayed
/// by visit_decay per cycle and set to 1 within visit_radius_m of the robot; candidates are
/// cells with G > 0 (and >= g_min), P <= max_occupancy, min_distance_m <= d <= max_distance_m,
/// not blacklisted (and, with search.reachability_prefilter, connected to the robot in the
/// planning grid), of which the top_k by G are scored
///   s = w_info (G / d) (1 - w_visit V) + w_beacon sum_i 1 / |b_i - p_c|.
/// The goal is the best-scoring candidate A* reaches: candidates are tried in score order (ties
/// by lower cell index) with at most search.max_plans_per_cycle A* calls; each one A* cannot
/// reach is blacklisted (search.blacklist_*), and candidates near it are skipped.
/// When no cell passes the filters, the candidates are ranked again with wider_max_distance_m
/// instead of max_distance_m (SelectionResult::source = kWiderWindow).
/// The filters come before the top-k cut (the report scores "a subset of cells with high G"):
/// otherwise distant edges of equal G would fill the subset and leave no candidate in range.
/// Not thread-safe.
class EntropyGoalSelector : public SearchingGoalSelector {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit EntropyGoalSelector(const EntropyGoalSelectorConfig& config = {});

  /// One cycle: UpdateVisits, Rank, then A* over the ranked candidates.
  SelectionResult Select(const mapping::OccupancyGrid& map,
                         const planning::PlanningGrid& planning_grid, const Vec2& robot,
                         const std::vector<Vec2>& beacons) override;
  const char* name() const override { return "entropy"; }

  /// Step 4: aligns V with `info` (values kept by position when the grid grew; reset when the
  /// resolution changed), decays it and marks the disc around `robot`.
  void UpdateVisits(const GridInfo& info, const Vec2& robot);
  /// Steps 1-3, 5, 6 without A* and without changing the visit memory or the cycle: computes
  /// the layers and returns the scored candidates, best first. Same contract as Select.
  /// `max_distance_m` replaces config().max_distance_m when given (> min_distance_m).
  EntropyRanking Rank(const mapping::OccupancyGrid& map,
                      const planning::PlanningGrid& planning_grid, const Vec2& robot,
                      const std::vector<Vec2>& beacons,
                      std::optional<double> max_distance_m = std::nullopt);
  /// Step 6 for one cell: the score terms of a cell with gradient G and visit value V.
  GoalScore Score(double gradient, double visit, const Vec2& cell_center, const Vec2& robot,
                  const std::vector<Vec2>& beacons) const;

  const EntropyGoalSelectorConfig& config() const { return config_; }
  /// H, Hs, G of the last Rank/Select.
  const EntropyLayers& layers() const { return layers_; }
  /// V, CV_32F over visit_info(); empty before the first cycle.
  const cv::Mat& visits() const { return visits_; }
  const GridInfo& visit_info() const { return visit_info_; }
  /// s of the cells scored by the last Rank/Select, NaN elsewhere (CV_32F over layers().info).
  const cv::Mat& scores() const { return scores_; }
  /// Largest s in scores() (0 when none), e.g. the full scale for publishing.
  double max_score() const { return max_score_; }

 private:
  /// Sizes scores_ to `info` and resets the cells the last Rank scored to NaN.
  void ClearScores(const GridInfo& info);
  /// Fills row_range_ (per row of `box`: the columns within max_distance of `robot`) and pass_
  /// (bit 0: the cell passes every filter; bit 1: it passes and its G >= guess).
  void MarkPassingCells(const mapping::OccupancyGrid& map, const Vec2& robot, double max_distance,
                        const CellRange& box, float guess);
  /// Lists into eligible_ the passing cells that can be among the top_k; returns how many.
  size_t ListEligible(const GridInfo& info, const CellRange& box, float guess);
  /// Cuts the listing to the top_k by G and records kth_gradient_; returns the new count.
  size_t KeepTopK(size_t count);
  /// Scores the first `count` listed cells (into scores_ and scored_candidates_) and appends
  /// them to ranking->candidates, best first.
  void ScoreListed(const GridInfo& info, const Vec2& robot, const std::vector<Vec2>& beacons,
                   bool have_visits, size_t count, EntropyRanking* ranking);

  EntropyGoalSelectorConfig config_;
  EntropyLayers layers_;
  GridInfo visit_info_;
  cv::Mat visits_;
  cv::Mat scores_;
  double max_score_ = 0.0;
  const std::vector<std::uint8_t>* reachable_ = nullptr;  ///< this cycle's, from cache()
  std::vector<std::uint8_t> blacklisted_;
  std::vector<std::uint8_t> all_reachable_;  ///< a row of ones when the prefilter is off
  struct Eligible {
    float gradient;
    int index;
  };
  // Scratch buffers kept between cycles: no allocation per cycle.
  std::vector<Eligible> eligible_;
  std::vector<double> dx2_;
  std::vector<std::uint8_t> pass_;  ///< the candidate filters' outcome per cell of the box
  std::vector<std::pair<int, int>> row_range_;  ///< per box row: columns within max_distance_m
  /// The last cycle's top_k-th G (0 = none): the levels of this cycle's candidate listing.
  float kth_gradient_ = 0.0f;
  struct SortKey {
    double score;
    int index;
    int position;  ///< in scored_candidates_
  };
  std::vector<SortKey> sort_keys_;
  /// The candidates scored by the last Rank, in listing order: their cells hold a score in
  /// scores_ (reset to NaN by the next Rank).
  std::vector<EntropyCandidate> scored_candidates_;
};

}  // namespace entropy_explorer::exploration
