#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::metrics {

/// An injected fault as the results report it: its kind and its time span, sim seconds (a
/// kidnap has start_s = end_s = its at_s).
struct FaultWindow {
  std::string kind;
  double start_s = 0.0;
  double end_s = 0.0;
};

/// When a localization counts as recovered from a fault.
struct FaultRecoveryConfig {
  /// Recovered once the localization error is below this, metres; > 0.
  double error_threshold_m = 0.2;
  /// ... and stays below it for this long, sim seconds; >= 0.
  double hold_s = 5.0;

  /// Every problem found, each naming the field and its value; empty when valid.
  ValidationErrors Validate() const;
};

/// How the localization fared through one fault.
struct FaultRecovery {
  FaultWindow fault;
  /// Largest localization error from the fault's start until the later of its end and the
  /// recovery (the end of the run when it never recovers), metres; NaN without samples there.
  double max_error_m = std::numeric_limits<double>::quiet_NaN();
  /// Seconds from the fault's start to the recovery, unset when it never recovered.
  std::optional<double> recovered_after_s;
};

/// Evaluates one fault against a localization error series (`times_s` increasing, one error
/// per time, metres; non-finite errors count as above the threshold). The recovery is the
/// first sample time t >= start_s from which every sample up to t + hold_s and up to end_s is
/// below error_threshold_m, and the series reaches t + hold_s (a run that ends sooner leaves
/// the fault unrecovered). So a window fault counts as recovered only once the error is back
/// under the threshold for the rest of the window and hold_s beyond the recovery, and an error
/// that dips below the threshold for less than hold_s and rises again does not recover.
/// Times within 1e-9 s of a bound count as on it. `times_s` and `errors_m` must have the same
/// size (throws std::invalid_argument otherwise, and for an invalid config).
FaultRecovery EvaluateFaultRecovery(const FaultWindow& fault, const std::vector<double>& times_s,
                                    const std::vector<double>& errors_m,
                                    const FaultRecoveryConfig& config = {});

}  // namespace entropy_explorer::metrics
