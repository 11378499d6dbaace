#include "entropy_explorer/core/metrics/summary_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace entropy_explorer::metrics {
namespace {

TEST(SummaryStats, EmptySampleIsAllNaN) {
  const SummaryStats s = Summarize({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.rmse));
  EXPECT_TRUE(std::isnan(s.max));
  EXPECT_TRUE(std::isnan(s.stddev));
  EXPECT_TRUE(std::isnan(s.median));
  EXPECT_TRUE(std::isnan(s.p95));
}

TEST(SummaryStats, KnownAnswersOddCount) {
  // 1, 2, 3, 4, 10: mean 4, deviations -3 -2 -1 0 6 -> variance 50 / 5 = 10, median 3,
  // sum of squares 130 -> rmse sqrt(26).
  const SummaryStats s = Summarize({10.0, 1.0, 3.0, 2.0, 4.0});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.stddev, std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(26.0));
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  // Rank 0.95 * 4 = 3.8: 4 + 0.8 (10 - 4) = 8.8.
  EXPECT_DOUBLE_EQ(s.p95, 8.8);
}

TEST(SummaryStats, EvenCountMedianIsMeanOfMiddleTwo) {
  const SummaryStats s = Summarize({4.0, 1.0, 3.0, 100.0});
  EXPECT_DOUBLE_EQ(s.median, 3.5);
  const SummaryStats two = Summarize({3.0, 4.0});
  EXPECT_DOUBLE_EQ(two.median, 3.5);
  EXPECT_DOUBLE_EQ(two.stddev, 0.5);
  EXPECT_DOUBLE_EQ(two.rmse, std::sqrt(12.5));
}

TEST(SummaryStats, P95InterpolatesBetweenTheClosestRanks) {
  // 0, 1, ..., 20 shuffled: rank 0.95 * 20 = 19 exactly -> 19.
  std::vector<double> v;
  for (int i = 0; i <= 20; ++i) v.push_back(static_cast<double>((i * 8) % 21));
  EXPECT_DOUBLE_EQ(Summarize(v).p95, 19.0);
  // Two values: rank 0.95 -> 3 + 0.95 (4 - 3).
  EXPECT_DOUBLE_EQ(Summarize({4.0, 3.0}).p95, 3.95);
  // Ties at the top: 1, 5, 5, 5 -> rank 2.85 between two fives.
  EXPECT_DOUBLE_EQ(Summarize({5.0, 1.0, 5.0, 5.0}).p95, 5.0);
}

TEST(SummaryStats, SingleValue) {
  const SummaryStats s = Summarize({2.5});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.stddev, 0.0);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.max, 2.5);
  EXPECT_DOUBLE_EQ(s.p95, 2.5);
}

TEST(SummaryStats, LargeCommonOffsetKeepsTheSpread) {
  // A naive sum-of-squares variance loses 0.25 entirely at 1e8 (double ulp there is ~1.5e-8,
  // squared terms ~1e16 with ulp 2): the two-pass formula keeps it.
  const SummaryStats s = Summarize({1e8 + 0.5, 1e8 - 0.5, 1e8 + 0.5, 1e8 - 0.5});
  EXPECT_NEAR(s.stddev, 0.5, 1e-6);
}

}  // namespace
}  // namespace entropy_explorer::metrics
