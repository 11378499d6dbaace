#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace entropy_explorer::metrics {

/// Summary of a sample of values (errors in metres, times in seconds, ...). Every statistic is
/// NaN when the sample is empty.
struct SummaryStats {
  std::size_t count = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  /// Root mean square, sqrt((1/n) sum x^2).
  double rmse = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  /// Population standard deviation, sqrt((1/n) sum (x - mean)^2) (0 for a single value).
  double stddev = std::numeric_limits<double>::quiet_NaN();
  /// Middle value; the mean of the two middle values for an even count.
  double median = std::numeric_limits<double>::quiet_NaN();
  /// 95th percentile by linear interpolation between the closest ranks: with the values sorted
  /// x_0 <= ... <= x_{n-1} and r = 0.95 (n - 1), x_floor(r) + (r - floor(r)) (x_floor(r)+1 -
  /// x_floor(r)) (numpy's default percentile; the value itself for n = 1).
  double p95 = std::numeric_limits<double>::quiet_NaN();
};

/// Statistics of `values` in one deterministic pass order (sums in index order, so the same
/// values give bit-identical results). The values must be finite (RunMetrics never records a
/// non-finite sample); with NaN or Inf the results are unspecified. O(n), including the median
/// and the 95th percentile (nth_element on a copy).
SummaryStats Summarize(const std::vector<double>& values);

}  // namespace entropy_explorer::metrics
