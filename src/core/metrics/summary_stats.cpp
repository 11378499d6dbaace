#include "entropy_explorer/core/metrics/summary_stats.h"

#include <algorithm>
#include <cmath>

namespace entropy_explorer::metrics {

SummaryStats Summarize(const std::vector<double>& values) {
  SummaryStats s;
  s.count = values.size();
  if (values.empty()) return s;
  const double n = static_cast<double>(values.size());
  double sum = 0.0, sum_sq = 0.0, max = -std::numeric_limits<double>::infinity();
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
    max = std::max(max, v);
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  s.max = max;
  // Second pass around the mean: no cancellation for errors with a large common offset.
  double dev_sq = 0.0;
  for (double v : values) dev_sq += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(dev_sq / n);

  std::vector<double> sorted = values;
  const std::size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + mid, sorted.end());
  const double upper = sorted[mid];
  if (sorted.size() % 2 == 1) {
    s.median = upper;
  } else {
    const double lower = *std::max_element(sorted.begin(), sorted.begin() + mid);
    s.median = 0.5 * (lower + upper);
  }
  const double rank = 0.95 * (n - 1.0);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  std::nth_element(sorted.begin(), sorted.begin() + lo, sorted.end());
  const double at_lo = sorted[lo];
  // After nth_element every element past lo is >= sorted[lo]: the next rank is their minimum.
  const double at_hi =
      lo + 1 < sorted.size() ? *std::min_element(sorted.begin() + lo + 1, sorted.end()) : at_lo;
  s.p95 = at_lo + (rank - static_cast<double>(lo)) * (at_hi - at_lo);
  return s;
}

}  // namespace entropy_explorer::metrics
