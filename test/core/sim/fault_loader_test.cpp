#include "entropy_explorer/core/sim/fault_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/world/world_loader.h"
#include "test_worlds.h"

namespace entropy_explorer::sim {
namespace {

namespace fs = std::filesystem;

const char* const kLabel = "f.yaml";

// A 10 x 8 m room with a 2 x 2 m block at [4, 6] x [3, 5].
world::World Room() {
  world::World w = testing::BoxWorld(10.0, 8.0);
  w.start = Vec2(1.0, 1.0);
  w.obstacles.push_back(testing::Rect(4.0, 3.0, 6.0, 5.0));
  return w;
}

FaultLoadResult Parse(const std::string& text) { return ParseFaults(text, kLabel, Room(), 0.1); }

std::string Join(const ValidationErrors& errors) {
  std::string out;
  for (const std::string& e : errors) out += e + "\n";
  return out;
}

// Exactly one error, starting with "<label>:<line>: <entry>: " and containing `reason`.
void ExpectOneError(const FaultLoadResult& r, int line, const std::string& entry,
                    const std::string& reason) {
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.schedule.has_value());
  ASSERT_EQ(r.errors.size(), 1u) << Join(r.errors);
  const std::string prefix = std::string(kLabel) + ":" + std::to_string(line) + ": " + entry + ": ";
  EXPECT_EQ(r.errors[0].rfind(prefix, 0), 0u) << r.errors[0] << "\nexpected prefix " << prefix;
  EXPECT_NE(r.errors[0].find(reason), std::string::npos) << r.errors[0];
}

TEST(FaultLoaderTest, ParsesEveryKind) {
  const FaultLoadResult r = Parse(
      "faults:\n"
      "  - {kind: kidnap, at_s: 60.0, to: [8.0, 6.5]}\n"
      "  - {kind: beacon_blackout, from_s: 30.0, to_s: 60.0}\n"
      "  - {kind: lidar_dropout, from_s: 80.0, to_s: 90.0, fraction: 0.5}\n"
      "  - {kind: odometry_bias, from_s: 0.0, to_s: 300.0, scale: [1.05, 0.97],"
      " offset_mps: [0.0, 0.02]}\n"
      "  - {kind: beam_noise, from_s: 100.0, to_s: 120.0, std_m: 0.2}\n");
  ASSERT_TRUE(r.ok()) << Join(r.errors);
  const auto& f = r.schedule->faults();
  ASSERT_EQ(f.size(), 5u);
  EXPECT_EQ(f[0].kind, FaultKind::kKidnap);
  EXPECT_EQ(f[0].from_s, 60.0);
  EXPECT_EQ(f[0].to_s, 60.0);
  EXPECT_EQ(f[0].to, Vec2(8.0, 6.5));
  EXPECT_EQ(f[1].kind, FaultKind::kBeaconBlackout);
  EXPECT_EQ(f[1].from_s, 30.0);
  EXPECT_EQ(f[1].to_s, 60.0);
  EXPECT_EQ(f[2].kind, FaultKind::kLidarDropout);
  EXPECT_EQ(f[2].fraction, 0.5);
  EXPECT_EQ(f[3].kind, FaultKind::kOdometryBias);
  EXPECT_EQ(f[3].scale, Vec2(1.05, 0.97));
  EXPECT_EQ(f[3].offset_mps, Vec2(0.0, 0.02));
  EXPECT_EQ(f[4].kind, FaultKind::kBeamNoise);
  EXPECT_EQ(f[4].std_m, 0.2);
  EXPECT_EQ(FaultKindName(f[4].kind), "beam_noise");
}

TEST(FaultLoaderTest, EmptyListIsAValidEmptySchedule) {
  const FaultLoadResult r = Parse("faults: []\n");
  ASSERT_TRUE(r.ok()) << Join(r.errors);
  EXPECT_TRUE(r.schedule->empty());
}

TEST(FaultLoaderTest, OdometryBiasNeedsScaleOrOffsetAndDefaultsTheOther) {
  const FaultLoadResult scale_only =
      Parse("faults:\n  - {kind: odometry_bias, from_s: 0, to_s: 10, scale: [2, 1]}\n");
  ASSERT_TRUE(scale_only.ok()) << Join(scale_only.errors);
  EXPECT_EQ(scale_only.schedule->faults()[0].offset_mps, Vec2::Zero());
  const FaultLoadResult offset_only =
      Parse("faults:\n  - {kind: odometry_bias, from_s: 0, to_s: 10, offset_mps: [0, 0.1]}\n");
  ASSERT_TRUE(offset_only.ok()) << Join(offset_only.errors);
  EXPECT_EQ(offset_only.schedule->faults()[0].scale, Vec2::Ones());
  ExpectOneError(Parse("faults:\n  - {kind: odometry_bias, from_s: 0, to_s: 10}\n"), 2,
                 "faults[0].scale", "needs scale, offset_mps or both");
}

TEST(FaultLoaderTest, UnknownKindIsNamed) {
  ExpectOneError(Parse("faults:\n"
                       "  - {kind: beacon_blackout, from_s: 1, to_s: 2}\n"
                       "  - {kind: teleport, at_s: 5, to: [1, 1]}\n"),
                 3, "faults[1].kind", "unknown kind 'teleport' (expected one of kidnap, ");
}

TEST(FaultLoaderTest, MissingKeysAreNamed) {
  ExpectOneError(Parse("faults:\n  - {at_s: 5, to: [1, 1]}\n"), 2, "faults[0].kind", "missing");
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, to: [1, 1]}\n"), 2, "faults[0].at_s",
                 "missing (kidnap needs at_s, to)");
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, at_s: 3}\n"), 2, "faults[0].to", "missing");
  ExpectOneError(Parse("faults:\n  - {kind: beacon_blackout, from_s: 3}\n"), 2, "faults[0].to_s",
                 "missing");
  ExpectOneError(Parse("faults:\n  - {kind: lidar_dropout, from_s: 3, to_s: 4}\n"), 2,
                 "faults[0].fraction", "missing");
  ExpectOneError(Parse("faults:\n  - {kind: beam_noise, from_s: 3, to_s: 4}\n"), 2,
                 "faults[0].std_m", "missing");
}

