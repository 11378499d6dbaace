// MapBuilder: bounded and grow-to-fit grids, the OctoMap mirror in step either way, saving and
// its failures; MappingNodeConfig validation and the shipped config/mapping.yaml defaults.
#include "entropy_explorer/ros/map_builder.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "entropy_explorer/ros/mapping_params.h"

namespace entropy_explorer {
namespace {

std::string TempDir() {
  char pattern[] = "/tmp/map_builder_test_XXXXXX";
  const char* dir = mkdtemp(pattern);
  return dir ? dir : "/tmp";
}

/// A full circle of `n` beams from `origin`, each returning at `range`.
struct Ring {
  std::vector<float> ranges;
  mapping::ScanView view;
  Ring(const Vec2& origin, int n, float range, float range_max = 5.0f) : ranges(n, range) {
    view.origin = origin;
    view.angle_min_rad = -M_PI;
    view.angle_increment_rad = 2 * M_PI / n;
    view.ranges = ranges.data();
    view.count = n;
    view.range_min_m = 0.1;
    view.range_max_m = range_max;
  }
};

TEST(MapBuilder, GrowsToFitFarFromTheOriginAndKeepsOldCells) {
  ros_mapping::MapBuilderConfig config;
  ros_mapping::MapBuilder builder(config);
  EXPECT_FALSE(builder.HasGrid());
  EXPECT_EQ(builder.NormalizedEntropy(), 1.0);
  // Origins and ranges keep every endpoint off cell boundaries (cells are 0.1 m on 0.1 m).
  Ring first(Vec2(500.03, -299.97), 360, 3.02f);
  ASSERT_EQ(builder.Integrate(first.view), ros_mapping::IntegrateResult::kIntegrated);
  ASSERT_TRUE(builder.HasGrid());
  const GridInfo info1 = builder.grid()->info();
  // Only the data's box plus margin: 3 m radius + 1 m margin -> about 8 m across.
  EXPECT_LE(info1.width, 82);
  EXPECT_LE(info1.height, 82);
  const Cell hit1 = info1.WorldToCell(Vec2(503.05, -299.97));
  const float l_hit = builder.grid()->LogOdds(hit1);
  EXPECT_GT(l_hit, 0.0f);

  Ring second(Vec2(520.03, -299.97), 360, 3.02f);
  mapping::ScanIntegrationStats stats;
  ASSERT_EQ(builder.Integrate(second.view, &stats), ros_mapping::IntegrateResult::kIntegrated);
  EXPECT_EQ(stats.rays_clipped, 0);
  EXPECT_EQ(stats.rays_hit, 360);
  EXPECT_EQ(builder.num_growths(), 1);
  const GridInfo& info2 = builder.grid()->info();
  EXPECT_TRUE(info2.Contains(info2.WorldToCell(Vec2(524.0, -299.97))));
  EXPECT_EQ(builder.grid()->LogOdds(info2.WorldToCell(Vec2(503.05, -299.97))), l_hit);
  std::string mismatch;
  EXPECT_TRUE(builder.mirror()->AgreesWith(*builder.grid(), &mismatch)) << mismatch;
  EXPECT_LT(builder.NormalizedEntropy(), 1.0);
}

TEST(MapBuilder, BadScansNeitherCreateNorGrowTheGrid) {
  ros_mapping::MapBuilder builder(ros_mapping::MapBuilderConfig{});
  Ring bad(Vec2(std::nan(""), 0.0), 10, 1.0f);
  EXPECT_EQ(builder.Integrate(bad.view), ros_mapping::IntegrateResult::kInvalidScan);
  Ring inverted(Vec2(0, 0), 10, 1.0f);
  inverted.view.range_min_m = 6.0;
  EXPECT_EQ(builder.Integrate(inverted.view), ros_mapping::IntegrateResult::kInvalidScan);
  EXPECT_FALSE(builder.HasGrid());
  // A range_max that would need more cells than the grid allows.
  Ring huge(Vec2(0, 0), 10, std::numeric_limits<float>::infinity(), 1e5f);
  EXPECT_EQ(builder.Integrate(huge.view), ros_mapping::IntegrateResult::kGridLimit);
  EXPECT_FALSE(builder.HasGrid());
}

TEST(MapBuilder, BoundedGridRejectsALaserOutsideIt) {
  ros_mapping::MapBuilderConfig config;
  config.bounds = mapping::OccupancyGrid::GridForBounds(Vec2(0, 0), Vec2(10, 10), 1.0);
  ros_mapping::MapBuilder builder(config);
  ASSERT_TRUE(builder.HasGrid());
  Ring outside(Vec2(20, 5), 36, 2.0f);
  EXPECT_EQ(builder.Integrate(outside.view), ros_mapping::IntegrateResult::kOriginOutsideGrid);
  EXPECT_STREQ(ros_mapping::ToString(ros_mapping::IntegrateResult::kOriginOutsideGrid),
               "laser origin outside the map's bounds");
  // A long ray is clipped at the bound, the grid never grows.
  Ring inside(Vec2(5, 5), 36, 8.0f, 10.0f);
  EXPECT_EQ(builder.Integrate(inside.view), ros_mapping::IntegrateResult::kIntegrated);
  EXPECT_EQ(builder.grid()->info(), config.bounds);
  EXPECT_TRUE(builder.mirror()->AgreesWith(*builder.grid()));
}

TEST(MapBuilder, InvalidConfigThrowsWithEveryProblem) {
  ros_mapping::MapBuilderConfig config;
  config.resolution_m = 0.0;
  config.margin_m = -1.0;
  config.grid.l_occ = -1.0;
  try {
    ros_mapping::MapBuilder builder(config);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("resolution_m"), std::string::npos) << what;
    EXPECT_NE(what.find("margin_m"), std::string::npos) << what;
    EXPECT_NE(what.find("l_occ"), std::string::npos) << what;
  }
}

TEST(MapBuilder, SavesPgmYamlAndBtWhenTheMirrorIsBuiltLazily) {
  ros_mapping::MapBuilderConfig config;
  config.mirror_every_scan = false;
  ros_mapping::MapBuilder builder(config);
  std::string error;
  EXPECT_FALSE(builder.Save("/tmp/x", nullptr, &error));
  EXPECT_EQ(error, "no scan has been integrated yet: there is no map to save");
  Ring ring(Vec2(1.03, 2.03), 720, 2.0f);
  ASSERT_EQ(builder.Integrate(ring.view), ros_mapping::IntegrateResult::kIntegrated);
  ASSERT_EQ(builder.Integrate(ring.view), ros_mapping::IntegrateResult::kIntegrated);
  EXPECT_TRUE(builder.mirror()->AgreesWith(*builder.grid()));

  const std::string dir = TempDir();
  std::vector<std::string> files;
  ASSERT_TRUE(builder.Save(dir + "/ring", &files, &error)) << error;
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0], dir + "/ring.pgm");
  EXPECT_EQ(files[2], dir + "/ring.bt");
  const cv::Mat pgm = cv::imread(files[0], cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(pgm.empty());
  EXPECT_EQ(pgm.cols, builder.grid()->info().width);
  EXPECT_EQ(pgm.rows, builder.grid()->info().height);
  // Image row 0 is the top (largest y). The centre cell is free, the ring occupied (each scan
  // hits it at least once, +0.85, and its neighbours' rays cross it at most once, -0.4, so
  // L >= 0.9 > logit(0.65) = 0.62), the corners unknown.
  const GridInfo& info = builder.grid()->info();
  const auto pixel = [&](const Vec2& p) {
    const Cell c = info.WorldToCell(p);
    return pgm.at<uint8_t>(info.height - 1 - c.y(), c.x());
  };
  EXPECT_EQ(pixel(Vec2(1.03, 2.03)), 254);
  EXPECT_EQ(pixel(Vec2(1.03, 4.03)), 0);
  EXPECT_EQ(pixel(info.CellCenter(Cell(0, 0))), 205);
  std::ifstream bt(files[2], std::ios::binary);
  std::string first_line;
  std::getline(bt, first_line);
  EXPECT_EQ(first_line, "# Octomap OcTree binary file");
  const YAML::Node yaml = YAML::LoadFile(files[1]);
  EXPECT_EQ(yaml["image"].as<std::string>(), "ring.pgm");
  EXPECT_DOUBLE_EQ(yaml["occupied_thresh"].as<double>(), 0.65);
  EXPECT_DOUBLE_EQ(yaml["free_thresh"].as<double>(), 0.196);
}

