#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/metrics/beacon_metrics.h"
#include "entropy_explorer/core/metrics/fault_recovery.h"
#include "entropy_explorer/core/metrics/summary_stats.h"

namespace entropy_explorer::metrics {

/// Coverage levels whose first time and path length are reported ("time_to_coverage_s").
inline constexpr std::array<double, 3> kCoverageThresholds = {0.9, 0.95, 0.99};

struct RunMetricsConfig {
  /// A mapped and a true beacon match when they are at most this far apart, metres; > 0.
  double beacon_association_radius_m = 1.0;
  /// Error statistics are also split into steps [0, split_step) and [split_step, ...) (the
  /// report's table: "first 20 steps" / "after 20 steps"); >= 0.
  std::int64_t split_step = 20;
  /// The simulator's time limit, s (0 = none): a run whose last step reaches it, and whose
  /// exploration reported no stop reason, stopped for "max_sim_time". >= 0.
  double max_sim_time_s = 0.0;
  /// The faults injected into the run (finite times, start_s <= end_s), each evaluated with
  /// `recovery` into RunSummary::faults.
  std::vector<FaultWindow> faults;
  FaultRecoveryConfig recovery;

  /// Every problem found, each naming the field and its value; empty when valid.
  ValidationErrors Validate() const;
};

/// Everything known about one step of the run. An unset field was not reported at this step.
/// Fields marked "state" stay valid until a later step replaces them; the others are samples
/// of this step only. Positions in the map frame, metres (the simulator's odometry starts at
/// the world's start, so its odom frame coincides with map at step 0).
struct StepRecord {
  std::int64_t step = 0;
  double time_s = 0.0;  ///< sim time of the step, step * dt, s
  std::optional<Vec2> true_position;
  std::optional<Vec2> odom_position;       ///< naive odometry
  std::optional<Vec2> estimated_position;  ///< the SLAM estimate p-hat
  std::optional<double> path_length_m;     ///< state: true path travelled so far
  std::optional<std::uint32_t> collisions; ///< state: cumulative
  std::optional<double> normalized_entropy;             ///< state: mean H / ln 2 of the map
  std::optional<double> coverage;                       ///< state: from the latest map
  std::optional<std::vector<Vec2>> mapped_beacons;      ///< state: the latest beacon map
  std::optional<std::vector<Vec2>> plan;                ///< state: current plan (empty = none)
  std::optional<double> planning_time_ms;  ///< wall time of a plan computed at this step
  std::optional<std::string> stop_reason;  ///< state: exploration's stop reason, non-empty
  /// state: frontier cells reachable from the robot at exploration's last selection cycle
  std::optional<std::int64_t> reachable_frontier_cells;
  std::optional<std::uint32_t> goals_blacklisted;  ///< state: cumulative, from exploration

  /// Copies every field that `other` has set over this record's (not step and time_s).
  void MergeFrom(const StepRecord& other);
};

/// Only the fields the simulator itself publishes (true and odometry positions, path length,
/// collisions). For sealing the run's last step at max_sim_time: the simulator stops without
/// waiting for the ring, so whether the ring's outputs for that step (pose, maps, plan) arrive
/// before the end is a race; dropping them keeps the results reproducible.
StepRecord KeepSimulatorFields(const StepRecord& record);

/// True when step `step` is the one at which the simulator stops for `max_sim_time_s` (> 0):
/// the simulator's own test, step * dt_s >= max_sim_time_s - 1e-9. False when there is no limit.
bool ReachesSimTimeLimit(std::int64_t step, double dt_s, double max_sim_time_s);

/// When a run ends because exploration stopped (the metrics nodelet's rule): the first stop
/// reason reported counts, and with end_on_stop the run ends once the record of the step
/// exploration stopped at is complete, whichever comes last of that record and the stop
/// report (on a ring, the report of step k can arrive after step k's record completed). Steps
/// are ring step indices, completed in order. Not thread-safe.
class StopTracker {
 public:
  explicit StopTracker(bool end_on_stop) : end_on_stop_(end_on_stop) {}

  /// Exploration reported `reason` at `step` (a negative step counts as 0). Only the first
  /// report counts.
  void OnStop(std::int64_t step, const std::string& reason);
  /// The record of `step` is complete. Returns Ended().
  bool OnStepDone(std::int64_t step);
  /// end_on_stop, a stop was reported, and the record of its step is complete.
  bool Ended() const { return end_on_stop_ && stop_step_ >= 0 && last_done_step_ >= stop_step_; }
  /// The first reason reported, if any (also without end_on_stop).
  const std::optional<std::string>& reason() const { return reason_; }

 private:
  bool end_on_stop_;
  std::optional<std::string> reason_;
  std::int64_t stop_step_ = -1;
  std::int64_t last_done_step_ = -1;
};

/// The metrics of one step (what the `metrics` topic carries). NaN = not available.
struct StepMetrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::int64_t step = 0;
  double time_s = 0.0;
  double localization_error_m = kNaN;  ///< |p-hat - p_true|
  double odometry_error_m = kNaN;      ///< |p_odom - p_true|
  BeaconMetrics beacons;               ///< of the latest beacon map
  double normalized_entropy = kNaN;
  double coverage = kNaN;
  double path_length_m = kNaN;
  double cross_track_error_m = kNaN;   ///< true position to the current plan
  std::uint32_t collisions = 0;
  double planning_time_ms = kNaN;
};

