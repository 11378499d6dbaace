#include "entropy_explorer/core/slam2d/pose_graph.h"

#include <ceres/ceres.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/slam2d/se2.h"

namespace entropy_explorer::slam2d {
namespace {

template <typename T>
T WrapAngle(const T& a) {
  using std::atan2;
  using std::cos;
  using std::sin;
  return atan2(sin(a), cos(a));
}

/// Error of Between(from, to) against the measurement, in sigma units.
class RelativePoseCost {
 public:
  RelativePoseCost(const Pose2& measurement, double sigma_t, double sigma_r)
      : m_(measurement), wt_(1.0 / sigma_t), wr_(1.0 / sigma_r) {}

  template <typename T>
  bool operator()(const T* from, const T* to, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(from[2]);
    const T s = sin(from[2]);
    const T dx = to[0] - from[0];
    const T dy = to[1] - from[1];
    residual[0] = wt_ * (c * dx + s * dy - m_.x);
    residual[1] = wt_ * (-s * dx + c * dy - m_.y);
    residual[2] = wr_ * WrapAngle(to[2] - from[2] - m_.yaw);
    return true;
  }

 private:
  Pose2 m_;
  double wt_;
  double wr_;
};

std::array<double, 3> ToArray(const Pose2& p) { return {p.x, p.y, p.yaw}; }

}  // namespace

int PoseGraph::AddSubmap(const Pose2& pose) {
  submaps_.push_back(pose);
  return num_submaps() - 1;
}

int PoseGraph::AddNode(const Pose2& pose) {
  nodes_.push_back(pose);
  return num_nodes() - 1;
}

void PoseGraph::AddConstraint(const Constraint& c) {
  const int from_size = c.kind == Kind::kOdometry ? num_nodes() : num_submaps();
  if (c.from < 0 || c.from >= from_size || c.to < 0 || c.to >= num_nodes()) {
    throw std::invalid_argument("PoseGraph: constraint " + std::to_string(c.from) + " -> " +
                                std::to_string(c.to) + " refers to a pose that does not exist");
  }
  if (!(c.sigma_translation_m > 0.0 && c.sigma_rotation_rad > 0.0)) {
    throw std::invalid_argument("PoseGraph: constraint sigmas must be > 0");
  }
  constraints_.push_back(c);
}

double PoseGraph::Cost() const {
  double cost = 0.0;
  for (const Constraint& c : constraints_) {
    const Pose2& from = c.kind == Kind::kOdometry ? nodes_[c.from] : submaps_[c.from];
    const std::array<double, 3> f = ToArray(from), t = ToArray(nodes_[c.to]);
    double r[3];
    RelativePoseCost(c.measurement, c.sigma_translation_m, c.sigma_rotation_rad)(f.data(),
                                                                                 t.data(), r);
    cost += 0.5 * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  }
  return cost;
}

OptimizeSummary PoseGraph::Optimize(int max_iterations, double huber_scale) {
  OptimizeSummary out;
  if (constraints_.empty() || submaps_.empty()) return out;
  std::vector<std::array<double, 3>> submaps(submaps_.size()), nodes(nodes_.size());
  for (std::size_t i = 0; i < submaps_.size(); ++i) submaps[i] = ToArray(submaps_[i]);
  for (std::size_t i = 0; i < nodes_.size(); ++i) nodes[i] = ToArray(nodes_[i]);

  ceres::Problem problem;
  for (const Constraint& c : constraints_) {
    double* from = c.kind == Kind::kOdometry ? nodes[c.from].data() : submaps[c.from].data();
    ceres::LossFunction* loss =
        c.kind == Kind::kLoopClosure ? new ceres::HuberLoss(huber_scale) : nullptr;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativePoseCost, 3, 3, 3>(
                                 new RelativePoseCost(c.measurement, c.sigma_translation_m,
                                                      c.sigma_rotation_rad)),
                             loss, from, nodes[c.to].data());
  }
  problem.SetParameterBlockConstant(submaps[0].data());

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.converged = summary.termination_type == ceres::CONVERGENCE;

  for (std::size_t i = 0; i < submaps_.size(); ++i) {
    submaps_[i] = Pose2{submaps[i][0], submaps[i][1], NormalizeAngle(submaps[i][2])};
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    nodes_[i] = Pose2{nodes[i][0], nodes[i][1], NormalizeAngle(nodes[i][2])};
  }
  return out;
}

}  // namespace entropy_explorer::slam2d