TEST(FaultLoaderTest, UnknownKeysAreNamed) {
  ExpectOneError(Parse("faults:\n  - {kind: beacon_blackout, from_s: 3, to_s: 4, std_m: 1}\n"),
                 2, "faults[0].std_m",
                 "unknown key for beacon_blackout (expected kind, from_s, to_s)");
  ExpectOneError(Parse("faults: []\nfault: []\n"), 2, "fault", "unknown key (expected faults)");
}

TEST(FaultLoaderTest, WrongTypesAreNamed) {
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, at_s: soon, to: [1, 1]}\n"), 2,
                 "faults[0].at_s", "expected a number, got 'soon'");
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, at_s: 1, to: [1, 1, 1]}\n"), 2,
                 "faults[0].to", "expected a pair [x, y], got a list of 3 elements");
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, at_s: 1, to: [1, x]}\n"), 2,
                 "faults[0].to[1]", "expected a number, got 'x'");
  ExpectOneError(Parse("faults:\n  - {kind: beam_noise, from_s: 1, to_s: 2, std_m: [1]}\n"), 2,
                 "faults[0].std_m", "expected a number, got a list");
  ExpectOneError(Parse("faults:\n  - {kind: beam_noise, from_s: .nan, to_s: 2, std_m: 1}\n"), 2,
                 "faults[0].from_s", "is not a finite number");
  ExpectOneError(Parse("faults:\n  - {kind: [kidnap], at_s: 1, to: [1, 1]}\n"), 2,
                 "faults[0].kind", "got a list");
  ExpectOneError(Parse("faults:\n  - kidnap\n"), 2, "faults[0]", "expected a map");
  ExpectOneError(Parse("faults: {kind: kidnap}\n"), 1, "faults", "expected a list");
  ExpectOneError(Parse("- {kind: kidnap}\n"), 1, "faults", "expected a map with a list 'faults'");
  ExpectOneError(Parse("{}\n"), 1, "faults", "missing");
}

