#include "entropy_explorer/core/metrics/run_session.h"

#include <cmath>
#include <utility>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/metrics/results_json.h"

namespace entropy_explorer::metrics {

const char* RunEndingName(RunEnding ending) {
  switch (ending) {
    case RunEnding::kShutdown:
      return "shutdown";
    case RunEnding::kSimTimeLimit:
      return "max_sim_time";
    case RunEnding::kStopped:
      return "exploration stopped";
  }
  return "unknown";
}

ValidationErrors RunSessionConfig::Validate() const {
  ValidationErrors e = run.Validate();
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0.0) {
    e.push_back("robot_radius_m must be finite and >= 0, got " + std::to_string(robot_radius_m));
  }
  if (!std::isfinite(dt_s) || dt_s < 1e-9) {
    e.push_back("dt_s must be >= 1e-9 s, got " + std::to_string(dt_s));
  }
  if (publish_every_n_steps < 1) {
    e.push_back("publish_every_n_steps must be >= 1, got " + std::to_string(publish_every_n_steps));
  }
  return e;
}

RunSession::RunSession(world::World world, const RunSessionConfig& config)
    : config_(Validated(config, "RunSessionConfig")),
      world_name_(world.name),
      run_(world.beacons, config_.run),
      coverage_(std::move(world), config_.robot_radius_m),
      steps_(config_.dt_s),
      stop_(config_.end_on_stop) {}

StepOutcome RunSession::AddMeasurement(std::int64_t step, const StepRecord& part, double wall_s) {
  if (ended_) return {};
  if (!wall_start_s_) wall_start_s_ = wall_s;
  return Record(steps_.AddMeasurement(step, part), wall_s);
}

StepOutcome RunSession::AddSimulatorStatus(std::int64_t step, const StepRecord& part,
                                           double wall_s) {
  StepOutcome outcome = AddMeasurement(step, part, wall_s);
  if (!ended_ && !outcome.end &&
      ReachesSimTimeLimit(step, config_.dt_s, config_.run.max_sim_time_s)) {
    outcome.end = RunEnding::kSimTimeLimit;
  }
  return outcome;
}

StepOutcome RunSession::AddState(std::int64_t step, const StepRecord& part, double wall_s) {
  if (part.stop_reason) stop_.OnStop(step, *part.stop_reason);
  if (ended_) return {};
  StepOutcome outcome = Record(steps_.AddState(step, part), wall_s);
  // The stop step may have completed before its stop report arrived.
  if (part.stop_reason && stop_.Ended()) outcome.end = RunEnding::kStopped;
  return outcome;
}

StepRecord RunSession::CoveragePart(const GridInfo& info, const std::vector<std::int8_t>& data) {
  StepRecord part;
  part.coverage = coverage_.Coverage(info, data);
  return part;
}

StepOutcome RunSession::Record(const std::optional<StepRecord>& done, double wall_s) {
  wall_last_s_ = wall_s;
  StepOutcome outcome;
  if (!done) return outcome;
  std::optional<StepMetrics> m = run_.AddStep(*done);
  if (m && m->step % config_.publish_every_n_steps == 0) outcome.publish = std::move(m);
  if (stop_.OnStepDone(done->step)) outcome.end = RunEnding::kStopped;
  return outcome;
}

std::optional<StepOutcome> RunSession::End(RunEnding ending, double wall_s) {
  if (ended_) return std::nullopt;
  ended_ = true;
  if (ending == RunEnding::kStopped) return StepOutcome{};
  std::optional<StepRecord> last = steps_.Flush();
  if (last && ending == RunEnding::kSimTimeLimit) last = KeepSimulatorFields(*last);
  return Record(last, wall_s);
}

RunSummary RunSession::Summary() const {
  RunSummary s = run_.Summarize();
  if (!s.stop_reason && stop_.reason()) s.stop_reason = stop_.reason();
  s.world = world_name_;
  s.seed = config_.seed;
  s.config = config_.config;
  if (wall_start_s_ && wall_last_s_) {
    s.wall_time_s = *wall_last_s_ - *wall_start_s_;
    if (s.wall_time_s > 0.0) s.real_time_factor = s.sim_time_s / s.wall_time_s;
  }
  return s;
}

std::string RunSession::WriteResults() const {
  return WriteFileAtomically(config_.results_path, ResultsJson(Summary()));
}

SnapshotResult RunSession::WriteSnapshot() const {
  if (config_.results_path.empty()) return {false, "no results path set"};
  if (ended_) return {false, "final results written"};
  const std::string json = ResultsJson(Summary());
  const std::string error = WriteFileAtomically(config_.results_path, json);
  if (!error.empty()) return {false, error};
  return {true, json};
}

}  // namespace entropy_explorer::metrics
