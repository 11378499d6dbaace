#pragma once

#include <cstddef>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::slam2d {

/// How Optimize() went.
struct OptimizeSummary {
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  bool converged = false;
};

/// A 2D pose graph (Ceres, sparse): submap poses and node (scan) poses in the map frame, tied by
/// relative-pose constraints, each weighted by 1 / sigma per component. A constraint's error is
/// Between(from, to) against its measurement: x and y in `from`'s frame, the heading wrapped.
/// Loop closures get a Huber loss so that one wrong match cannot bend the whole map. The first
/// submap stays fixed (the gauge).
class PoseGraph {
 public:
  enum class Kind { kSubmapToNode, kLoopClosure, kOdometry };
  /// An aggregate: {kind, from, to, measurement, sigma_translation_m, sigma_rotation_rad}.
  struct Constraint {
    Kind kind = Kind::kSubmapToNode;
    int from = 0;  ///< submap index (kSubmapToNode, kLoopClosure) or node index (kOdometry)
    int to = 0;    ///< node index
    Pose2 measurement;  ///< `to` in the frame of `from`
    double sigma_translation_m = 0.05;
    double sigma_rotation_rad = 0.01;
  };

  int AddSubmap(const Pose2& pose);
  int AddNode(const Pose2& pose);
  /// Throws std::invalid_argument for an index out of range or a sigma <= 0.
  void AddConstraint(const Constraint& constraint);

  /// Runs Levenberg-Marquardt from the current poses (at most `max_iterations`), and writes the
  /// result back. `huber_scale` is in units of sigma.
  OptimizeSummary Optimize(int max_iterations, double huber_scale);

  const Pose2& submap(int i) const { return submaps_[i]; }
  const Pose2& node(int i) const { return nodes_[i]; }
  int num_submaps() const { return static_cast<int>(submaps_.size()); }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  const std::vector<Constraint>& constraints() const { return constraints_; }
  /// Sum of squared weighted errors of the current poses (no loss function), / 2 as Ceres.
  double Cost() const;

 private:
  std::vector<Pose2> submaps_;
  std::vector<Pose2> nodes_;
  std::vector<Constraint> constraints_;
};

}  // namespace entropy_explorer::slam2d
