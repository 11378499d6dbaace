#include "entropy_explorer/core/slam2d/scan_matcher.h"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "entropy_explorer/core/slam2d/se2.h"

namespace entropy_explorer::slam2d {
namespace {

/// The cells of the points seen from (x, y, yaw), in `info`'s cell coordinates.
void PointCells(const GridInfo& info, const PointCloud2& points, double x, double y, double yaw,
                std::vector<Cell>* cells) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double inv = 1.0 / info.resolution_m;
  cells->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2& p = points[i];
    const double px = x + c * p.x() - s * p.y();
    const double py = y + s * p.x() + c * p.y();
    (*cells)[i] = Cell(static_cast<int>(std::floor((px - info.origin.x()) * inv)),
                       static_cast<int>(std::floor((py - info.origin.y()) * inv)));
  }
}

/// ceres::Grid2D-like view of a ScoreGrid: row = y, column = x, cell centres at integers.
struct ScoreGridAdapter {
  enum { DATA_DIMENSION = 1 };
  const ScoreGrid* grid;
  void GetValue(int row, int col, double* f) const { *f = grid->At(col, row); }
};

/// Residual i: scale * (1 - s(T p_i)) with s bicubic between cell centres.
class OccupiedSpaceCost {
 public:
  OccupiedSpaceCost(const ceres::BiCubicInterpolator<ScoreGridAdapter>* interpolator,
                    const GridInfo& info, const PointCloud2* points, double scale)
      : interpolator_(interpolator), info_(info), points_(points), scale_(scale) {}

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(pose[2]);
    const T s = sin(pose[2]);
    const double inv = 1.0 / info_.resolution_m;
    for (std::size_t i = 0; i < points_->size(); ++i) {
      const Vec2& p = (*points_)[i];
      const T x = pose[0] + c * p.x() - s * p.y();
      const T y = pose[1] + s * p.x() + c * p.y();
      const T col = (x - info_.origin.x()) * inv - 0.5;
      const T row = (y - info_.origin.y()) * inv - 0.5;
      T value;
      interpolator_->Evaluate(row, col, &value);
      residual[i] = scale_ * (1.0 - value);
    }
    return true;
  }

 private:
  const ceres::BiCubicInterpolator<ScoreGridAdapter>* interpolator_;
  GridInfo info_;
  const PointCloud2* points_;
  double scale_;
};

/// Pulls the pose towards a prior: weights times the differences of x, y and yaw.
class PriorCost {
 public:
  PriorCost(const Pose2& prior, double translation_weight, double rotation_weight)
      : prior_(prior), tw_(translation_weight), rw_(rotation_weight) {}
  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    residual[0] = tw_ * (pose[0] - prior_.x);
    residual[1] = tw_ * (pose[1] - prior_.y);
    residual[2] = rw_ * (pose[2] - prior_.yaw);
    return true;
  }

 private:
  Pose2 prior_;
  double tw_;
  double rw_;
};

}  // namespace

void UpdateScoreGrid(const localization::LikelihoodField& field, std::vector<float>* last_table,
                     ScoreGrid* grid) {
  const std::vector<float>& table = field.table();
  const double top = field.LogLikelihoodAt(0.0);
  grid->outside = static_cast<float>(std::exp(field.unknown_value() - top));
  const bool same = grid->info == field.info() && last_table->size() == table.size() &&
                    grid->score.size() == table.size();
  if (!same) {
    grid->info = field.info();
    grid->score.assign(table.size(), 0.0f);
    last_table->assign(table.size(), std::numeric_limits<float>::quiet_NaN());
  }
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i] != (*last_table)[i]) {  // NaN at first: every cell
      (*last_table)[i] = table[i];
      grid->score[i] = static_cast<float>(std::exp(table[i] - top));
    }
  }
}