TEST(FaultLoaderTest, NegativeTimesAreRefused) {
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, at_s: -1, to: [1, 1]}\n"), 2,
                 "faults[0].at_s", "-1 must be a finite time >= 0 s");
  ExpectOneError(Parse("faults:\n  - {kind: beacon_blackout, from_s: -2, to_s: 4}\n"), 2,
                 "faults[0].from_s", "-2 must be a finite time >= 0 s");
  const FaultLoadResult both =
      Parse("faults:\n  - {kind: beacon_blackout, from_s: -2, to_s: -1}\n");
  EXPECT_EQ(both.errors.size(), 2u) << Join(both.errors);
}

TEST(FaultLoaderTest, WindowEndingBeforeItStartsIsRefused) {
  ExpectOneError(Parse("faults:\n  - {kind: beacon_blackout, from_s: 60, to_s: 30}\n"), 2,
                 "faults[0].from_s", "60 is after to_s 30");
}

TEST(FaultLoaderTest, BadFractionsAreRefused) {
  for (const char* bad : {"0", "-0.5", "1.5"}) {
    SCOPED_TRACE(bad);
    ExpectOneError(Parse(std::string("faults:\n  - {kind: lidar_dropout, from_s: 1, to_s: 2, "
                                     "fraction: ") + bad + "}\n"),
                   2, "faults[0].fraction", "must be in (0, 1]");
  }
  EXPECT_TRUE(Parse("faults:\n  - {kind: lidar_dropout, from_s: 1, to_s: 2, fraction: 1}\n").ok());
}

TEST(FaultLoaderTest, NonPositiveBeamNoiseIsRefused) {
  for (const char* bad : {"0", "-0.1"}) {
    SCOPED_TRACE(bad);
    ExpectOneError(Parse(std::string("faults:\n  - {kind: beam_noise, from_s: 1, to_s: 2, "
                                     "std_m: ") + bad + "}\n"),
                   2, "faults[0].std_m", "must be finite and > 0 m");
  }
}

TEST(FaultLoaderTest, KidnapTargetMustBeFreeWithTheRobotRadius) {
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, at_s: 1, to: [5.0, 4.0]}\n"), 2,
                 "faults[0].to", "(5, 4) is inside a wall");
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, at_s: 1, to: [12.0, 4.0]}\n"), 2,
                 "faults[0].to", "(12, 4) is outside the world's boundary [(0, 0), (10, 8)]");
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, at_s: 1, to: [3.95, 4.0]}\n"), 2,
                 "faults[0].to",
                 "0.05 m from the nearest wall, closer than the robot radius 0.1 m");
  ExpectOneError(Parse("faults:\n  - {kind: kidnap, at_s: 1, to: [0.05, 4.0]}\n"), 2,
                 "faults[0].to", "closer than the robot radius");
  EXPECT_TRUE(Parse("faults:\n  - {kind: kidnap, at_s: 1, to: [3.85, 4.0]}\n").ok());
}

