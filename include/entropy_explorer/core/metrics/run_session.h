#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/metrics/coverage.h"
#include "entropy_explorer/core/metrics/run_metrics.h"
#include "entropy_explorer/core/metrics/step_assembler.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::metrics {

/// How a run ended, which decides what its final results contain.
enum class RunEnding {
  kShutdown,      ///< from outside (Ctrl-C, another node): the open step counts as it is
  kSimTimeLimit,  ///< the simulator's last step: only its own fields are certain to be there
  kStopped,       ///< exploration stopped at a step that is now complete
};

/// "shutdown", "max_sim_time" or "exploration stopped".
const char* RunEndingName(RunEnding ending);

struct RunSessionConfig {
  /// Beacon association, error split, the simulator's time limit, the injected faults.
  RunMetricsConfig run;
  double robot_radius_m = 0.1;    ///< clearance of the reachable cells (coverage); >= 0
  double dt_s = 0.1;              ///< the simulator's step, s; >= 1e-9
  int publish_every_n_steps = 1;  ///< StepOutcome::publish is set on steps k % n == 0; >= 1
  bool end_on_stop = false;       ///< a stop of exploration ends the run (StopTracker)
  std::string results_path;       ///< the results JSON; empty = write none
  std::uint64_t seed = 0;         ///< echoed into the results
  std::map<std::string, std::string> config;  ///< echoed as "config" into the results

  /// Every problem found, each naming the field and its value; empty when valid.
  ValidationErrors Validate() const;
};

/// What adding one part to a RunSession produced.
struct StepOutcome {
  /// The metrics of the step this part completed, when that step is one to publish.
  std::optional<StepMetrics> publish;
  /// The run ends now: the caller publishes first, then calls End(*end) and writes the final
  /// results; on kStopped it also ends the launch (even when the run had already ended).
  std::optional<RunEnding> end;
};

/// The answer of WriteSnapshot(): `ok` with the JSON written as `message`, or the reason.
struct SnapshotResult {
  bool ok = false;
  std::string message;
};

/// One run's evaluation from the per-topic parts of the lockstep ring to the results file:
/// assembles the parts into step records (StepAssembler), evaluates each completed step
/// (RunMetrics, coverage against the true world), decides when the run ends (exploration's stop
/// with StopTracker, the simulator's time limit), and ends once, sealing the open step as the
/// ending requires. After End() every part is ignored. Wall times are passed in by the caller,
/// seconds on any fixed origin; they only give the results' wall_time_s (first measurement to
/// last part) and real_time_factor. Not thread-safe.
class RunSession {
 public:
  /// Takes the world (name, true beacons, reachable free cells). Throws std::invalid_argument
  /// listing every config error.
  RunSession(world::World world, const RunSessionConfig& config);

  /// A sample of `step` (ground truth, odometry, pose) at wall time `wall_s`.
  StepOutcome AddMeasurement(std::int64_t step, const StepRecord& part, double wall_s);
  /// The simulator's status, the last message of its step: a measurement, and the end of the
  /// run (kSimTimeLimit) at the step where the simulator stops for max_sim_time_s (it stops
  /// without waiting for the ring).
  StepOutcome AddSimulatorStatus(std::int64_t step, const StepRecord& part, double wall_s);
  /// State valid until replaced (maps, entropy, plan, exploration), as StepAssembler::AddState.
  /// A part with a stop reason reports the stop at `step`, the message's own step (not the open
  /// one), before the part can complete that step; with end_on_stop the run ends (kStopped)
  /// once that step's record is complete, here or at a later part.
  StepOutcome AddState(std::int64_t step, const StepRecord& part, double wall_s);

  /// The state part of a map: its coverage against the true world (CoverageEvaluator::Coverage
  /// of `data`, row-major as nav_msgs/OccupancyGrid on `info`).
  StepRecord CoveragePart(const GridInfo& info, const std::vector<std::int8_t>& data);

  /// Ends the run, once: nullopt when it has already ended. Except for kStopped, the open step
  /// is completed and evaluated as it is (kSimTimeLimit keeps only the simulator's fields of
  /// it); the returned outcome is that step's. Write the final results after this.
  std::optional<StepOutcome> End(RunEnding ending, double wall_s);
  bool ended() const { return ended_; }

  /// The results so far: RunMetrics::Summarize with the world's name, seed, config and the
  /// wall-clock fields, and the first stop reason reported even after its step's record.
  RunSummary Summary() const;
  /// Writes ResultsJson(Summary()) to the results path (set); the error, or empty when written.
  std::string WriteResults() const;
  /// A snapshot of the results so far for a request before the end: written to the results
  /// path and returned as the message; fails without a path or after End().
  SnapshotResult WriteSnapshot() const;

  const std::string& world_name() const { return world_name_; }
  /// Steps evaluated so far.
  std::int64_t steps() const { return run_.steps(); }
  const RunSessionConfig& config() const { return config_; }

 private:
  StepOutcome Record(const std::optional<StepRecord>& done, double wall_s);

  RunSessionConfig config_;
  std::string world_name_;
  RunMetrics run_;
  CoverageEvaluator coverage_;
  StepAssembler steps_;
  StopTracker stop_;
  bool ended_ = false;
  std::optional<double> wall_start_s_;
  std::optional<double> wall_last_s_;
};

}  // namespace entropy_explorer::metrics