double MeanScore(const ScoreGrid& grid, const PointCloud2& points, const Pose2& pose) {
  if (points.empty()) return 0.0;
  std::vector<Cell> cells;
  PointCells(grid.info, points, pose.x, pose.y, pose.yaw, &cells);
  double sum = 0.0;
  for (const Cell& c : cells) sum += grid.At(c.x(), c.y());
  return sum / static_cast<double>(points.size());
}

double AngularStep(const GridInfo& info, const PointCloud2& points, const SearchWindow& window) {
  if (window.angular_step_rad > 0.0) return window.angular_step_rad;
  double r = 0.0;
  for (const Vec2& p : points) r = std::max(r, p.norm());
  if (r <= info.resolution_m) return std::max(window.angular_rad, 1e-3);
  return std::max(1e-3, std::acos(1.0 - info.resolution_m * info.resolution_m / (2.0 * r * r)));
}

MatchResult CorrelativeMatch(const ScoreGrid& grid, const PointCloud2& points, const Pose2& guess,
                             const SearchWindow& window) {
  MatchResult best{guess, -1.0};
  if (points.empty() || grid.info.width == 0) return MatchResult{guess, 0.0};
  const double step = AngularStep(grid.info, points, window);
  const int k_max = static_cast<int>(std::ceil(window.angular_rad / step - 1e-9));
  const int l_max = static_cast<int>(std::ceil(window.linear_m / grid.info.resolution_m - 1e-9));
  std::vector<Cell> cells;
  const double inv_n = 1.0 / static_cast<double>(points.size());
  const double res = grid.info.resolution_m;
  const int side = 2 * l_max + 1;
  // Per heading, the summed score of every offset: each point adds the side x side block of
  // cells around it (rows are contiguous), points in their order, so each sum adds the same
  // terms in the same order as a loop over offsets would.
  std::vector<double> sums(static_cast<std::size_t>(side) * side);
  const int width = grid.info.width;
  double best_value = -1.0;
  for (int k = -k_max; k <= k_max; ++k) {
    const double yaw = guess.yaw + k * step;
    PointCells(grid.info, points, guess.x, guess.y, yaw, &cells);
    std::fill(sums.begin(), sums.end(), 0.0);
    for (const Cell& c : cells) {
      const bool inside = c.x() - l_max >= 0 && c.y() - l_max >= 0 &&
                          c.x() + l_max < width && c.y() + l_max < grid.info.height;
      for (int dy = -l_max; dy <= l_max; ++dy) {
        double* row_sums = sums.data() + static_cast<std::size_t>(dy + l_max) * side;
        if (inside) {
          const float* row = grid.score.data() +
                             static_cast<std::size_t>(c.y() + dy) * width + (c.x() - l_max);
          for (int i = 0; i < side; ++i) row_sums[i] += row[i];
        } else {
          for (int dx = -l_max; dx <= l_max; ++dx) {
            row_sums[dx + l_max] += grid.At(c.x() + dx, c.y() + dy);
          }
        }
      }
    }
    const double angular = window.rotation_penalty * (k * step) * (k * step);
    for (int dy = -l_max; dy <= l_max; ++dy) {
      for (int dx = -l_max; dx <= l_max; ++dx) {
        const double mean = sums[static_cast<std::size_t>(dy + l_max) * side + dx + l_max] * inv_n;
        const double value =
            mean * std::exp(-(window.translation_penalty * res * res * (dx * dx + dy * dy) +
                              angular));
        if (value > best_value) {
          best_value = value;
          best.score = mean;
          best.pose = Pose2{guess.x + dx * res, guess.y + dy * res, NormalizeAngle(yaw)};
        }
      }
    }
  }
  return best;
}

ValidationErrors RefineConfig::Validate() const {
  ValidationErrors e;
  if (!(std::isfinite(translation_weight) && translation_weight >= 0.0)) {
    e.push_back("translation_weight must be >= 0, got " + std::to_string(translation_weight));
  }
  if (!(std::isfinite(rotation_weight) && rotation_weight >= 0.0)) {
    e.push_back("rotation_weight must be >= 0, got " + std::to_string(rotation_weight));
  }
  if (max_iterations < 1) {
    e.push_back("max_iterations must be >= 1, got " + std::to_string(max_iterations));
  }
  return e;
}

