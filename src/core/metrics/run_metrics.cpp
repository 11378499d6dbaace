#include "entropy_explorer/core/metrics/run_metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/control/path_tracking.h"

namespace entropy_explorer::metrics {
namespace {

template <typename T>
void Take(const std::optional<T>& from, std::optional<T>* to) {
  if (from) *to = from;
}

ErrorSummary SplitSummary(const std::vector<std::int64_t>& steps,
                          const std::vector<double>& errors, std::int64_t split_step) {
  std::vector<double> first, after;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    (steps[i] < split_step ? first : after).push_back(errors[i]);
  }
  return ErrorSummary{Summarize(errors), Summarize(first), Summarize(after)};
}

}  // namespace

ValidationErrors RunMetricsConfig::Validate() const {
  ValidationErrors e;
  auto str = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  if (!std::isfinite(beacon_association_radius_m) || beacon_association_radius_m <= 0.0) {
    e.push_back("beacon_association_radius_m must be finite and > 0, got " +
                str(beacon_association_radius_m));
  }
  if (split_step < 0) e.push_back("split_step must be >= 0, got " + std::to_string(split_step));
  if (!std::isfinite(max_sim_time_s) || max_sim_time_s < 0.0) {
    e.push_back("max_sim_time_s must be finite and >= 0, got " + str(max_sim_time_s));
  }
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const FaultWindow& f = faults[i];
    if (!std::isfinite(f.start_s) || !std::isfinite(f.end_s) || f.start_s > f.end_s) {
      e.push_back("faults[" + std::to_string(i) + "] (" + f.kind + ") must have finite times " +
                  "with start_s <= end_s, got [" + str(f.start_s) + ", " + str(f.end_s) + "]");
    }
  }
  for (const std::string& r : recovery.Validate()) e.push_back("recovery." + r);
  return e;
}

void StepRecord::MergeFrom(const StepRecord& other) {
  Take(other.true_position, &true_position);
  Take(other.odom_position, &odom_position);
  Take(other.estimated_position, &estimated_position);
  Take(other.path_length_m, &path_length_m);
  Take(other.collisions, &collisions);
  Take(other.normalized_entropy, &normalized_entropy);
  Take(other.coverage, &coverage);
  Take(other.mapped_beacons, &mapped_beacons);
  Take(other.plan, &plan);
  Take(other.planning_time_ms, &planning_time_ms);
  Take(other.stop_reason, &stop_reason);
  Take(other.reachable_frontier_cells, &reachable_frontier_cells);
  Take(other.goals_blacklisted, &goals_blacklisted);
}

StepRecord KeepSimulatorFields(const StepRecord& record) {
  StepRecord out;
  out.step = record.step;
  out.time_s = record.time_s;
  out.true_position = record.true_position;
  out.odom_position = record.odom_position;
  out.path_length_m = record.path_length_m;
  out.collisions = record.collisions;
  return out;
}

bool ReachesSimTimeLimit(std::int64_t step, double dt_s, double max_sim_time_s) {
  return max_sim_time_s > 0.0 && static_cast<double>(step) * dt_s >= max_sim_time_s - 1e-9;
}

void StopTracker::OnStop(std::int64_t step, const std::string& reason) {
  if (reason_) return;
  reason_ = reason;
  stop_step_ = std::max<std::int64_t>(0, step);
}

bool StopTracker::OnStepDone(std::int64_t step) {
  last_done_step_ = std::max(last_done_step_, step);
  return Ended();
}

RunMetrics::RunMetrics(std::vector<Vec2> true_beacons, const RunMetricsConfig& config)
    : true_beacons_(std::move(true_beacons)), config_(config) {
  const ValidationErrors errors = config_.Validate();
  ThrowIfErrors(errors, "RunMetrics: invalid config:");
  beacons_ = EvaluateBeacons(true_beacons_, {}, config_.beacon_association_radius_m);
}