TEST(FaultLoaderTest, EveryErrorIsReportedWithItsLine) {
  const FaultLoadResult r = Parse(
      "faults:\n"
      "  - {kind: kidnap, at_s: -1, to: [5, 4]}\n"
      "  - {kind: beacon_blackout, from_s: 1, to_s: 2}\n"
      "  - {kind: nope}\n"
      "  - kind: lidar_dropout\n"
      "    from_s: 1\n"
      "    to_s: 2\n"
      "    fraction: 3\n");
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 4u) << Join(r.errors);
  EXPECT_EQ(r.errors[0].rfind("f.yaml:2: faults[0].at_s: ", 0), 0u) << r.errors[0];
  EXPECT_EQ(r.errors[1].rfind("f.yaml:2: faults[0].to: ", 0), 0u) << r.errors[1];
  EXPECT_EQ(r.errors[2].rfind("f.yaml:4: faults[2].kind: ", 0), 0u) << r.errors[2];
  EXPECT_EQ(r.errors[3].rfind("f.yaml:8: faults[3].fraction: ", 0), 0u) << r.errors[3];
}

TEST(FaultLoaderTest, SyntaxErrorIsReported) {
  const FaultLoadResult r = Parse("faults: [ {kind: kidnap\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].find("YAML syntax error"), std::string::npos) << r.errors[0];
}

TEST(FaultLoaderTest, LoadFaultFileThrowsEveryMessage) {
  const fs::path path = fs::temp_directory_path() / "fault_loader_test_bad.yaml";
  {
    std::ofstream out(path);
    out << "faults:\n  - {kind: teleport}\n"
           "  - {kind: beam_noise, from_s: 1, to_s: 2, std_m: 0}\n";
  }
  try {
    LoadFaultFile(path.string(), Room(), 0.1);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("invalid fault file " + path.string() + ":", 0), 0u) << what;
    EXPECT_NE(what.find(path.string() + ":2: faults[0].kind: unknown kind 'teleport'"),
              std::string::npos) << what;
    EXPECT_NE(what.find(path.string() + ":3: faults[1].std_m: 0 must be finite and > 0"),
              std::string::npos) << what;
  }
  fs::remove(path);
  EXPECT_THROW(LoadFaultFile("/nonexistent/faults.yaml", Room(), 0.1), std::invalid_argument);
}

// config/faults/<name>_<world>.yaml is a schedule for config/worlds/<world>.yaml.
TEST(FaultLoaderTest, EveryShippedFaultFileLoadsAgainstItsWorld) {
  const fs::path dir = fs::path(EE_SOURCE_DIR) / "config" / "faults";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    const std::string stem = entry.path().stem().string();
    const std::string world_name = stem.substr(stem.rfind('_') + 1);
    const auto w = world::LoadWorldFile(
        (fs::path(EE_SOURCE_DIR) / "config" / "worlds" / (world_name + ".yaml")).string());
    ASSERT_TRUE(w.ok()) << "no world '" << world_name << "' for this fault file";
    const FaultSchedule s = LoadFaultFile(entry.path().string(), *w.world, 0.1);
    EXPECT_FALSE(s.empty());
  }
  EXPECT_GE(count, 2);
}

TEST(FaultLoaderTest, ShippedSamplesAreTheDocumentedOnes) {
  const std::string dir = std::string(EE_SOURCE_DIR) + "/config/";
  const auto w = world::LoadWorldFile(dir + "worlds/default.yaml");
  ASSERT_TRUE(w.ok());
  const FaultSchedule kidnap = LoadFaultFile(dir + "faults/kidnap_default.yaml", *w.world, 0.1);
  ASSERT_EQ(kidnap.faults().size(), 1u);
  EXPECT_EQ(kidnap.faults()[0].kind, FaultKind::kKidnap);
  EXPECT_EQ(kidnap.faults()[0].from_s, 60.0);
  const FaultSchedule blackout =
      LoadFaultFile(dir + "faults/blackout_default.yaml", *w.world, 0.1);
  ASSERT_EQ(blackout.faults().size(), 1u);
  EXPECT_EQ(blackout.faults()[0].kind, FaultKind::kBeaconBlackout);
  EXPECT_EQ(blackout.faults()[0].from_s, 30.0);
  EXPECT_EQ(blackout.faults()[0].to_s, 60.0);
}

}  // namespace
}  // namespace entropy_explorer::sim