MatchResult RefineMatch(const ScoreGrid& grid, const PointCloud2& points, const Pose2& initial,
                        const Pose2& prior, const RefineConfig& config) {
  if (points.empty() || grid.info.width == 0) return MatchResult{initial, 0.0};
  const ScoreGridAdapter adapter{&grid};
  const ceres::BiCubicInterpolator<ScoreGridAdapter> interpolator(adapter);
  double pose[3] = {initial.x, initial.y, initial.yaw};
  // The prior's heading on the same branch as the initial one.
  Pose2 near_prior = prior;
  near_prior.yaw = initial.yaw + NormalizeAngle(prior.yaw - initial.yaw);

  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  auto* occupied = new ceres::AutoDiffCostFunction<OccupiedSpaceCost, ceres::DYNAMIC, 3>(
      new OccupiedSpaceCost(&interpolator, grid.info, &points,
                            1.0 / std::sqrt(static_cast<double>(points.size()))),
      static_cast<int>(points.size()));
  problem.AddResidualBlock(occupied, nullptr, pose);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 3, 3>(new PriorCost(
                               near_prior, config.translation_weight, config.rotation_weight)),
                           nullptr, pose);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = config.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  const Pose2 result{pose[0], pose[1], NormalizeAngle(pose[2])};
  return MatchResult{result, MeanScore(grid, points, result)};
}

BranchAndBoundMatcher::BranchAndBoundMatcher(const ScoreGrid& grid, int depth,
                                             double max_linear_m)
    : info_(grid.info), depth_(depth) {
  if (depth < 1) throw std::invalid_argument("BranchAndBoundMatcher: depth must be >= 1");
  if (!(std::isfinite(max_linear_m) && max_linear_m >= 0.0)) {
    throw std::invalid_argument("BranchAndBoundMatcher: max_linear_m must be >= 0");
  }
  if (grid.info.width <= 0 || grid.info.height <= 0 ||
      grid.score.size() != static_cast<std::size_t>(grid.info.NumCells())) {
    throw std::invalid_argument("BranchAndBoundMatcher: empty or inconsistent score grid");
  }
  max_offset_ = static_cast<int>(std::ceil(max_linear_m / info_.resolution_m - 1e-9));
  // Wide enough that every read within max_offset of a point moved into [max_offset,
  // stride - 1 - max_offset - 2^depth] from the padding's edge stays where every level is 0.
  pad_ = 2 * max_offset_ + (1 << depth) + 1;
  stride_ = info_.width + 2 * pad_;
  rows_ = info_.height + 2 * pad_;
  const std::size_t cells = static_cast<std::size_t>(stride_) * rows_;
  levels_.assign(depth + 1, std::vector<std::uint8_t>(cells, 0));
  for (int y = 0; y < info_.height; ++y) {
    for (int x = 0; x < info_.width; ++x) {
      const double v = grid.score[static_cast<std::size_t>(y) * info_.width + x];
      levels_[0][static_cast<std::size_t>(y + pad_) * stride_ + x + pad_] =
          static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
    }
  }
  for (int h = 1; h <= depth; ++h) {
    const int half = 1 << (h - 1);
    const std::vector<std::uint8_t>& below = levels_[h - 1];
    std::vector<std::uint8_t>& level = levels_[h];
    for (int y = 0; y < rows_; ++y) {
      for (int x = 0; x < stride_; ++x) {
        const auto at = [&](int xx, int yy) -> int {
          return (xx < stride_ && yy < rows_) ? below[static_cast<std::size_t>(yy) * stride_ + xx]
                                              : 0;
        };
        level[static_cast<std::size_t>(y) * stride_ + x] = static_cast<std::uint8_t>(
            std::max(std::max(at(x, y), at(x + half, y)),
                     std::max(at(x, y + half), at(x + half, y + half))));
      }
    }
  }
}

