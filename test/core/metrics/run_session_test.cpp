#include "entropy_explorer/core/metrics/run_session.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/metrics/results_json.h"
#include "entropy_explorer/core/world/world_raster.h"
#include "test_room.h"

namespace entropy_explorer::metrics {
namespace {

// The empty room with one true beacon.
world::World Room() {
  world::World w = EmptyRoom();
  w.beacons = {Vec2(2.0, 2.0)};
  return w;
}

StepRecord Truth(double x) {
  StepRecord r;
  r.true_position = Vec2(x, 0.0);
  return r;
}

StepRecord Estimate(double x) {
  StepRecord r;
  r.estimated_position = Vec2(x, 0.0);
  return r;
}

StepRecord Stop(const std::string& reason) {
  StepRecord r;
  r.stop_reason = reason;
  return r;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RunSessionConfig, ValidateNamesEveryBadField) {
  RunSessionConfig c;
  EXPECT_TRUE(c.Validate().empty());
  c.robot_radius_m = -1.0;
  c.dt_s = 0.0;
  c.publish_every_n_steps = 0;
  c.run.beacon_association_radius_m = -1.0;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 4u);
  std::string all;
  for (const std::string& s : e) all += s + "\n";
  for (const char* field :
       {"robot_radius_m", "dt_s", "publish_every_n_steps", "beacon_association_radius_m"}) {
    EXPECT_NE(all.find(field), std::string::npos) << field << " not named in:\n" << all;
  }
  EXPECT_THROW(RunSession(Room(), c), std::invalid_argument);
}

TEST(RunSession, PublishesEveryNthCompletedStep) {
  RunSessionConfig c;
  c.publish_every_n_steps = 2;
  RunSession s(Room(), c);
  std::vector<std::int64_t> published;
  for (std::int64_t step = 0; step <= 4; ++step) {
    const StepOutcome o = s.AddMeasurement(step, Truth(0.1 * step), 100.0 + step);
    EXPECT_FALSE(o.end);
    if (o.publish) published.push_back(o.publish->step);
  }
  // Steps 0..3 are complete (step 4 is open); of them 0 and 2 are published.
  EXPECT_EQ(published, (std::vector<std::int64_t>{0, 2}));
  EXPECT_EQ(s.steps(), 4);
}

TEST(RunSession, SimulatorStatusAtTheTimeLimitEndsWithTheSimulatorsFieldsOnly) {
  RunSessionConfig c;
  c.run.max_sim_time_s = 0.3;
  RunSession s(Room(), c);
  for (std::int64_t step = 0; step <= 2; ++step) {
    s.AddMeasurement(step, Estimate(0.5), 1.0);
    EXPECT_FALSE(s.AddSimulatorStatus(step, Truth(0.0), 1.0).end);
  }
  s.AddMeasurement(3, Estimate(0.5), 1.0);
  const StepOutcome o = s.AddSimulatorStatus(3, Truth(0.0), 1.0);
  ASSERT_TRUE(o.end);
  EXPECT_EQ(*o.end, RunEnding::kSimTimeLimit);
  EXPECT_FALSE(s.ended());  // the caller ends it, after publishing
  const std::optional<StepOutcome> last = s.End(RunEnding::kSimTimeLimit, 2.0);
  ASSERT_TRUE(last);
  ASSERT_TRUE(last->publish);
  EXPECT_EQ(last->publish->step, 3);
  // Step 3's estimate is a ring output that may or may not have arrived: dropped.
  EXPECT_TRUE(std::isnan(last->publish->localization_error_m));
  const RunSummary summary = s.Summary();
  EXPECT_EQ(summary.steps, 4);
  EXPECT_EQ(summary.localization.all.count, 3u);
  EXPECT_DOUBLE_EQ(summary.sim_time_s, 0.3);
  EXPECT_EQ(summary.stop_reason, std::optional<std::string>("max_sim_time"));
}

TEST(RunSession, StopEndsOnceItsStepIsCompleteInEitherOrder) {
  RunSessionConfig c;
  c.end_on_stop = true;
  // The stop is reported while its step is open: the run ends when the next step begins.
  RunSession report_first(Room(), c);
  report_first.AddMeasurement(2, Truth(0.0), 1.0);
  EXPECT_FALSE(report_first.AddState(2, Stop("no_frontiers"), 1.0).end);
  const StepOutcome next = report_first.AddMeasurement(3, Truth(0.0), 1.0);
  ASSERT_TRUE(next.end);
  EXPECT_EQ(*next.end, RunEnding::kStopped);

  // The stop of step 2 arrives after step 3 opened: step 2 is complete, the run ends now.
  RunSession record_first(Room(), c);
  record_first.AddMeasurement(2, Truth(0.0), 1.0);
  record_first.AddMeasurement(3, Truth(0.0), 1.0);
  const StepOutcome late = record_first.AddState(2, Stop("no_frontiers"), 1.0);
  ASSERT_TRUE(late.end);
  EXPECT_EQ(*late.end, RunEnding::kStopped);
  const std::optional<StepOutcome> end = record_first.End(RunEnding::kStopped, 1.0);
  ASSERT_TRUE(end);
  EXPECT_FALSE(end->publish);  // a stop does not complete the open step
  EXPECT_EQ(record_first.steps(), 1);
  EXPECT_EQ(record_first.Summary().stop_reason, std::optional<std::string>("no_frontiers"));
}

TEST(RunSession, WithoutEndOnStopAStopOnlySetsTheReason) {
  RunSession s(Room(), RunSessionConfig{});
  s.AddMeasurement(0, Truth(0.0), 1.0);
  s.AddMeasurement(1, Truth(0.0), 1.0);
  EXPECT_FALSE(s.AddState(0, Stop("no_candidates"), 1.0).end);
  EXPECT_FALSE(s.AddMeasurement(2, Truth(0.0), 1.0).end);
  EXPECT_EQ(s.Summary().stop_reason, std::optional<std::string>("no_candidates"));
}

TEST(RunSession, EndsOnceAndIgnoresEverythingAfter) {
  RunSession s(Room(), RunSessionConfig{});
  s.AddMeasurement(0, Truth(0.0), 1.0);
  s.AddMeasurement(0, Estimate(0.5), 1.0);
  const std::optional<StepOutcome> last = s.End(RunEnding::kShutdown, 1.5);
  ASSERT_TRUE(last);
  ASSERT_TRUE(last->publish);  // a shutdown counts the open step as it is
  EXPECT_DOUBLE_EQ(last->publish->localization_error_m, 0.5);
  EXPECT_TRUE(s.ended());
  EXPECT_FALSE(s.End(RunEnding::kShutdown, 2.0));
  EXPECT_FALSE(s.End(RunEnding::kStopped, 2.0));
  const StepOutcome ignored = s.AddMeasurement(1, Truth(0.0), 3.0);
  EXPECT_FALSE(ignored.publish);
  EXPECT_FALSE(ignored.end);
  EXPECT_FALSE(s.AddState(2, Stop("x"), 3.0).end);
  EXPECT_FALSE(s.End(RunEnding::kShutdown, 3.0));
  EXPECT_EQ(s.steps(), 1);
  EXPECT_DOUBLE_EQ(s.Summary().wall_time_s, 0.5);  // parts after the end change nothing
}

TEST(RunSession, SummaryCarriesIdentityAndWallClock) {
  RunSessionConfig c;
  c.seed = 7;
  c.config = {{"goal_selector", "entropy"}};
  RunSession s(Room(), c);
  EXPECT_EQ(s.world_name(), "room");
  EXPECT_TRUE(std::isnan(s.Summary().wall_time_s));  // nothing measured yet
  StepRecord entropy;
  entropy.normalized_entropy = 0.9;
  s.AddState(0, entropy, 5.0);  // a state alone does not start the wall clock
  s.AddMeasurement(0, Truth(0.0), 10.0);
  s.AddMeasurement(10, Truth(0.0), 11.0);
  s.AddState(10, entropy, 12.0);
  const RunSummary summary = s.Summary();
  EXPECT_EQ(summary.world, "room");
  EXPECT_EQ(summary.seed, 7u);
  EXPECT_EQ(summary.config, c.config);
  EXPECT_EQ(summary.beacons.true_count, 1);
  EXPECT_DOUBLE_EQ(summary.wall_time_s, 2.0);
  EXPECT_DOUBLE_EQ(summary.sim_time_s, 0.0);  // only step 0 is complete
  EXPECT_DOUBLE_EQ(summary.real_time_factor, 0.0);
}

TEST(RunSession, CoveragePartIsAgainstTheTrueWorld) {
  RunSession s(Room(), RunSessionConfig{});
  const GridInfo info = world::WorldGridInfo(Room(), 0.5, 0.5);
  EXPECT_DOUBLE_EQ(*s.CoveragePart(info, std::vector<std::int8_t>(info.NumCells(), 0)).coverage,
                   1.0);
  EXPECT_DOUBLE_EQ(*s.CoveragePart(info, std::vector<std::int8_t>(info.NumCells(), -1)).coverage,
                   0.0);
  EXPECT_TRUE(std::isnan(*s.CoveragePart(info, {}).coverage));
}

TEST(RunSession, SnapshotsBeforeTheEndAndTheFinalWrite) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ee_run_session_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "results.json").string();
  std::filesystem::remove(path);

  RunSession no_path(Room(), RunSessionConfig{});
  const SnapshotResult none = no_path.WriteSnapshot();
  EXPECT_FALSE(none.ok);
  EXPECT_EQ(none.message, "no results path set");

  RunSessionConfig c;
  c.results_path = path;
  RunSession s(Room(), c);
  s.AddMeasurement(0, Truth(0.0), 1.0);
  s.AddMeasurement(1, Truth(0.0), 1.0);
  const SnapshotResult snapshot = s.WriteSnapshot();
  ASSERT_TRUE(snapshot.ok) << snapshot.message;
  EXPECT_EQ(snapshot.message, ResultsJson(s.Summary()));
  EXPECT_EQ(ReadFile(path), snapshot.message);
  EXPECT_NE(snapshot.message.find("\"steps\": 1"), std::string::npos) << snapshot.message;

  ASSERT_TRUE(s.End(RunEnding::kShutdown, 2.0));
  EXPECT_EQ(s.WriteResults(), "");
  EXPECT_EQ(ReadFile(path), ResultsJson(s.Summary()));
  EXPECT_NE(ReadFile(path).find("\"steps\": 2"), std::string::npos);
  const SnapshotResult after = s.WriteSnapshot();
  EXPECT_FALSE(after.ok);
  EXPECT_EQ(after.message, "final results written");

  RunSessionConfig bad = c;
  bad.results_path = (dir / "missing" / "results.json").string();
  RunSession unwritable(Room(), bad);
  const SnapshotResult failed = unwritable.WriteSnapshot();
  EXPECT_FALSE(failed.ok);
  EXPECT_NE(failed.message.find("missing"), std::string::npos) << failed.message;
  EXPECT_FALSE(unwritable.WriteResults().empty());
  std::filesystem::remove_all(dir);
}

TEST(RunEndingName, NamesTheResultsLogUses) {
  EXPECT_STREQ(RunEndingName(RunEnding::kShutdown), "shutdown");
  EXPECT_STREQ(RunEndingName(RunEnding::kSimTimeLimit), "max_sim_time");
  EXPECT_STREQ(RunEndingName(RunEnding::kStopped), "exploration stopped");
}

}  // namespace
}  // namespace entropy_explorer::metrics
