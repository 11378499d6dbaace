// The pose graph on a synthetic square loop: odometry with a known drift, submaps laid out by
// the drifted estimate, loop closures with the true relative poses; known costs; contracts.
#include "entropy_explorer/core/slam2d/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "entropy_explorer/core/slam2d/se2.h"
#include "entropy_explorer/core/slam2d/slam_2d.h"

namespace entropy_explorer::slam2d {
namespace {

using Kind = PoseGraph::Kind;

double Distance(const Pose2& a, const Pose2& b) { return (a.position() - b.position()).norm(); }

/// A 4 m square driven counter-clockwise in 0.25 m steps (a 90 deg turn every 16th step), once
/// around (64 steps) and 8 steps further, so that nodes 64-72 revisit nodes 0-8. The odometry
/// overestimates each step by 2 % and turns 0.004 rad (0.23 deg) too far left per step.
/// Submap j starts at node 5j and holds nodes 5j .. 5j + 9 (two active submaps, as Slam2d);
/// the submaps and their node constraints follow the drifted estimate, as local matching that
/// drifted along with the odometry would.
struct SquareLoop {
  static constexpr int kSteps = 72;
  static constexpr int kPerSubmap = 5;
  std::vector<Pose2> truth;
  std::vector<Pose2> odometry;  // dead reckoning
  PoseGraph graph;
  Slam2dConfig sigmas;  // Slam2d's constraint sigmas and Huber scale

  SquareLoop() {
    truth.push_back(Pose2{});
    odometry.push_back(Pose2{});
    for (int i = 0; i < kSteps; ++i) {
      const Pose2 step{0.25, 0.0, i % 16 == 15 ? M_PI / 2 : 0.0};
      const Pose2 measured{step.x * 1.02, step.y, step.yaw + 0.004};
      truth.push_back(Compose(truth.back(), step));
      odometry.push_back(Compose(odometry.back(), measured));
    }
    for (const Pose2& p : odometry) graph.AddNode(p);
    for (int j = 0; j * kPerSubmap <= kSteps; ++j) graph.AddSubmap(odometry[j * kPerSubmap]);
    for (int n = 0; n <= kSteps; ++n) {
      for (int j = n / kPerSubmap - 1; j <= n / kPerSubmap; ++j) {
        if (j < 0) continue;
        Add(Kind::kSubmapToNode, j, n, Between(graph.submap(j), odometry[n]), sigmas.local_sigma_m,
            sigmas.local_sigma_rad);
      }
      if (n > 0) {
        Add(Kind::kOdometry, n - 1, n, Between(odometry[n - 1], odometry[n]),
            sigmas.odometry_sigma_m, sigmas.odometry_sigma_rad);
      }
    }
  }

  void Add(Kind kind, int from, int to, const Pose2& measurement, double sigma_m,
           double sigma_rad) {
    graph.AddConstraint({kind, from, to, measurement, sigma_m, sigma_rad});
  }

  /// The loop closures a scan matcher would find: nodes 64..72 against submaps 0 and 1 (their
  /// first nodes' true poses are the frames), with the true relative poses.
  void AddTrueLoopClosures() {
    for (int n = 64; n <= kSteps; ++n) {
      for (int j = 0; j <= 1; ++j) {
        if (n - 64 >= j * kPerSubmap)
          AddLoopClosure(j, n, Between(truth[j * kPerSubmap], truth[n]));
      }
    }
  }
  void AddLoopClosure(int submap, int node, const Pose2& measurement) {
    Add(Kind::kLoopClosure, submap, node, measurement, sigmas.loop_sigma_m, sigmas.loop_sigma_rad);
  }

