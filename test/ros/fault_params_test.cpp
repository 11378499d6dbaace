// The fault schedule as the simulator and metrics nodelets load it (~faults_file).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "entropy_explorer/ros/metrics_params.h"
#include "entropy_explorer/ros/params.h"
#include "entropy_explorer/ros/simulator_params.h"

namespace entropy_explorer::ros_params {
namespace {

namespace fs = std::filesystem;

const std::string kConfig = std::string(EE_SOURCE_DIR) + "/config/";

world::World DefaultWorld() { return LoadWorldOrThrow(kConfig + "worlds/default.yaml"); }

TEST(FaultParamsTest, NoFaultsFileMeansNoFaults) {
  EXPECT_TRUE(SimulatorNodeConfig{}.faults_file.empty());
  EXPECT_TRUE(MetricsNodeConfig{}.faults_file.empty());
  EXPECT_TRUE(LoadFaultsOrThrow("", DefaultWorld(), 0.1).empty());
}

TEST(FaultParamsTest, ShippedKidnapLoadsAndBecomesAResultsWindow) {
  const sim::FaultSchedule s =
      LoadFaultsOrThrow(kConfig + "faults/kidnap_default.yaml", DefaultWorld(), 0.1);
  const std::vector<metrics::FaultWindow> w = ToFaultWindows(s);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].kind, "kidnap");
  EXPECT_EQ(w[0].start_s, 60.0);
  EXPECT_EQ(w[0].end_s, 60.0);
  const std::vector<metrics::FaultWindow> b = ToFaultWindows(
      LoadFaultsOrThrow(kConfig + "faults/blackout_default.yaml", DefaultWorld(), 0.1));
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].kind, "beacon_blackout");
  EXPECT_EQ(b[0].start_s, 30.0);
  EXPECT_EQ(b[0].end_s, 60.0);
}

TEST(FaultParamsTest, BadFileIsAConfigErrorNamingTheEntryAndTheKey) {
  const fs::path path = fs::temp_directory_path() / "fault_params_test_bad.yaml";
  {
    std::ofstream out(path);
    // (2.5, 2.0) is inside the default world's furniture at [2, 3] x [1.5, 2.5].
    out << "faults:\n"
           "  - {kind: kidnap, at_s: 60.0, to: [2.5, 2.0]}\n"
           "  - {kind: beacon_blackout, from_s: -1.0, to_s: 60.0}\n";
  }
  try {
    LoadFaultsOrThrow(path.string(), DefaultWorld(), 0.1);
    ADD_FAILURE() << "no exception";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(":2: faults[0].to: (2.5, 2) is inside a wall"), std::string::npos) << what;
    EXPECT_NE(what.find(":3: faults[1].from_s: -1 must be"), std::string::npos) << what;
  }
  fs::remove(path);
  EXPECT_THROW(LoadFaultsOrThrow("/nonexistent/faults.yaml", DefaultWorld(), 0.1), ConfigError);
}

}  // namespace
}  // namespace entropy_explorer::ros_params