TEST(MapBuilder, SaveNamesAMissingDirectoryAndAnEmptyPrefix) {
  ros_mapping::MapBuilder builder(ros_mapping::MapBuilderConfig{});
  Ring ring(Vec2(0, 0), 36, 1.0f);
  ASSERT_EQ(builder.Integrate(ring.view), ros_mapping::IntegrateResult::kIntegrated);
  std::string error;
  EXPECT_FALSE(builder.Save("/nonexistent_dir_for_test/map", nullptr, &error));
  EXPECT_EQ(error,
            "directory '/nonexistent_dir_for_test' of prefix '/nonexistent_dir_for_test/map' "
            "does not exist");
  EXPECT_FALSE(builder.Save("", nullptr, &error));
  EXPECT_EQ(error, "no file prefix given");
  // A directory where no file can be created (not even by root): the file is named.
  EXPECT_FALSE(builder.Save("/proc/map", nullptr, &error));
  EXPECT_NE(error.find("/proc/map.pgm"), std::string::npos) << error;
}

TEST(MappingNodeConfig, DefaultsAreValidAndEveryBadFieldIsNamed) {
  ros_params::MappingNodeConfig c;
  EXPECT_TRUE(c.Validate().empty());
  c.resolution_m = -0.1;
  c.margin_m = std::nan("");
  c.publish_every_n_steps = 0;
  c.markers_every_n_steps = -1;
  c.world_file = "w.yaml";
  c.has_bounds = true;
  c.bounds_min = Vec2(5, 5);
  c.bounds_max = Vec2(0, 10);
  c.fixed_frame = "";
  c.save_on_shutdown = true;
  c.marker_colour[3] = 2.0;
  c.grid.l_free = 0.5;
  c.scan_queue_size = 0;
  const ValidationErrors e = c.Validate();
  std::string all;
  for (const std::string& m : e) all += m + "\n";
  for (const char* field :
       {"resolution_m", "margin_m", "publish_every_n_steps", "markers_every_n_steps", "not both",
        "bounds_max", "fixed_frame", "save_prefix", "marker_colour", "l_free", "scan_queue_size"}) {
    EXPECT_NE(all.find(field), std::string::npos) << field << " not in:\n" << all;
  }
}

