#include "entropy_explorer/core/metrics/fault_recovery.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "entropy_explorer/core/metrics/results_json.h"
#include "entropy_explorer/core/metrics/run_metrics.h"

namespace entropy_explorer::metrics {
namespace {

// Errors sampled every 0.1 s from 0 to `end_s`, error(t) given.
struct Series {
  std::vector<double> times, errors;
};
Series Sample(double end_s, const std::function<double(double)>& error) {
  Series s;
  for (int k = 0; k * 0.1 <= end_s + 1e-9; ++k) {
    s.times.push_back(k * 0.1);
    s.errors.push_back(error(k * 0.1));
  }
  return s;
}

FaultRecovery Evaluate(const FaultWindow& f, const Series& s) {
  return EvaluateFaultRecovery(f, s.times, s.errors);
}

const FaultWindow kKidnapAt60{"kidnap", 60.0, 60.0};

TEST(FaultRecoveryTest, KidnapThatRecovers) {
  // 0.05 m before the kidnap, 3 m just after it, falling linearly to 0.05 m at 70 s.
  const Series s = Sample(100.0, [](double t) {
    if (t < 60.0 - 1e-9) return 0.05;
    if (t < 70.0) return 3.0 - 0.295 * (t - 60.0);
    return 0.05;
  });
  const FaultRecovery r = Evaluate(kKidnapAt60, s);
  EXPECT_EQ(r.fault.kind, "kidnap");
  EXPECT_DOUBLE_EQ(r.max_error_m, 3.0);
  ASSERT_TRUE(r.recovered_after_s.has_value());
  // 3 - 0.295 d < 0.2 from d > 9.49 s: the first sample under it is at 69.5 s.
  EXPECT_NEAR(*r.recovered_after_s, 9.5, 1e-9);
}

TEST(FaultRecoveryTest, NeverRecovers) {
  const Series s = Sample(100.0, [](double t) { return t < 60.0 - 1e-9 ? 0.05 : 1.5; });
  const FaultRecovery r = Evaluate(kKidnapAt60, s);
  EXPECT_DOUBLE_EQ(r.max_error_m, 1.5);
  EXPECT_FALSE(r.recovered_after_s.has_value());
}

TEST(FaultRecoveryTest, ShortDipBelowTheThresholdDoesNotCount) {
  // Under 0.2 m during [62, 65) (3 s < 5 s), up to 1 m again, then good from 80 s on.
  const Series s = Sample(100.0, [](double t) {
    if (t < 60.0 - 1e-9) return 0.05;
    if (t >= 62.0 - 1e-9 && t < 65.0 - 1e-9) return 0.1;
    if (t < 80.0 - 1e-9) return t < 70.0 ? 0.5 : 1.0;
    return 0.1;
  });
  const FaultRecovery r = Evaluate(kKidnapAt60, s);
  ASSERT_TRUE(r.recovered_after_s.has_value());
  EXPECT_NEAR(*r.recovered_after_s, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.max_error_m, 1.0);
}

TEST(FaultRecoveryTest, RunEndingBeforeTheHoldLeavesItUnrecovered) {
  // Good from 97 s on, but the run ends at 100 s: 3 s of the 5 s are seen.
  const Series s = Sample(100.0, [](double t) { return t < 97.0 - 1e-9 ? 1.0 : 0.1; });
  EXPECT_FALSE(Evaluate(kKidnapAt60, s).recovered_after_s.has_value());
  // Exactly 5 s seen is enough.
  const Series s5 = Sample(100.0, [](double t) { return t < 95.0 - 1e-9 ? 1.0 : 0.1; });
  const FaultRecovery r = Evaluate(kKidnapAt60, s5);
  ASSERT_TRUE(r.recovered_after_s.has_value());
  EXPECT_NEAR(*r.recovered_after_s, 35.0, 1e-9);
}

TEST(FaultRecoveryTest, WindowFaultMustBeGoodThroughItsEnd) {
  const FaultWindow blackout{"beacon_blackout", 30.0, 60.0};
  // Fine throughout: recovered at once, the max over the whole window.
  const Series fine = Sample(100.0, [](double t) { return 0.05 + 0.001 * t; });
  const FaultRecovery a = Evaluate(blackout, fine);
  ASSERT_TRUE(a.recovered_after_s.has_value());
  EXPECT_NEAR(*a.recovered_after_s, 0.0, 1e-12);
  EXPECT_NEAR(a.max_error_m, 0.05 + 0.001 * 60.0, 1e-12);
  // Good for 10 s, diverged in the middle of the window, back under 0.2 m from 50 s: recovery
  // counts from 50 s (good through the end at 60 s and 5 s on), not from 30 s.
  const Series dip = Sample(100.0, [](double t) {
    return (t >= 40.0 - 1e-9 && t < 50.0 - 1e-9) ? 0.8 : 0.1;
  });
  const FaultRecovery b = Evaluate(blackout, dip);
  ASSERT_TRUE(b.recovered_after_s.has_value());
  EXPECT_NEAR(*b.recovered_after_s, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(b.max_error_m, 0.8);
}

TEST(FaultRecoveryTest, NoSamplesGivesNullMax) {
  const FaultRecovery r = EvaluateFaultRecovery(kKidnapAt60, {}, {});
  EXPECT_TRUE(std::isnan(r.max_error_m));
  EXPECT_FALSE(r.recovered_after_s.has_value());
}

TEST(FaultRecoveryTest, BadInputIsRefused) {
  EXPECT_THROW(EvaluateFaultRecovery(kKidnapAt60, {1.0}, {}), std::invalid_argument);
  FaultRecoveryConfig c;
  c.error_threshold_m = 0.0;
  c.hold_s = -1.0;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("error_threshold_m"), std::string::npos);
  EXPECT_NE(e[1].find("hold_s"), std::string::npos);
  EXPECT_THROW(EvaluateFaultRecovery(kKidnapAt60, {}, {}, c), std::invalid_argument);
}

StepRecord Record(std::int64_t step, const Vec2& truth, const Vec2& estimate) {
  StepRecord r;
  r.step = step;
  r.time_s = step * 0.1;
  r.true_position = truth;
  r.estimated_position = estimate;
  return r;
}

TEST(FaultRecoveryTest, RunMetricsReportsEveryFaultFromTheLocalizationError) {
  RunMetricsConfig config;
  config.faults = {{"kidnap", 2.0, 2.0}, {"beacon_blackout", 1.0, 3.0}};
  RunMetrics run({}, config);
  // 1 m of error during [2, 4) s, 0.05 m otherwise, for 10 s.
  for (int k = 0; k <= 100; ++k) {
    const double e = (k >= 20 && k < 40) ? 1.0 : 0.05;
    run.AddStep(Record(k, Vec2(1.0, 1.0), Vec2(1.0 + e, 1.0)));
  }
  const RunSummary s = run.Summarize();
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[0].fault.kind, "kidnap");
  EXPECT_NEAR(s.faults[0].max_error_m, 1.0, 1e-12);
  ASSERT_TRUE(s.faults[0].recovered_after_s.has_value());
  EXPECT_NEAR(*s.faults[0].recovered_after_s, 2.0, 1e-9);
  EXPECT_EQ(s.faults[1].fault.kind, "beacon_blackout");
  ASSERT_TRUE(s.faults[1].recovered_after_s.has_value());
  EXPECT_NEAR(*s.faults[1].recovered_after_s, 3.0, 1e-9);

