// The core must stay ROS-free (STYLE.md): no ros/, *_msgs/, *_srvs/, tf2_ros/, nodelet/,
// pluginlib/ or rosbag/ include, nor a header generated from this package's msg/ or srv/,
// anywhere under include/entropy_explorer/core, src/core or test/support (the oracles linked
// with the core into its tests and benchmarks). OctoMap's include path is /usr/include, where
// Debian also keeps ROS headers, so the compiler cannot catch this.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

// "entropy_explorer/Foo.h" for every msg/Foo.msg and srv/Foo.srv of the package under `root`,
// and FooRequest.h, FooResponse.h for a service: the headers catkin generates from them.
std::vector<std::string> GeneratedHeaders(const fs::path& root) {
  std::vector<std::string> headers;
  for (const auto& [sub, ext] : {std::pair<const char*, const char*>{"msg", ".msg"},
                                 std::pair<const char*, const char*>{"srv", ".srv"}}) {
    if (!fs::is_directory(root / sub)) continue;
    for (const auto& entry : fs::directory_iterator(root / sub)) {
      if (entry.path().extension() != ext) continue;
      const std::string name = "entropy_explorer/" + entry.path().stem().string();
      headers.push_back(name + ".h");
      if (std::string(ext) == ".srv") {
        headers.push_back(name + "Request.h");
        headers.push_back(name + "Response.h");
      }
    }
  }
  return headers;
}

std::vector<std::string> FindRosIncludes(const fs::path& dir,
                                         const std::vector<std::string>& generated = {}) {
  static const std::regex kRosInclude(
      R"(^\s*#\s*include\s*[<"](ros/|nodelet/|tf2_ros/|pluginlib/|rosbag/|message_filters/|[a-z0-9_]+_(msgs|srvs)/))");
  static const std::regex kInclude(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<std::string> hits;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path());
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      std::smatch include;
      const bool own_generated =
          std::regex_search(line, include, kInclude) &&
          std::find(generated.begin(), generated.end(), include[1].str()) != generated.end();
      if (own_generated || std::regex_search(line, kRosInclude)) {
        hits.push_back(entry.path().string() + ":" + std::to_string(line_no) + ": " + line);
      }
    }
  }
  return hits;
}

TEST(RosFreeCore, NoRosHeadersInCore) {
  const fs::path root(EE_SOURCE_DIR);
  for (const char* sub : {"include/entropy_explorer/core", "src/core", "test/support"}) {
    ASSERT_TRUE(fs::is_directory(root / sub)) << sub;
    const auto hits = FindRosIncludes(root / sub, GeneratedHeaders(root));
    EXPECT_TRUE(hits.empty()) << "ROS include in the core: " << (hits.empty() ? "" : hits.front());
  }
}

TEST(RosFreeCore, DetectorFindsARosInclude) {
  const fs::path dir = fs::temp_directory_path() / "ee_ros_free_probe";
  fs::create_directories(dir);
  std::ofstream(dir / "probe.h") << "#include <sensor_msgs/LaserScan.h>\n";
  EXPECT_EQ(FindRosIncludes(dir).size(), 1u);
  fs::remove_all(dir);
}

TEST(RosFreeCore, DetectorFindsServiceIncludes) {
  const fs::path dir = fs::temp_directory_path() / "ee_ros_free_srvs_probe";
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "probe.cpp") << "#include <std_srvs/Trigger.h>\n"
                                   << "  #  include \"nav2_srvs/Plan.h\"\n"
                                   << "#include \"entropy_explorer/core/planning/reachability.h\"\n"
                                   << "#include <vector>\n";
  std::ofstream(dir / "sub" / "probe.h") << "#include \"std_srvs/Empty.h\"\n";
  EXPECT_EQ(FindRosIncludes(dir).size(), 3u);
  fs::remove_all(dir);
}

TEST(RosFreeCore, DetectorFindsThisPackagesGeneratedHeaders) {
  const std::vector<std::string> generated = GeneratedHeaders(fs::path(EE_SOURCE_DIR));
  for (const char* header : {"entropy_explorer/SaveMap.h", "entropy_explorer/SaveMapRequest.h",
                             "entropy_explorer/SaveMapResponse.h", "entropy_explorer/Metrics.h"}) {
    EXPECT_NE(std::find(generated.begin(), generated.end(), header), generated.end()) << header;
  }
  const fs::path dir = fs::temp_directory_path() / "ee_ros_free_generated_probe";
  fs::create_directories(dir);
  std::ofstream(dir / "probe.h") << "#include \"entropy_explorer/SaveMapRequest.h\"\n"
                                 << "#include <entropy_explorer/Metrics.h>\n"
                                 << "#include \"entropy_explorer/core/metrics/coverage.h\"\n";
  EXPECT_EQ(FindRosIncludes(dir, generated).size(), 2u);
  EXPECT_EQ(FindRosIncludes(dir).size(), 0u);
  fs::remove_all(dir);
}

}  // namespace