std::optional<StepMetrics> RunMetrics::AddStep(const StepRecord& r) {
  if (r.step < 0 || r.step <= last_step_) return std::nullopt;
  last_step_ = r.step;
  last_time_s_ = r.time_s;
  ++steps_;

  Take(r.path_length_m, &path_length_m_);
  Take(r.collisions, &collisions_);
  Take(r.coverage, &coverage_);
  if (r.normalized_entropy && std::isfinite(*r.normalized_entropy)) {
    if (!entropy_start_) entropy_start_ = r.normalized_entropy;
    entropy_final_ = r.normalized_entropy;
  }
  if (r.mapped_beacons) {
    beacons_ = EvaluateBeacons(true_beacons_, *r.mapped_beacons,
                               config_.beacon_association_radius_m);
  }
  if (r.plan) plan_ = *r.plan;
  if (r.stop_reason && !r.stop_reason->empty() && !stop_reason_) stop_reason_ = r.stop_reason;
  Take(r.reachable_frontier_cells, &reachable_frontier_cells_);
  Take(r.goals_blacklisted, &goals_blacklisted_);

  StepMetrics m;
  m.step = r.step;
  m.time_s = r.time_s;
  const bool has_truth = r.true_position && r.true_position->allFinite();
  if (has_truth && r.estimated_position && r.estimated_position->allFinite()) {
    m.localization_error_m = (*r.estimated_position - *r.true_position).norm();
    localization_steps_.push_back(r.step);
    localization_times_s_.push_back(r.time_s);
    localization_errors_.push_back(m.localization_error_m);
  }
  if (has_truth && r.odom_position && r.odom_position->allFinite()) {
    m.odometry_error_m = (*r.odom_position - *r.true_position).norm();
    odometry_steps_.push_back(r.step);
    odometry_errors_.push_back(m.odometry_error_m);
  }
  if (has_truth && !plan_.empty()) {
    m.cross_track_error_m = control::CrossTrackError(plan_, *r.true_position);
    if (std::isfinite(m.cross_track_error_m)) cross_track_errors_.push_back(m.cross_track_error_m);
  }
  if (r.planning_time_ms && std::isfinite(*r.planning_time_ms)) {
    m.planning_time_ms = *r.planning_time_ms;
    planning_times_ms_.push_back(*r.planning_time_ms);
  }
  if (coverage_ && std::isfinite(*coverage_)) {
    for (CoverageMilestone& milestone : milestones_) {
      if (!milestone.time_s && *coverage_ >= milestone.threshold) {
        milestone.time_s = r.time_s;
        milestone.path_length_m = path_length_m_;
      }
    }
  }
  m.beacons = beacons_;
  m.normalized_entropy = entropy_final_.value_or(StepMetrics::kNaN);
  m.coverage = coverage_.value_or(StepMetrics::kNaN);
  m.path_length_m = path_length_m_.value_or(StepMetrics::kNaN);
  m.collisions = collisions_.value_or(0);
  return m;
}

RunSummary RunMetrics::Summarize() const {
  RunSummary s;
  s.planning_time_ms = metrics::Summarize(planning_times_ms_);
  s.stop_reason = stop_reason_;
  if (!s.stop_reason && config_.max_sim_time_s > 0.0 && std::isfinite(last_time_s_) &&
      last_time_s_ >= config_.max_sim_time_s - 1e-6) {
    s.stop_reason = "max_sim_time";
  }
  s.reachable_frontier_cells_at_stop = reachable_frontier_cells_;
  s.goals_blacklisted = goals_blacklisted_;
  s.steps = steps_;
  s.split_step = config_.split_step;
  s.sim_time_s = last_time_s_;
  s.coverage = coverage_.value_or(RunSummary::kNaN);
  s.coverage_milestones = milestones_;
  s.path_length_m = path_length_m_.value_or(RunSummary::kNaN);
  s.entropy_start = entropy_start_.value_or(RunSummary::kNaN);
  s.entropy_final = entropy_final_.value_or(RunSummary::kNaN);
  s.localization = SplitSummary(localization_steps_, localization_errors_, config_.split_step);
  s.odometry = SplitSummary(odometry_steps_, odometry_errors_, config_.split_step);
  s.beacons = beacons_;
  s.collisions = collisions_;
  s.cross_track_error_m = metrics::Summarize(cross_track_errors_);
  for (const FaultWindow& f : config_.faults) {
    s.faults.push_back(
        EvaluateFaultRecovery(f, localization_times_s_, localization_errors_, config_.recovery));
  }
  return s;
}

}  // namespace entropy_explorer::metrics
