#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/localization/likelihood_field.h"

namespace entropy_explorer::slam2d {

/// A scan's returns as points in the robot's frame (base_link), metres.
using PointCloud2 = std::vector<Vec2>;

/// Per cell a match score in [0, 1]: 1 on an obstacle, falling with the distance to the nearest
/// one as the likelihood field's Gaussian (the field's table relative to its value at distance
/// 0), row-major on `info`. Cells outside the grid score `outside`.
struct ScoreGrid {
  GridInfo info;
  std::vector<float> score;
  float outside = 0.0f;

  float At(int x, int y) const {
    return (x >= 0 && y >= 0 && x < info.width && y < info.height)
               ? score[static_cast<std::size_t>(y) * info.width + x]
               : outside;
  }
};

/// Brings `grid` up to `field` (same geometry afterwards): score = exp(table - table(0)).
/// Only cells whose table value changed since the last call with this `grid` and
/// `last_table` are recomputed (`last_table` keeps the table seen; pass the same vector each
/// time, empty at first). Unknown cells score as the field's unknown value does.
void UpdateScoreGrid(const localization::LikelihoodField& field, std::vector<float>* last_table,
                     ScoreGrid* grid);

/// A search window around a guess: +-linear_m in x and y, +-angular_rad in heading, headings
/// `angular_step_rad` apart (0: the step that moves the farthest point by one cell).
/// CorrelativeMatch weighs a candidate's mean score by exp(-(translation_penalty |dt|^2 +
/// rotation_penalty dyaw^2)) (per m^2, per rad^2) of its offset from the guess, so that along a
/// corridor, where many poses score alike, the one nearest the guess wins.
struct SearchWindow {
  double linear_m = 0.1;
  double angular_rad = 0.1;
  double angular_step_rad = 0.0;
  double translation_penalty = 0.0;
  double rotation_penalty = 0.0;
};

struct MatchResult {
  Pose2 pose;          ///< the scan's pose in the grid's frame
  double score = 0.0;  ///< mean score of the points at `pose`, in [0, 1]
};

/// Mean of the grid's score at the points seen from `pose` (nearest cell); 0 for no points.
double MeanScore(const ScoreGrid& grid, const PointCloud2& points, const Pose2& pose);

/// The heading step of SearchWindow::angular_step_rad == 0: the angle that moves the point
/// farthest from the origin by one cell (at least 1e-3 rad).
double AngularStep(const GridInfo& info, const PointCloud2& points, const SearchWindow& window);

/// Exhaustive correlative search (Olson 2009) of the window on the grid's cells: every
/// translation a whole number of cells from the guess, every heading step; the pose with the
/// highest mean score after the window's penalty (ties: the first found). The result's score is
/// the mean score without the penalty.
MatchResult CorrelativeMatch(const ScoreGrid& grid, const PointCloud2& points, const Pose2& guess,
                             const SearchWindow& window);

/// Weights of RefineMatch's cost, of the form of Cartographer's Ceres scan matcher (Hess et al.
/// 2016): sum over points of (1 - s(T p))^2 / n (s bicubic-interpolated), plus
/// translation_weight^2 |t - t_prior|^2 and rotation_weight^2 (yaw - yaw_prior)^2. The defaults
/// were chosen on the Intel log (README): a weaker pull to the odometry's position than
/// Cartographer's 10 / 40 lets the scan correct odometry that jumps.
struct RefineConfig {
  double translation_weight = 1.0;
  double rotation_weight = 8.0;
  int max_iterations = 20;
  ValidationErrors Validate() const;
};

/// Least-squares refinement of a pose on the smooth score surface (Ceres, Levenberg-Marquardt),
/// starting from `initial`, pulled towards `prior`. The result's score is MeanScore there.
MatchResult RefineMatch(const ScoreGrid& grid, const PointCloud2& points, const Pose2& initial,
                        const Pose2& prior, const RefineConfig& config);

/// Branch and bound over a large window (Hess et al. 2016, section V): a pyramid of grids whose
/// level h holds, per cell, the maximum score of the 2^h x 2^h cells above and right of it, so
/// that a level-h candidate's summed score bounds every finer candidate it covers. Returns the
/// same best cell-aligned pose as the exhaustive search would (scores quantised to 1/255), or
/// nullopt when no pose reaches `min_score`.
class BranchAndBoundMatcher {
 public:
  /// `depth` >= 1 levels above the grid itself; searches reach at most `max_linear_m` from
  /// the guess (a larger window is cut to it). Throws std::invalid_argument for depth < 1, a
  /// negative reach or an empty grid.
  BranchAndBoundMatcher(const ScoreGrid& grid, int depth, double max_linear_m);

  std::optional<MatchResult> Match(const PointCloud2& points, const Pose2& guess,
                                   const SearchWindow& window, double min_score) const;

  const GridInfo& info() const { return info_; }
  std::size_t MemoryUsage() const;

 private:
  struct Candidate {
    int angle = 0;  ///< index into the headings
    int dx = 0;     ///< offset from the guess, cells
    int dy = 0;
    int score = 0;  ///< sum of quantised scores
  };
  /// Sum of level h at the points' padded indices shifted by (dx, dy) cells.
  int ScoreAt(int h, const std::vector<int>& indices, int dx, int dy) const {
    const std::uint8_t* level = levels_[h].data() + dy * stride_ + dx;
    int sum = 0;
    for (const int i : indices) sum += level[i];
    return sum;
  }

  GridInfo info_;
  int depth_;
  int max_offset_;  ///< cells
  /// Every level covers the grid plus pad_ cells on each side (stride_ = width + 2 pad_):
  /// enough that a point clamped into the padding reads 0 at every offset a search tries.
  int pad_;
  int stride_;
  int rows_;
  /// Level h at (x, y): the maximum quantised score of cells [x, x + 2^h) x [y, y + 2^h).
  std::vector<std::vector<std::uint8_t>> levels_;
};

}  // namespace entropy_explorer::slam2d
