// The core must stay ROS-free (STYLE.md): no ros/, *_msgs/, tf2_ros/, nodelet/, pluginlib/ or
// rosbag/ include anywhere under include/entropy_explorer/core or src/core. OctoMap's include
// path is /usr/include, where Debian also keeps ROS headers, so the compiler cannot catch this.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<std::string> FindRosIncludes(const fs::path& dir) {
  static const std::regex kRosInclude(
      R"(^\s*#\s*include\s*[<"](ros/|nodelet/|tf2_ros/|pluginlib/|rosbag/|message_filters/|[a-z_]+_msgs/))");
  std::vector<std::string> hits;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path());
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      if (std::regex_search(line, kRosInclude)) {
        hits.push_back(entry.path().string() + ":" + std::to_string(line_no) + ": " + line);
      }
    }
  }
  return hits;
}

TEST(RosFreeCore, NoRosHeadersInCore) {
  const fs::path root(EE_SOURCE_DIR);
  for (const char* sub : {"include/entropy_explorer/core", "src/core"}) {
    ASSERT_TRUE(fs::is_directory(root / sub)) << sub;
    const auto hits = FindRosIncludes(root / sub);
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

}  // namespace