std::size_t BranchAndBoundMatcher::MemoryUsage() const {
  std::size_t bytes = 0;
  for (const auto& level : levels_) bytes += level.size();
  return bytes;
}

std::optional<MatchResult> BranchAndBoundMatcher::Match(const PointCloud2& points,
                                                        const Pose2& guess,
                                                        const SearchWindow& window,
                                                        double min_score) const {
  if (points.empty()) return std::nullopt;
  const double step = AngularStep(info_, points, window);
  const int k_max = static_cast<int>(std::ceil(window.angular_rad / step - 1e-9));
  const int l_max = std::min(
      max_offset_, static_cast<int>(std::ceil(window.linear_m / info_.resolution_m - 1e-9)));
  const int n = static_cast<int>(points.size());
  const int min_sum = static_cast<int>(std::ceil(min_score * 255.0 * n - 1e-9));

  // Per heading, each point's padded index (clamped into the padding's outer cells).
  std::vector<std::vector<int>> indices(2 * k_max + 1);
  std::vector<Cell> cells;
  std::vector<Candidate> top;
  const int top_stride = 1 << depth_;
  for (int k = -k_max; k <= k_max; ++k) {
    PointCells(info_, points, guess.x, guess.y, guess.yaw + k * step, &cells);
    std::vector<int>& idx = indices[k + k_max];
    idx.resize(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const int x = std::clamp(cells[i].x() + pad_, 0, stride_ - 1);
      const int y = std::clamp(cells[i].y() + pad_, 0, rows_ - 1);
      // Offsets reach -l_max .. l_max + 2^depth: keep a clamped point inside the array.
      const int xs = std::clamp(x, l_max, stride_ - 1 - l_max - top_stride);
      const int ys = std::clamp(y, l_max, rows_ - 1 - l_max - top_stride);
      idx[i] = ys * stride_ + xs;
    }
    for (int dy = -l_max; dy <= l_max; dy += top_stride) {
      for (int dx = -l_max; dx <= l_max; dx += top_stride) {
        const int score = ScoreAt(depth_, idx, dx, dy);
        if (score >= min_sum) top.push_back(Candidate{k + k_max, dx, dy, score});
      }
    }
  }
  const auto by_score = [](const Candidate& a, const Candidate& b) { return a.score > b.score; };
  std::sort(top.begin(), top.end(), by_score);

  int best_score = min_sum - 1;
  std::optional<Candidate> best;
  std::function<void(const std::vector<Candidate>&, int)> branch =
      [&](const std::vector<Candidate>& candidates, int h) {
        for (const Candidate& candidate : candidates) {
          if (candidate.score <= best_score) return;  // sorted: nothing better follows
          if (h == 0) {
            best_score = candidate.score;
            best = candidate;
            return;
          }
          const int half = 1 << (h - 1);
          std::vector<Candidate> children;
          children.reserve(4);
          for (int b = 0; b <= half; b += half) {
            for (int a = 0; a <= half; a += half) {
              const int dx = candidate.dx + a, dy = candidate.dy + b;
              if (dx > l_max || dy > l_max) continue;
              const int score = ScoreAt(h - 1, indices[candidate.angle], dx, dy);
              if (score > best_score) children.push_back(Candidate{candidate.angle, dx, dy, score});
            }
          }
          std::sort(children.begin(), children.end(), by_score);
          branch(children, h - 1);
        }
      };
  branch(top, depth_);
  if (!best) return std::nullopt;
  const Pose2 pose{guess.x + best->dx * info_.resolution_m, guess.y + best->dy * info_.resolution_m,
                   NormalizeAngle(guess.yaw + (best->angle - k_max) * step)};
  return MatchResult{pose, best->score / (255.0 * n)};
}

}  // namespace entropy_explorer::slam2d
