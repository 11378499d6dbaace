#pragma once

#include <optional>
#include <string>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/sim/fault_schedule.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::sim {

/// A parsed fault schedule, or every problem found. `schedule` is set exactly when `errors` is
/// empty.
struct FaultLoadResult {
  std::optional<FaultSchedule> schedule;
  ValidationErrors errors;

  bool ok() const { return schedule.has_value() && errors.empty(); }
};

/// Parses a fault file (YAML, sim seconds, metres, map frame):
///
///     faults:
///       - {kind: kidnap, at_s: 60.0, to: [12.0, 8.0]}
///       - {kind: beacon_blackout, from_s: 30.0, to_s: 60.0}
///       - {kind: lidar_dropout, from_s: 80.0, to_s: 90.0, fraction: 1.0}
///       - {kind: odometry_bias, from_s: 0.0, to_s: 300.0, scale: [1.05, 0.97],
///          offset_mps: [0.0, 0.02]}
///       - {kind: beam_noise, from_s: 100.0, to_s: 120.0, std_m: 0.2}
///
/// odometry_bias needs scale ([1, 1] when absent) or offset_mps ([0, 0] when absent), or both;
/// every other key shown is required. `faults: []` is a valid empty schedule. Never throws:
/// YAML syntax errors, a missing `faults` list, unknown top-level keys, entries that are not
/// maps, an unknown kind, missing, unknown or mistyped keys, and everything ValidateFaults
/// reports against `world` and `robot_radius_m` come back as messages
/// "<file_label>:<line>: faults[<i>].<key>: <reason>" (the line, 1-based, where known), all of
/// them, not only the first.
FaultLoadResult ParseFaults(const std::string& yaml_text, const std::string& file_label,
                            const world::World& world, double robot_radius_m);

/// Reads and parses the fault file at `path` (see ParseFaults); throws std::invalid_argument
/// whose what() is "invalid fault file <path>:" followed by every message, one per line, when
/// the file cannot be read or has any problem.
FaultSchedule LoadFaultFile(const std::string& path, const world::World& world,
                            double robot_radius_m);

}  // namespace entropy_explorer::sim
