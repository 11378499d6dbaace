#pragma once

#include <string>

#include "entropy_explorer/core/metrics/run_metrics.h"

namespace entropy_explorer::metrics {

struct ResultsJsonOptions {
  /// Write the wall-clock keys "wall_time_s", "real_time_factor" and "planning_time_ms". They
  /// are the ONLY keys whose values differ between two runs of the same world, seed and
  /// parameters; without them the whole document is byte-identical for identical runs.
  bool include_wall_clock = true;
};

/// The results of a run as JSON (SPEC section 7), keys in this order:
/// "world", "seed", "sim_time_s", "wall_time_s", "real_time_factor", "steps", "stop_reason",
/// "reachable_frontier_cells_at_stop", "goals_blacklisted", "coverage", "time_to_coverage_s"
/// {"0.9", "0.95", "0.99"}, "path_length_to_coverage_m"
/// {same keys}, "path_length_m", "normalized_entropy" {"start", "final"},
/// "localization_error_m" and "odometry_error_m" {"samples", "mean", "rmse", "max",
/// "first_<N>_steps" {"mean", "std"}, "after_<N>_steps" {"mean", "std"}} with N = split_step
/// (null as a whole when there is no sample, e.g. localization off), "beacons" {"true",
/// "mapped", "mse_m2", "missed", "spurious"}, "collisions", "cross_track_error_m" {"samples",
/// "mean", "median"}, "planning_time_ms" {"count", "mean", "max"}, "faults" (only when the
/// run had faults: a list of {"kind", "start_s", "end_s", "max_error_m", "recovered_after_s"},
/// see FaultRecovery), "config" {key: string, in key order}.
///
/// Formatting is fixed: two-space indentation, one top-level key per line, nested objects on
/// one line, a final newline. Numbers are the shortest of %.15g / %.16g / %.17g (C locale) that
/// reads back to the same double, so every finite value round-trips exactly; NaN and +-Inf
/// are written as null, as is an unset optional (a coverage level never reached, no stop
/// reason). Strings are escaped per RFC 8259 (quote, backslash, control characters); other
/// bytes, e.g. UTF-8, are copied.
std::string ResultsJson(const RunSummary& summary, const ResultsJsonOptions& options = {});

/// Writes `text` to `path` completely or not at all: into "<path>.tmp" first, then renamed
/// over `path`, so a reader never sees a half-written file (also when the process is being shut
/// down). Returns "" on success, else a message naming the path and the reason.
std::string WriteFileAtomically(const std::string& path, const std::string& text);

/// A JSON number for `value` as ResultsJson writes it ("null" when not finite).
std::string JsonNumber(double value);
/// `text` as a quoted, escaped JSON string.
std::string JsonString(const std::string& text);

}  // namespace entropy_explorer::metrics