TEST(MappingNodeConfig, ShippedYamlStatesTheDefaults) {
  // config/mapping.yaml documents the defaults; it must not drift from the struct.
  const YAML::Node y = YAML::LoadFile(std::string(EE_SOURCE_DIR) + "/config/mapping.yaml");
  const ros_params::MappingNodeConfig d;
  EXPECT_EQ(y["resolution_m"].as<double>(), d.resolution_m);
  EXPECT_EQ(y["margin_m"].as<double>(), d.margin_m);
  EXPECT_EQ(y["grow_slack_m"].as<double>(), d.grow_slack_m);
  EXPECT_EQ(y["max_range_m"].as<double>(), d.max_range_m);
  EXPECT_EQ(y["l_free"].as<double>(), d.grid.l_free);
  EXPECT_EQ(y["l_occ"].as<double>(), d.grid.l_occ);
  EXPECT_EQ(y["l_min"].as<double>(), d.grid.l_min);
  EXPECT_EQ(y["l_max"].as<double>(), d.grid.l_max);
  EXPECT_EQ(y["fixed_frame"].as<std::string>(), d.fixed_frame);
  EXPECT_EQ(y["base_frame"].as<std::string>(), d.base_frame);
  EXPECT_EQ(y["laser_mount_frame"].as<std::string>(), d.laser_mount_frame);
  EXPECT_EQ(y["publish_every_n_steps"].as<int>(), d.publish_every_n_steps);
  EXPECT_EQ(y["markers_every_n_steps"].as<int>(), d.markers_every_n_steps);
  EXPECT_EQ(y["markers_height_colour"].as<bool>(), d.markers_height_colour);
  EXPECT_EQ(y["marker_occupied_thresh"].as<double>(), d.marker_occupied_thresh);
  EXPECT_EQ(y["save_on_shutdown"].as<bool>(), d.save_on_shutdown);
  EXPECT_EQ(y["scan_queue_size"].as<int>(), d.scan_queue_size);
  const auto colour = y["marker_colour"].as<std::vector<double>>();
  ASSERT_EQ(colour.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(colour[i], d.marker_colour[i]);
}

}  // namespace
}  // namespace entropy_explorer
