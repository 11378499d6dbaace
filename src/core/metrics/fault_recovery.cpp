#include "entropy_explorer/core/metrics/fault_recovery.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::metrics {
namespace {

constexpr double kTimeTolerance = 1e-9;

bool Good(double error_m, double threshold_m) {
  return std::isfinite(error_m) && error_m < threshold_m;
}

}  // namespace

ValidationErrors FaultRecoveryConfig::Validate() const {
  ValidationErrors e;
  if (!(std::isfinite(error_threshold_m) && error_threshold_m > 0.0))
    e.push_back(Describe("error_threshold_m", error_threshold_m, "finite and > 0"));
  if (!FiniteAtLeast(hold_s, 0.0)) e.push_back(Describe("hold_s", hold_s, "finite and >= 0"));
  return e;
}

FaultRecovery EvaluateFaultRecovery(const FaultWindow& fault, const std::vector<double>& times_s,
                                    const std::vector<double>& errors_m,
                                    const FaultRecoveryConfig& config) {
  ThrowIfErrors(config.Validate(), "EvaluateFaultRecovery: invalid config:");
  if (times_s.size() != errors_m.size()) {
    throw std::invalid_argument("EvaluateFaultRecovery: " + std::to_string(times_s.size()) +
                                " times for " + std::to_string(errors_m.size()) + " errors");
  }
  FaultRecovery out;
  out.fault = fault;
  const std::size_t n = times_s.size();
  const auto first = static_cast<std::size_t>(
      std::lower_bound(times_s.begin(), times_s.end(), fault.start_s - kTimeTolerance) -
      times_s.begin());
  // Scan once: `candidate` is the start of the current run of good samples.
  std::optional<std::size_t> candidate;
  std::optional<std::size_t> recovered;
  for (std::size_t i = first; i < n && !recovered; ++i) {
    if (!Good(errors_m[i], config.error_threshold_m)) {
      candidate.reset();
      continue;
    }
    if (!candidate) candidate = i;
    const double start = times_s[*candidate];
    const double needed_until = std::max(start + config.hold_s, fault.end_s);
    if (times_s[i] >= needed_until - kTimeTolerance) recovered = candidate;
  }
  const double until_s =
      recovered ? std::max(times_s[*recovered], fault.end_s) : std::numeric_limits<double>::max();
  for (std::size_t i = first; i < n && times_s[i] <= until_s + kTimeTolerance; ++i) {
    const double e = errors_m[i];
    if (std::isfinite(e) && !(e <= out.max_error_m)) out.max_error_m = e;
  }
  if (recovered) out.recovered_after_s = times_s[*recovered] - fault.start_s;
  return out;
}

}  // namespace entropy_explorer::metrics
