#include "entropy_explorer/core/metrics/results_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>

namespace entropy_explorer::metrics {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

RunSummary SmallSummary() {
  RunSummary s;
  s.world = "round_trip";
  s.seed = 7;
  s.sim_time_s = 2.5;
  s.wall_time_s = 0.5;
  s.real_time_factor = 5.0;
  s.steps = 26;
  s.stop_reason = "no_candidates";
  s.reachable_frontier_cells_at_stop = 0;
  s.goals_blacklisted = 3;
  s.coverage = 0.925;
  s.coverage_milestones[0].time_s = 2.0;
  s.coverage_milestones[0].path_length_m = 1.75;
  s.path_length_m = 2.25;
  s.entropy_start = 0.99;
  s.entropy_final = 0.5;
  s.odometry.all.count = 26;
  s.odometry.all.mean = 0.125;
  s.odometry.all.rmse = 0.25;
  s.odometry.all.max = 0.5;
  s.odometry.first.mean = 0.0625;
  s.odometry.first.stddev = 0.03125;
  s.odometry.after.mean = 0.375;
  s.odometry.after.stddev = 0.1;
  s.beacons.true_count = 9;
  s.beacons.mapped_count = 2;
  s.beacons.mse_m2 = 0.01;
  s.beacons.missed = 7;
  s.collisions = 0;
  s.cross_track_error_m.count = 25;
  s.cross_track_error_m.mean = 0.0125;
  s.cross_track_error_m.median = 0.01;
  s.cross_track_error_m.p95 = 0.03125;
  s.config = {{"planner", "astar"}, {"beacon_mapper", "kalman"}};
  return s;
}

TEST(ResultsJson, GoldenSmallSummary) {
  const std::string expected =
      "{\n"
      "  \"world\": \"round_trip\",\n"
      "  \"seed\": 7,\n"
      "  \"sim_time_s\": 2.5,\n"
      "  \"wall_time_s\": 0.5,\n"
      "  \"real_time_factor\": 5,\n"
      "  \"steps\": 26,\n"
      "  \"stop_reason\": \"no_candidates\",\n"
      "  \"reachable_frontier_cells_at_stop\": 0,\n"
      "  \"goals_blacklisted\": 3,\n"
      "  \"coverage\": 0.925,\n"
      "  \"time_to_coverage_s\": {\"0.9\": 2, \"0.95\": null, \"0.99\": null},\n"
      "  \"path_length_to_coverage_m\": {\"0.9\": 1.75, \"0.95\": null, \"0.99\": null},\n"
      "  \"path_length_m\": 2.25,\n"
      "  \"normalized_entropy\": {\"start\": 0.99, \"final\": 0.5},\n"
      "  \"localization_error_m\": null,\n"
      "  \"odometry_error_m\": {\"samples\": 26, \"mean\": 0.125, \"rmse\": 0.25, \"max\": 0.5, "
      "\"first_20_steps\": {\"mean\": 0.0625, \"std\": 0.03125}, "
      "\"after_20_steps\": {\"mean\": 0.375, \"std\": 0.1}},\n"
      "  \"beacons\": {\"true\": 9, \"mapped\": 2, \"mse_m2\": 0.01, \"missed\": 7, "
      "\"spurious\": 0},\n"
      "  \"collisions\": 0,\n"
      "  \"cross_track_error_m\": {\"samples\": 25, \"mean\": 0.0125, \"median\": 0.01, \"p95\": 0.03125},\n"
      "  \"planning_time_ms\": {\"count\": 0, \"mean\": null, \"max\": null},\n"
      "  \"config\": {\"beacon_mapper\": \"kalman\", \"planner\": \"astar\"}\n"
      "}\n";
  EXPECT_EQ(ResultsJson(SmallSummary()), expected);
}

TEST(ResultsJson, WithoutWallClockKeysTheRestIsUnchanged) {
  RunSummary a = SmallSummary();
  RunSummary b = SmallSummary();
  b.wall_time_s = 123.0;
  b.real_time_factor = 0.02;
  b.planning_time_ms.count = 3;
  b.planning_time_ms.mean = 1.0;
  ResultsJsonOptions reproducible;
  reproducible.include_wall_clock = false;
  const std::string ja = ResultsJson(a, reproducible);
  EXPECT_EQ(ja, ResultsJson(b, reproducible));
  EXPECT_EQ(ja.find("wall_time_s"), std::string::npos);
  EXPECT_EQ(ja.find("real_time_factor"), std::string::npos);
  EXPECT_EQ(ja.find("planning_time_ms"), std::string::npos);
  EXPECT_NE(ResultsJson(a), ResultsJson(b));
}

TEST(ResultsJson, NaNInfAndUnsetAreNull) {
  RunSummary s;
  s.coverage = kNaN;
  s.path_length_m = std::numeric_limits<double>::infinity();
  s.beacons.mse_m2 = -std::numeric_limits<double>::infinity();
  const std::string j = ResultsJson(s);
  EXPECT_NE(j.find("\"coverage\": null,"), std::string::npos);
  EXPECT_NE(j.find("\"path_length_m\": null,"), std::string::npos);
  EXPECT_NE(j.find("\"mse_m2\": null,"), std::string::npos);
  EXPECT_NE(j.find("\"stop_reason\": null,"), std::string::npos);
  EXPECT_NE(j.find("\"collisions\": null,"), std::string::npos);
  EXPECT_NE(j.find("\"reachable_frontier_cells_at_stop\": null,"), std::string::npos);
  EXPECT_NE(j.find("\"goals_blacklisted\": null,"), std::string::npos);
  EXPECT_NE(j.find("\"sim_time_s\": null,"), std::string::npos);
  EXPECT_NE(j.find("\"localization_error_m\": null,"), std::string::npos);
  EXPECT_NE(j.find("\"config\": {}\n"), std::string::npos);
  EXPECT_EQ(j.find("nan"), std::string::npos);
  EXPECT_EQ(j.find("inf"), std::string::npos);
}

TEST(ResultsJson, SplitKeysFollowTheSplitStep) {
  RunSummary s = SmallSummary();
  s.split_step = 50;
  const std::string j = ResultsJson(s);
  EXPECT_NE(j.find("\"first_50_steps\""), std::string::npos);
  EXPECT_NE(j.find("\"after_50_steps\""), std::string::npos);
}

TEST(JsonNumber, ShortestRoundTrip) {
  EXPECT_EQ(JsonNumber(0.1), "0.1");
  EXPECT_EQ(JsonNumber(30.0), "30");
  EXPECT_EQ(JsonNumber(-2.5), "-2.5");
  EXPECT_EQ(JsonNumber(1e300), "1e+300");
  EXPECT_EQ(JsonNumber(kNaN), "null");
  EXPECT_EQ(JsonNumber(-std::numeric_limits<double>::infinity()), "null");
  // 0.1 + 0.2 needs all 17 digits; 1/3 needs 16.
  EXPECT_EQ(JsonNumber(0.1 + 0.2), "0.30000000000000004");
  for (double v : {1.0 / 3.0, 0.1 + 0.2, 2.0 / 7.0 * 1e-9, 123456.789, 5e-324,
                   std::numeric_limits<double>::max()}) {
    EXPECT_EQ(std::strtod(JsonNumber(v).c_str(), nullptr), v) << JsonNumber(v);
  }
}

TEST(JsonString, Escaping) {
  EXPECT_EQ(JsonString("plain"), "\"plain\"");
  EXPECT_EQ(JsonString("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonString("l1\nl2\tx\r\b\f"), "\"l1\\nl2\\tx\\r\\b\\f\"");
  EXPECT_EQ(JsonString(std::string("\x01\x1f", 2)), "\"\\u0001\\u001f\"");
  EXPECT_EQ(JsonString("caf\xc3\xa9 /"), "\"caf\xc3\xa9 /\"");  // UTF-8 and '/' pass through
}

TEST(ResultsJson, WorldNameAndConfigAreEscaped) {
  RunSummary s = SmallSummary();
  s.world = "my \"world\"\n";
  s.config = {{"key\\", "va\"lue"}};
  const std::string j = ResultsJson(s);
  EXPECT_NE(j.find("\"world\": \"my \\\"world\\\"\\n\","), std::string::npos);
  EXPECT_NE(j.find("\"config\": {\"key\\\\\": \"va\\\"lue\"}"), std::string::npos);
}

TEST(ResultsJson, IdenticalRunsGiveByteIdenticalJson) {
  auto run = [] {
    RunMetrics metrics({Vec2(1.0, 1.0), Vec2(3.0, 1.0)});
    for (int k = 0; k < 40; ++k) {
      StepRecord r;
      r.step = k;
      r.time_s = k / 10.0;
      r.true_position = Vec2(0.1 * k, 1.0 / 3.0);
      r.odom_position = Vec2(0.1 * k + 0.01 * std::sin(k), 0.34);
      r.estimated_position = Vec2(0.1 * k, 0.3);
      r.coverage = 0.025 * k;
      r.normalized_entropy = 1.0 - 0.02 * k;
      r.path_length_m = 0.1 * k;
      r.collisions = 0;
      if (k == 5) r.mapped_beacons = std::vector<Vec2>{Vec2(1.1, 0.9)};
      if (k == 0) r.plan = std::vector<Vec2>{Vec2(0.0, 0.0), Vec2(4.0, 0.0)};
      metrics.AddStep(r);
    }
    RunSummary s = metrics.Summarize();
    s.world = "w";
    s.seed = 3;
    return ResultsJson(s, ResultsJsonOptions{false});
  };
  const std::string a = run();
  EXPECT_EQ(a, run());
  EXPECT_NE(a.find("\"time_to_coverage_s\": {\"0.9\": 3.6, \"0.95\": 3.8, \"0.99\": null}"),
            std::string::npos)
      << a;
}

TEST(WriteFileAtomically, WritesCompletelyAndReportsErrors) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ee_metrics_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "results.json").string();
  ASSERT_EQ(WriteFileAtomically(path, "first"), "");
  ASSERT_EQ(WriteFileAtomically(path, ResultsJson(SmallSummary())), "");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), ResultsJson(SmallSummary()));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const std::string error = WriteFileAtomically((dir / "missing" / "r.json").string(), "x");
  EXPECT_NE(error.find("missing/r.json.tmp"), std::string::npos) << error;
  EXPECT_NE(WriteFileAtomically("", "x"), "");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace entropy_explorer::metrics
