#include "entropy_explorer/core/metrics/run_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace entropy_explorer::metrics {
namespace {

StepRecord At(std::int64_t step) {
  StepRecord r;
  r.step = step;
  r.time_s = 0.1 * static_cast<double>(step);
  return r;
}

TEST(RunMetricsConfig, ValidateNamesEveryBadField) {
  RunMetricsConfig c;
  EXPECT_TRUE(c.Validate().empty());
  c.beacon_association_radius_m = 0.0;
  c.split_step = -1;
  c.max_sim_time_s = std::numeric_limits<double>::quiet_NaN();
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NE(e[0].find("beacon_association_radius_m"), std::string::npos);
  EXPECT_NE(e[1].find("split_step"), std::string::npos);
  EXPECT_NE(e[2].find("max_sim_time_s"), std::string::npos);
  EXPECT_THROW(RunMetrics({}, c), std::invalid_argument);
}

TEST(RunMetrics, OdometryErrorStatsSplitAtStep20) {
  // Odometry error k metres at step k = 0 .. 29: overall mean 14.5, max 29,
  // rmse sqrt(sum k^2 / 30) = sqrt(8555 / 30); steps 0..19: mean 9.5, std sqrt((20^2 - 1) / 12);
  // steps 20..29: mean 24.5, std sqrt((10^2 - 1) / 12) (std of n consecutive integers).
  RunMetrics metrics({});
  for (int k = 0; k < 30; ++k) {
    StepRecord r = At(k);
    r.true_position = Vec2(1.0, 2.0);
    r.odom_position = Vec2(1.0, 2.0 + k);
    const auto m = metrics.AddStep(r);
    ASSERT_TRUE(m);
    EXPECT_DOUBLE_EQ(m->odometry_error_m, k);
    EXPECT_TRUE(std::isnan(m->localization_error_m));
  }
  const RunSummary s = metrics.Summarize();
  EXPECT_EQ(s.steps, 30);
  EXPECT_DOUBLE_EQ(s.sim_time_s, 2.9);
  EXPECT_EQ(s.odometry.all.count, 30u);
  EXPECT_DOUBLE_EQ(s.odometry.all.mean, 14.5);
  EXPECT_DOUBLE_EQ(s.odometry.all.max, 29.0);
  EXPECT_DOUBLE_EQ(s.odometry.all.rmse, std::sqrt(8555.0 / 30.0));
  EXPECT_DOUBLE_EQ(s.odometry.first.mean, 9.5);
  EXPECT_NEAR(s.odometry.first.stddev, std::sqrt(399.0 / 12.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.odometry.after.mean, 24.5);
  EXPECT_NEAR(s.odometry.after.stddev, std::sqrt(99.0 / 12.0), 1e-12);
  EXPECT_EQ(s.localization.all.count, 0u);  // no estimate ever: reported as null
}

TEST(RunMetrics, LocalizationErrorIsDistanceToTruth) {
  RunMetrics metrics({});
  StepRecord r = At(0);
  r.true_position = Vec2(0.0, 0.0);
  r.estimated_position = Vec2(3.0, 4.0);
  EXPECT_DOUBLE_EQ(metrics.AddStep(r)->localization_error_m, 5.0);
  // Non-finite estimates and steps without truth are not samples.
  StepRecord bad = At(1);
  bad.true_position = Vec2(0.0, 0.0);
  bad.estimated_position = Vec2(std::nan(""), 0.0);
  EXPECT_TRUE(std::isnan(metrics.AddStep(bad)->localization_error_m));
  StepRecord no_truth = At(2);
  no_truth.estimated_position = Vec2(1.0, 1.0);
  EXPECT_TRUE(std::isnan(metrics.AddStep(no_truth)->localization_error_m));
  EXPECT_EQ(metrics.Summarize().localization.all.count, 1u);
}

TEST(RunMetrics, StepsMustIncrease) {
  RunMetrics metrics({});
  EXPECT_TRUE(metrics.AddStep(At(3)));
  EXPECT_FALSE(metrics.AddStep(At(3)));
  EXPECT_FALSE(metrics.AddStep(At(2)));
  EXPECT_FALSE(metrics.AddStep(At(-1)));
  EXPECT_TRUE(metrics.AddStep(At(7)));  // gaps are fine
  EXPECT_EQ(metrics.steps(), 2);
}

TEST(RunMetrics, CoverageMilestonesUseTheFirstStepThatReachesThem) {
  RunMetrics metrics({});
  const double coverage[] = {0.5, 0.5, 0.92, 0.92, 0.95, 0.97};
  for (int k = 0; k < 6; ++k) {
    StepRecord r = At(k);
    r.path_length_m = 1.5 * k;
    if (k == 0 || coverage[k] != coverage[k - 1]) r.coverage = coverage[k];  // maps arrive
    metrics.AddStep(r);
  }
  const RunSummary s = metrics.Summarize();
  ASSERT_EQ(s.coverage_milestones.size(), 3u);
  EXPECT_DOUBLE_EQ(s.coverage_milestones[0].threshold, 0.9);
  EXPECT_DOUBLE_EQ(*s.coverage_milestones[0].time_s, 0.2);  // step 2, not interpolated
  EXPECT_DOUBLE_EQ(*s.coverage_milestones[0].path_length_m, 3.0);
  EXPECT_DOUBLE_EQ(*s.coverage_milestones[1].time_s, 0.4);  // exactly 0.95 counts
  EXPECT_DOUBLE_EQ(*s.coverage_milestones[1].path_length_m, 6.0);
  EXPECT_FALSE(s.coverage_milestones[2].time_s);
  EXPECT_FALSE(s.coverage_milestones[2].path_length_m);
  EXPECT_DOUBLE_EQ(s.coverage, 0.97);
  EXPECT_DOUBLE_EQ(s.path_length_m, 7.5);
}

TEST(RunMetrics, CrossTrackMeanAndMedianAgainstTheCurrentPlan) {
  RunMetrics metrics({});
  StepRecord no_plan = At(0);
  no_plan.true_position = Vec2(5.0, 7.0);
  EXPECT_TRUE(std::isnan(metrics.AddStep(no_plan)->cross_track_error_m));
  // Along the x axis at heights 0, 1, 2, 3 and 10 -> errors 0 1 2 3 10: mean 3.2, median 2.
  const double heights[] = {0.0, 1.0, 2.0, 3.0, 10.0};
  for (int k = 0; k < 5; ++k) {
    StepRecord r = At(k + 1);
    if (k == 0) r.plan = std::vector<Vec2>{Vec2(0.0, 0.0), Vec2(10.0, 0.0)};
    r.true_position = Vec2(5.0, heights[k]);
    EXPECT_DOUBLE_EQ(metrics.AddStep(r)->cross_track_error_m, heights[k]);
  }
  RunSummary s = metrics.Summarize();
  EXPECT_EQ(s.cross_track_error_m.count, 5u);
  EXPECT_DOUBLE_EQ(s.cross_track_error_m.mean, 3.2);
  EXPECT_DOUBLE_EQ(s.cross_track_error_m.median, 2.0);
  EXPECT_NEAR(s.cross_track_error_m.p95, 8.6, 1e-12);  // rank 3.8: 3 + 0.8 (10 - 3)
  // A new plan replaces the old one; an empty plan means none (no sample).
  StepRecord replan = At(6);
  replan.plan = std::vector<Vec2>{Vec2(5.0, 0.0), Vec2(5.0, 10.0)};
  replan.true_position = Vec2(6.0, 5.0);
  EXPECT_DOUBLE_EQ(metrics.AddStep(replan)->cross_track_error_m, 1.0);
  StepRecord cleared = At(7);
  cleared.plan = std::vector<Vec2>{};
  cleared.true_position = Vec2(6.0, 5.0);
  EXPECT_TRUE(std::isnan(metrics.AddStep(cleared)->cross_track_error_m));
  EXPECT_EQ(metrics.Summarize().cross_track_error_m.count, 6u);
}

TEST(RunMetrics, BeaconsEntropyCollisionsAndStateCarryOver) {
  RunMetrics metrics({Vec2(0.0, 0.0), Vec2(4.0, 0.0)});
  StepRecord r0 = At(0);
  r0.normalized_entropy = 0.98;
  r0.collisions = 0;
  const auto m0 = metrics.AddStep(r0);
  EXPECT_EQ(m0->beacons.missed, 2);  // nothing mapped yet
  EXPECT_TRUE(std::isnan(m0->beacons.mse_m2));

  StepRecord r1 = At(1);
  r1.mapped_beacons = std::vector<Vec2>{Vec2(0.0, 0.2)};
  r1.collisions = 2;
  r1.planning_time_ms = 4.0;
  const auto m1 = metrics.AddStep(r1);
  EXPECT_DOUBLE_EQ(m1->beacons.mse_m2, 0.04);
  EXPECT_EQ(m1->beacons.missed, 1);
  EXPECT_DOUBLE_EQ(m1->normalized_entropy, 0.98);  // carried from step 0
  EXPECT_EQ(m1->collisions, 2u);
  EXPECT_DOUBLE_EQ(m1->planning_time_ms, 4.0);

  StepRecord r2 = At(2);
  r2.normalized_entropy = 0.5;
  r2.planning_time_ms = 6.0;
  const auto m2 = metrics.AddStep(r2);
  EXPECT_DOUBLE_EQ(m2->beacons.mse_m2, 0.04);  // beacon map carried
  EXPECT_EQ(m2->collisions, 2u);

  const RunSummary s = metrics.Summarize();
  EXPECT_DOUBLE_EQ(s.entropy_start, 0.98);
  EXPECT_DOUBLE_EQ(s.entropy_final, 0.5);
  EXPECT_EQ(*s.collisions, 2u);
  EXPECT_EQ(s.beacons.mapped_count, 1);
  EXPECT_EQ(s.planning_time_ms.count, 2u);
  EXPECT_DOUBLE_EQ(s.planning_time_ms.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.planning_time_ms.max, 6.0);
}

TEST(RunMetrics, NothingReportedGivesNaNAndUnset) {
  RunMetrics metrics({Vec2(1.0, 1.0)});
  const RunSummary s = metrics.Summarize();
  EXPECT_EQ(s.steps, 0);
  EXPECT_TRUE(std::isnan(s.sim_time_s));
  EXPECT_TRUE(std::isnan(s.coverage));
  EXPECT_TRUE(std::isnan(s.entropy_start));
  EXPECT_FALSE(s.collisions);
  EXPECT_FALSE(s.stop_reason);
  EXPECT_FALSE(s.reachable_frontier_cells_at_stop);
  EXPECT_FALSE(s.goals_blacklisted);
  EXPECT_EQ(s.beacons.missed, 1);
}

TEST(RunMetrics, ExplorationCountsAreTheLastReported) {
  RunMetrics metrics({});
  StepRecord a = At(1);
  a.reachable_frontier_cells = 120;
  a.goals_blacklisted = 2u;
  metrics.AddStep(a);
  StepRecord b = At(2);
  b.reachable_frontier_cells = 0;
  metrics.AddStep(b);
  metrics.AddStep(At(3));  // nothing reported: the last values stay
  const RunSummary s = metrics.Summarize();
  EXPECT_EQ(*s.reachable_frontier_cells_at_stop, 0);
  EXPECT_EQ(*s.goals_blacklisted, 2u);
  StepRecord merged = At(4);
  merged.MergeFrom(a);
  EXPECT_EQ(*merged.reachable_frontier_cells, 120);
  EXPECT_EQ(*merged.goals_blacklisted, 2u);
}

TEST(RunMetrics, StopReasonFirstReportedElseMaxSimTime) {
  RunMetricsConfig config;
  config.max_sim_time_s = 0.3;
  RunMetrics reached({}, config);
  for (int k = 0; k <= 3; ++k) reached.AddStep(At(k));
  EXPECT_EQ(*reached.Summarize().stop_reason, "max_sim_time");

  RunMetrics early({}, config);
  early.AddStep(At(0));
  EXPECT_FALSE(early.Summarize().stop_reason);  // still running: no reason

  RunMetrics explored({}, config);
  StepRecord r = At(1);
  r.stop_reason = "no_candidates";
  explored.AddStep(r);
  StepRecord later = At(2);
  later.stop_reason = "stopped_by_user";
  explored.AddStep(later);
  explored.AddStep(At(3));
  EXPECT_EQ(*explored.Summarize().stop_reason, "no_candidates");
}

TEST(StepRecord, MergeFromOverwritesOnlySetFields) {
  StepRecord a = At(4);
  a.true_position = Vec2(1.0, 1.0);
  a.coverage = 0.3;
  StepRecord b = At(9);
  b.coverage = 0.4;
  b.odom_position = Vec2(2.0, 2.0);
  a.MergeFrom(b);
  EXPECT_EQ(a.step, 4);
  EXPECT_EQ(*a.true_position, Vec2(1.0, 1.0));
  EXPECT_EQ(*a.odom_position, Vec2(2.0, 2.0));
  EXPECT_DOUBLE_EQ(*a.coverage, 0.4);
}

TEST(RunMetrics, SimTimeLimitMatchesTheSimulatorsTest) {
  EXPECT_FALSE(ReachesSimTimeLimit(299, 0.1, 30.0));
  EXPECT_TRUE(ReachesSimTimeLimit(300, 0.1, 30.0));  // 300 * 0.1 = 30.000000000000004
  EXPECT_TRUE(ReachesSimTimeLimit(7, 0.1, 0.7));     // 7 * 0.1 = 0.7000000000000001
  EXPECT_TRUE(ReachesSimTimeLimit(3, 0.1, 0.3));     // 3 * 0.1 = 0.30000000000000004
  EXPECT_FALSE(ReachesSimTimeLimit(1000000, 0.1, 0.0));  // no limit
}

TEST(StepRecord, KeepSimulatorFieldsDropsTheRingOutputs) {
  StepRecord r = At(300);
  r.true_position = Vec2(1.0, 2.0);
  r.odom_position = Vec2(1.5, 2.0);
  r.path_length_m = 12.0;
  r.collisions = 1;
  r.estimated_position = Vec2(1.0, 2.1);
  r.coverage = 0.5;
  r.normalized_entropy = 0.4;
  r.mapped_beacons = std::vector<Vec2>{};
  r.plan = std::vector<Vec2>{};
  r.planning_time_ms = 1.0;
  r.stop_reason = "no_candidates";
  const StepRecord k = KeepSimulatorFields(r);
  EXPECT_EQ(k.step, 300);
  EXPECT_DOUBLE_EQ(k.time_s, 30.0);
  EXPECT_EQ(*k.true_position, Vec2(1.0, 2.0));
  EXPECT_EQ(*k.odom_position, Vec2(1.5, 2.0));
  EXPECT_DOUBLE_EQ(*k.path_length_m, 12.0);
  EXPECT_EQ(*k.collisions, 1u);
  EXPECT_FALSE(k.estimated_position || k.coverage || k.normalized_entropy || k.mapped_beacons ||
               k.plan || k.planning_time_ms || k.stop_reason);
}

TEST(StopTrackerTest, EndsWhenTheStopStepIsCompleteInEitherOrder) {
  // The stop report first: the run ends when its step's record completes, not before.
  StopTracker report_first(true);
  EXPECT_FALSE(report_first.OnStepDone(40));
  report_first.OnStop(42, "no_candidates");
  EXPECT_FALSE(report_first.Ended());
  EXPECT_FALSE(report_first.OnStepDone(41));
  EXPECT_TRUE(report_first.OnStepDone(42));
  EXPECT_EQ(report_first.reason(), std::optional<std::string>("no_candidates"));

  // The record of the stop step completed before the report arrived: ended at the report.
  StopTracker record_first(true);
  EXPECT_FALSE(record_first.OnStepDone(42));
  EXPECT_FALSE(record_first.OnStepDone(43));
  record_first.OnStop(42, "coverage_reached");
  EXPECT_TRUE(record_first.Ended());
}

TEST(StopTrackerTest, FirstReportCountsAndWithoutEndOnStopNothingEnds) {
  StopTracker t(true);
  EXPECT_FALSE(t.reason().has_value());
  t.OnStop(-3, "stopped_by_user");  // before the first step: step 0
  t.OnStop(1, "no_candidates");     // ignored
  EXPECT_EQ(t.reason(), std::optional<std::string>("stopped_by_user"));
  EXPECT_TRUE(t.OnStepDone(0));

  StopTracker keep_running(false);
  keep_running.OnStop(5, "no_candidates");
  EXPECT_FALSE(keep_running.OnStepDone(5));
  EXPECT_FALSE(keep_running.OnStepDone(100));
  EXPECT_EQ(keep_running.reason(), std::optional<std::string>("no_candidates"));
}

}  // namespace
}  // namespace entropy_explorer::metrics