/// Error statistics overall and split at RunMetricsConfig::split_step.
struct ErrorSummary {
  SummaryStats all;
  SummaryStats first;  ///< steps < split_step
  SummaryStats after;  ///< steps >= split_step
};

/// First step at which the coverage reached a threshold.
struct CoverageMilestone {
  double threshold = 0.0;
  std::optional<double> time_s;         ///< sim time of that step; unset = never reached
  std::optional<double> path_length_m;  ///< true path length at that step (when reported)
};

/// One milestone per kCoverageThresholds entry, none reached.
inline std::array<CoverageMilestone, kCoverageThresholds.size()> UnreachedMilestones() {
  std::array<CoverageMilestone, kCoverageThresholds.size()> milestones;
  for (std::size_t i = 0; i < milestones.size(); ++i) {
    milestones[i].threshold = kCoverageThresholds[i];
  }
  return milestones;
}

/// Summary of a run: what ResultsJson() writes (SPEC section 7). RunMetrics::Summarize fills
/// everything except the run's identity and wall-clock fields, which the caller sets.
struct RunSummary {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Identity of the run (caller).
  std::string world;
  std::uint64_t seed = 0;
  /// Echoed as "config": the variant names etc., written in key order.
  std::map<std::string, std::string> config;
  // Wall clock (caller): the only values that differ between two runs of the same inputs.
  double wall_time_s = kNaN;
  double real_time_factor = kNaN;  ///< sim_time_s / wall_time_s
  SummaryStats planning_time_ms;   ///< wall time of the planner (from the step records)

  std::optional<std::string> stop_reason;
  /// Exploration's last reports (unset = never reported): the frontier cells still reachable
  /// when the run ended (0 with a truthful no_candidates) and the goals it blacklisted.
  std::optional<std::int64_t> reachable_frontier_cells_at_stop;
  std::optional<std::uint32_t> goals_blacklisted;
  std::int64_t steps = 0;  ///< steps recorded
  std::int64_t split_step = 20;
  double sim_time_s = kNaN;  ///< time_s of the last step
  double coverage = kNaN;    ///< of the latest map
  std::array<CoverageMilestone, kCoverageThresholds.size()> coverage_milestones =
      UnreachedMilestones();
  double path_length_m = kNaN;
  double entropy_start = kNaN;  ///< first reported normalized entropy
  double entropy_final = kNaN;  ///< last reported
  ErrorSummary localization;
  ErrorSummary odometry;
  BeaconMetrics beacons;  ///< of the latest beacon map (none yet: all true beacons missed)
  std::optional<std::uint32_t> collisions;
  SummaryStats cross_track_error_m;
  /// One per RunMetricsConfig::faults entry, in its order (EvaluateFaultRecovery over the
  /// localization error series).
  std::vector<FaultRecovery> faults;
};

/// Accumulates the evaluation metrics of a run against ground truth (SPEC section 6,
/// "Metrics"), one StepRecord per step in increasing step order.
///
/// Semantics: localization / odometry errors are recorded for every step that has the true
/// position and the estimate (odometry); non-finite positions are skipped. Coverage milestones
/// use first-step semantics (no interpolation): the time and path length of the first recorded
/// step whose latest coverage is >= the threshold; since coverage changes only when a map
/// arrives, this is the step of the first map that shows it. The cross-track error is recorded
/// at every step with a true position and a non-empty current plan. Memory: a few doubles per
/// step (about 10 MB for a million steps). Not thread-safe.
class RunMetrics {
 public:
  /// Throws std::invalid_argument listing every config error.
  explicit RunMetrics(std::vector<Vec2> true_beacons, const RunMetricsConfig& config = {});

  /// Records one step; returns its metrics, or nullopt (nothing recorded) when `record.step`
  /// is negative or not newer than the last recorded step.
  std::optional<StepMetrics> AddStep(const StepRecord& record);

  /// The summary so far (identity and wall-clock fields left at their defaults).
  RunSummary Summarize() const;

  std::int64_t steps() const { return steps_; }
  const RunMetricsConfig& config() const { return config_; }

 private:
  std::vector<Vec2> true_beacons_;
  RunMetricsConfig config_;
  std::int64_t steps_ = 0;
  std::int64_t last_step_ = -1;
  double last_time_s_ = StepMetrics::kNaN;
  std::vector<std::int64_t> localization_steps_;
  std::vector<double> localization_times_s_;
  std::vector<double> localization_errors_;
  std::vector<std::int64_t> odometry_steps_;
  std::vector<double> odometry_errors_;
  std::vector<double> cross_track_errors_;
  std::vector<double> planning_times_ms_;
  std::optional<double> path_length_m_;
  std::optional<std::uint32_t> collisions_;
  std::optional<double> entropy_start_;
  std::optional<double> entropy_final_;
  std::optional<double> coverage_;
  std::vector<Vec2> plan_;
  BeaconMetrics beacons_;
  std::optional<std::string> stop_reason_;
  std::optional<std::int64_t> reachable_frontier_cells_;
  std::optional<std::uint32_t> goals_blacklisted_;
  std::array<CoverageMilestone, kCoverageThresholds.size()> milestones_ = UnreachedMilestones();
};

}  // namespace entropy_explorer::metrics