  double EndError() const { return Distance(graph.node(kSteps), truth[kSteps]); }
  double MaxError() const {
    double e = 0.0;
    for (int n = 0; n <= kSteps; ++n) e = std::max(e, Distance(graph.node(n), truth[n]));
    return e;
  }
};

TEST(PoseGraphLoop, LoopClosuresRemoveTheOdometryDrift) {
  SquareLoop loop;
  // The drifted estimate ends 0.54 m from the truth (measured; 0.29 rad of heading drift, the
  // worst node 0.71 m off).
  const double drift = loop.EndError();
  const double worst_drift = loop.MaxError();
  ASSERT_GT(drift, 0.5);

  // Without loop closures every constraint agrees with the drifted estimate: nothing moves.
  {
    SquareLoop open;
    EXPECT_NEAR(open.graph.Cost(), 0.0, 1e-18);
    open.graph.Optimize(50, open.sigmas.huber_scale);
    EXPECT_NEAR(open.EndError(), drift, 1e-6);
  }

  loop.AddTrueLoopClosures();
  const double cost_before = loop.graph.Cost();
  const OptimizeSummary summary = loop.graph.Optimize(50, loop.sigmas.huber_scale);
  EXPECT_GT(summary.iterations, 0);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  // Measured: cost 5570 -> 285 (what is left: the drifted local and odometry constraints
  // against the closures), end-point error 0.028 m, worst node 0.14 m (far from the closures,
  // where only the drifted constraints say anything).
  EXPECT_LT(loop.graph.Cost(), 0.1 * cost_before);
  EXPECT_LT(loop.EndError(), 0.1 * drift);
  EXPECT_LT(loop.EndError(), 0.05);
  EXPECT_LT(loop.MaxError(), 0.3 * worst_drift);
  // The gauge: submap 0 did not move.
  EXPECT_EQ(loop.graph.submap(0).x, 0.0);
  EXPECT_EQ(loop.graph.submap(0).y, 0.0);
  EXPECT_EQ(loop.graph.submap(0).yaw, 0.0);
}

TEST(PoseGraphLoop, HuberLossDownWeightsAWrongLoopClosure) {
  // Among the 13 correct loop closures, one wrong one: node 68 matched 1 m, -0.8 m and 0.5 rad
  // away from its true pose in submap 1 (a false match in a similar-looking place).
  const auto run = [](double huber_scale) {
    SquareLoop loop;
    loop.AddTrueLoopClosures();
    const Pose2 wrong = Compose(Between(loop.truth[5], loop.truth[68]), Pose2{1.0, -0.8, 0.5});
    loop.AddLoopClosure(1, 68, wrong);
    loop.graph.Optimize(50, huber_scale);
    return loop;
  };
  SquareLoop correct;
  correct.AddTrueLoopClosures();
  correct.graph.Optimize(50, correct.sigmas.huber_scale);

  const SquareLoop robust = run(SquareLoop().sigmas.huber_scale);
  const SquareLoop plain = run(1e9);  // no Huber: least squares
  const double robust_68 = Distance(robust.graph.node(68), robust.truth[68]);
  const double plain_68 = Distance(plain.graph.node(68), plain.truth[68]);
  // Measured: node 68 ends 0.0087 m from the truth with the Huber loss, 0.15 m without; the end
  // point 0.030 m vs 0.061 m (0.028 m without the wrong closure); the worst node 0.137 m, as
  // without the wrong closure.
  EXPECT_LT(robust_68, 0.02);
  EXPECT_GT(plain_68, 5 * robust_68);
  EXPECT_LT(robust.EndError(), 0.04);
  EXPECT_GT(plain.EndError(), 1.5 * robust.EndError());
  EXPECT_LT(robust.MaxError(), correct.MaxError() + 0.01);
}

// ---- Known costs ----------------------------------------------------------------------------

TEST(PoseGraphCost, ErrorsAreInTheFromFrameInSigmaUnitsWithTheHeadingWrapped) {
  PoseGraph g;
  g.AddSubmap(Pose2{1.0, 2.0, M_PI / 2});
  g.AddNode(Pose2{1.0, 3.0, M_PI / 2});  // 1 m ahead of the submap, in its frame +x
  g.AddNode(Pose2{1.0, 3.0, M_PI - 0.01});
  PoseGraph::Constraint c;
  c.from = 0;
  c.to = 0;
  c.measurement = Pose2{1.0, 0.0, 0.0};
  g.AddConstraint(c);
  EXPECT_NEAR(g.Cost(), 0.0, 1e-20);

  // 1 sigma off along the submap's x (the map's y) costs 1/2; 2 sigma in heading 2.
  PoseGraph h = g;
  PoseGraph::Constraint off = c;
  off.measurement = Pose2{1.0 + off.sigma_translation_m, 0.0, 0.0};
  h.AddConstraint(off);
  EXPECT_NEAR(h.Cost(), 0.5, 1e-12);
  PoseGraph::Constraint turned = c;
  turned.measurement.yaw = 2 * turned.sigma_rotation_rad;
  h.AddConstraint(turned);
  EXPECT_NEAR(h.Cost(), 0.5 + 2.0, 1e-12);

  // Across +-pi: from heading pi - 0.01 to -pi + 0.01 is a turn of 0.02 rad, not -2 pi + 0.02.
  PoseGraph w;
  w.AddSubmap(Pose2{});
  w.AddNode(Pose2{1.0, 3.0, M_PI - 0.01});
  w.AddNode(Pose2{1.0, 3.0, -M_PI + 0.01});
  PoseGraph::Constraint odo;
  odo.kind = Kind::kOdometry;
  odo.from = 0;
  odo.to = 1;
  odo.measurement = Pose2{0.0, 0.0, 0.02};
  odo.sigma_rotation_rad = 0.01;
  w.AddConstraint(odo);
  EXPECT_NEAR(w.Cost(), 0.0, 1e-18);
  odo.measurement.yaw = 0.0;  // 0.02 rad = 2 sigma off
  w.AddConstraint(odo);
  EXPECT_NEAR(w.Cost(), 2.0, 1e-9);
}

TEST(PoseGraphCost, OptimizeWithoutConstraintsLeavesThePoses) {
  PoseGraph g;
  g.AddSubmap(Pose2{});
  g.AddNode(Pose2{1.0, 2.0, 0.3});
  const OptimizeSummary s = g.Optimize(10, 2.0);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(g.node(0).x, 1.0);
  EXPECT_EQ(g.node(0).yaw, 0.3);
}

// ---- Contracts ------------------------------------------------------------------------------

TEST(PoseGraphContract, AddConstraintRejectsBadIndicesAndSigmas) {
  PoseGraph g;
  EXPECT_EQ(g.AddSubmap(Pose2{}), 0);
  EXPECT_EQ(g.AddNode(Pose2{}), 0);
  EXPECT_EQ(g.AddNode(Pose2{1, 0, 0}), 1);
  PoseGraph::Constraint ok;
  ok.to = 1;
  EXPECT_NO_THROW(g.AddConstraint(ok));

  const auto bad = [&](PoseGraph::Constraint c) {
    const std::size_t before = g.constraints().size();
    EXPECT_THROW(g.AddConstraint(c), std::invalid_argument);
    EXPECT_EQ(g.constraints().size(), before) << "a rejected constraint was kept";
  };
  PoseGraph::Constraint c = ok;
  c.from = 1;  // only submap 0 exists
  bad(c);
  c = ok;
  c.from = -1;
  bad(c);
  c = ok;
  c.to = 2;
  bad(c);
  c = ok;
  c.to = -1;
  bad(c);
  c = ok;
  c.kind = Kind::kLoopClosure;
  c.from = 1;
  bad(c);
  c = ok;
  c.kind = Kind::kOdometry;  // from is a node: 1 exists, 2 does not
  c.from = 1;
  c.to = 0;
  EXPECT_NO_THROW(g.AddConstraint(c));
  c.from = 2;
  bad(c);
  for (const double sigma : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    c = ok;
    c.sigma_translation_m = sigma;
    bad(c);
    c = ok;
    c.sigma_rotation_rad = sigma;
    bad(c);
  }
  try {
    c = ok;
    c.to = 7;
    g.AddConstraint(c);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("0 -> 7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace entropy_explorer::slam2d