  RunMetricsConfig bad;
  bad.faults = {{"beam_noise", 5.0, 4.0}};
  bad.recovery.hold_s = -1.0;
  const ValidationErrors e = bad.Validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("faults[0] (beam_noise)"), std::string::npos) << e[0];
  EXPECT_NE(e[1].find("recovery.hold_s"), std::string::npos) << e[1];
}

TEST(FaultRecoveryTest, ResultsJsonWritesTheFaultsOnlyWhenThereAreAny) {
  RunSummary s;
  EXPECT_EQ(ResultsJson(s).find("\"faults\""), std::string::npos);
  FaultRecovery kidnap;
  kidnap.fault = {"kidnap", 60.0, 60.0};
  kidnap.max_error_m = 2.5;
  kidnap.recovered_after_s = 7.25;
  FaultRecovery blackout;
  blackout.fault = {"beacon_blackout", 30.0, 60.0};
  blackout.max_error_m = 0.125;
  s.faults = {kidnap, blackout};
  const std::string json = ResultsJson(s);
  EXPECT_NE(json.find("  \"faults\": [{\"kind\": \"kidnap\", \"start_s\": 60, \"end_s\": 60, "
                      "\"max_error_m\": 2.5, \"recovered_after_s\": 7.25}, "
                      "{\"kind\": \"beacon_blackout\", \"start_s\": 30, \"end_s\": 60, "
                      "\"max_error_m\": 0.125, \"recovered_after_s\": null}],\n  \"config\""),
            std::string::npos)
      << json;
}

}  // namespace
}  // namespace entropy_explorer::metrics
