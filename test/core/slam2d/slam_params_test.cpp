// slam_from_bag's parameter file: the shipped file lists every key at its default, overrides
// apply, and every bad file is named by path and key.
#include "entropy_explorer/core/slam2d/slam_params.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace entropy_explorer::slam2d {
namespace {

const std::string kShipped = std::string(EE_SOURCE_DIR) + "/config/slam_from_bag.yaml";

std::string WriteFile(const std::string& name, const std::string& text) {
  char pattern[] = "/tmp/slam_params_test_XXXXXX";
  const char* dir = mkdtemp(pattern);
  const std::string path = std::string(dir ? dir : "/tmp") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

/// The file's scalar keys, dotted ("slam2d.field.sigma_hit_m").
void FlattenKeys(const YAML::Node& node, const std::string& prefix,
                 std::map<std::string, std::string>* out) {
  for (const auto& entry : node) {
    const std::string key = prefix + entry.first.as<std::string>();
    if (entry.second.IsMap()) {
      FlattenKeys(entry.second, key + ".", out);
    } else {
      (*out)[key] = entry.second.as<std::string>();
    }
  }
}

std::string JoinErrors(const ValidationErrors& errors) {
  std::string all;
  for (const std::string& e : errors) all += e + "\n";
  return all;
}

TEST(SlamParams, ShippedFileListsEveryKeyAtItsDefault) {
  const Slam2dConfig defaults;
  std::map<std::string, std::string> in_file;
  FlattenKeys(YAML::LoadFile(kShipped), "", &in_file);
  const std::map<std::string, std::string> keys = Slam2dParamValues(defaults);
  for (const auto& [key, value] : keys) {
    ASSERT_TRUE(in_file.count(key)) << key << " is missing from " << kShipped;
    // true/false compare as YAML booleans, everything else as numbers.
    bool file_bool = false, code_bool = false;
    if (YAML::convert<bool>::decode(YAML::Load(value), code_bool)) {
      ASSERT_TRUE(YAML::convert<bool>::decode(YAML::Load(in_file[key]), file_bool)) << key;
      EXPECT_EQ(file_bool, code_bool) << key;
    } else {
      EXPECT_DOUBLE_EQ(YAML::Load(in_file[key]).as<double>(), YAML::Load(value).as<double>())
          << key << ": the file says " << in_file[key] << ", the code's default is " << value;
    }
  }
  EXPECT_EQ(in_file.size(), keys.size());
  Slam2dConfig loaded;
  EXPECT_TRUE(LoadSlam2dParams(kShipped, &loaded).empty());
  EXPECT_EQ(Slam2dParamValues(loaded), keys);
}

TEST(SlamParams, OverridesOnlyWhatTheFileSays) {
  const std::string path = WriteFile("p.yaml",
                                     "slam2d:\n  max_range_m: 12.5\n  match_every_scan: false\n"
                                     "  field: {sigma_hit_m: 0.07}\n  refine: {max_iterations: 5}\n");
  Slam2dConfig config;
  ASSERT_TRUE(LoadSlam2dParams(path, &config).empty());
  EXPECT_EQ(config.max_range_m, 12.5);
  EXPECT_FALSE(config.match_every_scan);
  EXPECT_EQ(config.field.sigma_hit_m, 0.07);
  EXPECT_EQ(config.refine.max_iterations, 5);
  const Slam2dConfig defaults;
  EXPECT_EQ(config.resolution_m, defaults.resolution_m);
  EXPECT_EQ(config.loop_window.linear_m, defaults.loop_window.linear_m);
}

TEST(SlamParams, BadFilesNamePathAndKeyAndLeaveTheConfig) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const Case cases[] = {
      {"slam2d:\n  max_rnage_m: 10\n", "slam2d.max_rnage_m: unknown key"},
      {"slam2d:\n  field: {sigma: 0.1}\n", "slam2d.field.sigma: unknown key"},
      {"slam2d:\n  max_range_m: far\n", "slam2d.max_range_m: expected a number, got 'far'"},
      {"slam2d:\n  nodes_per_submap: 3.5\n", "slam2d.nodes_per_submap: expected an integer"},
      {"slam2d:\n  match_every_scan: maybe\n", "slam2d.match_every_scan: expected true or false"},
      {"slam2d:\n  max_range_m: [1, 2]\n", "slam2d.max_range_m: expected a scalar, got a list"},
      {"slam2d:\n  resolution_m: -1\n", "resolution_m must be > 0"},
      {"other: 1\nslam2d: {}\n", "other: unknown key"},
      {"max_range_m: 10\n", "expected a map under the key 'slam2d'"},
      {"slam2d: [\n", "not YAML"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteFile("bad.yaml", c.text);
    Slam2dConfig config;
    const ValidationErrors errors = LoadSlam2dParams(path, &config);
    ASSERT_FALSE(errors.empty()) << c.text;
    EXPECT_NE(JoinErrors(errors).find(path + ": "), std::string::npos) << JoinErrors(errors);
    EXPECT_NE(JoinErrors(errors).find(c.expected), std::string::npos)
        << "wanted '" << c.expected << "' in: " << JoinErrors(errors);
    EXPECT_EQ(Slam2dParamValues(config), Slam2dParamValues(Slam2dConfig{})) << c.text;
  }
  Slam2dConfig config;
  const ValidationErrors missing = LoadSlam2dParams("/no/such/params.yaml", &config);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0], "/no/such/params.yaml: cannot be read");
}

}  // namespace
}  // namespace entropy_explorer::slam2d
