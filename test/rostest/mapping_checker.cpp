// Checks the mapping nodelet on a lockstep drive of the default route with ground-truth poses:
// one mapping/step per step, bad scans counted, the map against the world's true raster, and
// the saved PGM + YAML + .bt read back.
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <octomap/OcTree.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

#include "entropy_explorer/MapStep.h"
#include "entropy_explorer/SaveMap.h"
#include "entropy_explorer/SimulatorStatus.h"
#include "entropy_explorer/core/world/world_loader.h"
#include "entropy_explorer/core/world/world_raster.h"

namespace {

using entropy_explorer::GridInfo;
using entropy_explorer::Vec2;

struct Agreement {
  long observed = 0, agree = 0, true_occupied = 0, found_occupied = 0, true_free = 0,
       found_free = 0;
  double Rate() const { return observed ? static_cast<double>(agree) / observed : 0.0; }
  void Add(bool map_occupied, bool truth_occupied) {
    ++observed;
    agree += map_occupied == truth_occupied;
    if (truth_occupied) {
      ++true_occupied;
      found_occupied += map_occupied;
    } else {
      ++true_free;
      found_free += !map_occupied;
    }
  }
  std::string Text() const {
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "agreement %.4f over %ld observed cells; walls found %ld / %ld, free found "
                  "%ld / %ld",
                  Rate(), observed, found_occupied, true_occupied, found_free, true_free);
    return buf;
  }
};

TEST(Mapping, GroundTruthDriveMatchesTheTrueRasterAndSaves) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string world_file;
  ASSERT_TRUE(pnh.getParam("world_file", world_file));
  int min_steps = 500;
  pnh.getParam("min_steps", min_steps);

  std::set<uint64_t> step_stamps, map_stamps, status_stamps, map_published_stamps;
  int step_messages = 0;
  entropy_explorer::MapStep::ConstPtr first_step, last_step;
  nav_msgs::OccupancyGrid::ConstPtr last_map, last_entropy;
  visualization_msgs::MarkerArray::ConstPtr last_markers;
  entropy_explorer::SimulatorStatus::ConstPtr last_status;
  ros::WallTime last_status_wall = ros::WallTime::now();
  double max_lag_s = 0.0, lag_over_2s_at = -1.0;

  auto step_sub = nh.subscribe<entropy_explorer::MapStep>(
      "mapping/step", 10000, [&](const entropy_explorer::MapStep::ConstPtr& m) {
        ++step_messages;
        step_stamps.insert(m->header.stamp.toNSec());
        if (m->map_published) map_published_stamps.insert(m->header.stamp.toNSec());
        if (!first_step) first_step = m;
        last_step = m;
        if (last_status) {
          const double lag = (last_status->header.stamp - m->header.stamp).toSec();
          max_lag_s = std::max(max_lag_s, lag);
          if (lag > 2.0 && lag_over_2s_at < 0) lag_over_2s_at = m->header.stamp.toSec();
        }
      });
  auto map_sub = nh.subscribe<nav_msgs::OccupancyGrid>(
      "map", 1000, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
        map_stamps.insert(m->header.stamp.toNSec());
        last_map = m;
      });
  auto entropy_sub = nh.subscribe<nav_msgs::OccupancyGrid>(
      "map_entropy", 1000, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) { last_entropy = m; });
  auto markers_sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "octomap/occupied_cells", 100,
      [&](const visualization_msgs::MarkerArray::ConstPtr& m) { last_markers = m; });
  ros::Publisher scan_pub = nh.advertise<sensor_msgs::LaserScan>("scan", 10);

  // The simulator starts once someone listens to simulator/status (min_status_subscribers 1):
  // subscribe only when the mapping nodelet is up, so it sees every step from step 0.
  const ros::WallTime give_up_init = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && step_sub.getNumPublishers() == 0 && ros::WallTime::now() < give_up_init) {
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GT(step_sub.getNumPublishers(), 0u) << "mapping/step never advertised";
  ASSERT_TRUE(ros::service::waitForService("/mapping/save_map", ros::Duration(30.0)));

  bool injected = false;
  auto status_sub = nh.subscribe<entropy_explorer::SimulatorStatus>(
      "simulator/status", 10000, [&](const entropy_explorer::SimulatorStatus::ConstPtr& m) {
        status_stamps.insert(m->header.stamp.toNSec());
        last_status = m;
        last_status_wall = ros::WallTime::now();
      });

  // Run until the simulator stops at max_sim_time (no status for 3 wall seconds).
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(200.0);
  while (ros::ok() && ros::WallTime::now() < give_up) {
    ros::spinOnce();
    if (!injected && last_step && last_step->header.stamp.toSec() > 12.0) {
      // Three scans the mapping must skip and count: no frame, a stale stamp (older than
      // the last step, here also with NaN angles), and a stamp older than tf's 10 s cache.
      sensor_msgs::LaserScan bad;
      bad.header.stamp = ros::Time(6.0);
      bad.angle_min = -M_PI;
      bad.angle_increment = 0.1f;
      bad.range_min = 0.1f;
      bad.range_max = 5.0f;
      bad.ranges.assign(10, 1.0f);
      scan_pub.publish(bad);
      bad.header.frame_id = "base_link";
      bad.angle_min = std::numeric_limits<float>::quiet_NaN();
      scan_pub.publish(bad);
      bad.angle_min = -M_PI;
      bad.header.stamp = ros::Time(0.5);
      scan_pub.publish(bad);
      injected = true;
    }
    if (last_status && static_cast<int>(last_status->step) >= min_steps &&
        ros::WallTime::now() - last_status_wall > ros::WallDuration(3.0)) {
      break;
    }
    ros::WallDuration(0.002).sleep();
  }
  std::printf(
      "[mapping_checker] mapping/step lag behind simulator/status: max %.1f s sim, first "
      "over 2 s at t = %.1f\n",
      max_lag_s, lag_over_2s_at);
  ASSERT_TRUE(last_status) << "no simulator/status";
  ASSERT_GE(static_cast<int>(last_status->step), min_steps) << "the drive did not finish";
  ASSERT_TRUE(injected);
  EXPECT_EQ(last_status->watchdog_advances, 0u);

  // One mapping/step per simulator step, every step, nothing else.
  std::vector<uint64_t> missing, extra;
  std::set_difference(status_stamps.begin(), status_stamps.end(), step_stamps.begin(),
                      step_stamps.end(), std::back_inserter(missing));
  std::set_difference(step_stamps.begin(), step_stamps.end(), status_stamps.begin(),
                      status_stamps.end(), std::back_inserter(extra));
  EXPECT_TRUE(missing.empty()) << missing.size() << " steps without mapping/step, first at t = "
                               << (missing.empty() ? 0.0 : missing[0] * 1e-9);
  EXPECT_TRUE(extra.empty()) << extra.size() << " mapping/step stamps that are no step, first "
                             << (extra.empty() ? 0.0 : extra[0] * 1e-9);
  EXPECT_EQ(step_messages, static_cast<int>(status_stamps.size() + last_status->watchdog_resends));
  ASSERT_TRUE(last_step && first_step);
  EXPECT_EQ(last_step->scans_integrated, status_stamps.size());
  EXPECT_EQ(last_step->scans_skipped, 3u) << "the three injected scans";
  EXPECT_LT(last_step->normalized_entropy, first_step->normalized_entropy);
  EXPECT_GT(last_step->normalized_entropy, 0.0);
  // The full map goes out on steps 0, 10, 20, ...
  EXPECT_EQ(map_published_stamps.size(), (status_stamps.size() + 9) / 10);
  EXPECT_TRUE(first_step->map_published);
  ASSERT_FALSE(map_stamps.empty());
  EXPECT_TRUE(std::includes(map_published_stamps.begin(), map_published_stamps.end(),
                            map_stamps.begin(), map_stamps.end()))
      << "a map with a stamp whose mapping/step does not say map_published";
  EXPECT_EQ(*map_stamps.rbegin(), *map_published_stamps.rbegin()) << "the latest map arrives";

  // The map is the world's grid, and where it has looked it agrees with the true raster.
  ASSERT_TRUE(last_map && last_entropy);
  const entropy_explorer::world::WorldLoadResult loaded =
      entropy_explorer::world::LoadWorldFile(world_file);
  ASSERT_TRUE(loaded.ok());
  const GridInfo info = entropy_explorer::world::WorldGridInfo(*loaded.world, 0.1, 1.0);
  ASSERT_EQ(static_cast<int>(last_map->info.width), info.width);
  ASSERT_EQ(static_cast<int>(last_map->info.height), info.height);
  EXPECT_NEAR(last_map->info.origin.position.x, info.origin.x(), 1e-9);
  EXPECT_NEAR(last_map->info.origin.position.y, info.origin.y(), 1e-9);
  EXPECT_FLOAT_EQ(last_map->info.resolution, 0.1f);
  EXPECT_EQ(last_entropy->info.width, last_map->info.width);
  const std::vector<uint8_t> truth =
      entropy_explorer::world::RasterizeOccupied(*loaded.world, info);
  const std::vector<uint8_t> reachable =
      entropy_explorer::world::ReachableFreeCells(*loaded.world, info, 0.1);
  Agreement map_agreement;
  long reachable_total = 0, reachable_seen = 0;
  for (int i = 0; i < info.NumCells(); ++i) {
    const int8_t v = last_map->data[i];
    reachable_total += reachable[i];
    if (v < 0) continue;
    reachable_seen += reachable[i];
    map_agreement.Add(v > 50, truth[i] != 0);
  }
  // Disagreements within one cell of a true wall: the band of cells in front of wall faces.
  const auto near_wall = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (nx >= 0 && ny >= 0 && nx < info.width && ny < info.height &&
            truth[ny * info.width + nx] != 0) {
          return true;
        }
      }
    }
    return false;
  };
  long band = 0;
  for (int y = 0; y < info.height; ++y) {
    for (int x = 0; x < info.width; ++x) {
      const int8_t v = last_map->data[y * info.width + x];
      if (v >= 0 && (v > 50) != (truth[y * info.width + x] != 0) && near_wall(x, y)) ++band;
    }
  }
  const double tolerant = static_cast<double>(map_agreement.agree + band) / map_agreement.observed;
  // For scale: the same map compared a few cells off (as a pose or origin error would make it).
  for (int shift : {1, 3}) {
    Agreement shifted;
    for (int y = 0; y < info.height; ++y) {
      for (int x = 0; x + shift < info.width; ++x) {
        const int8_t v = last_map->data[y * info.width + x];
        if (v >= 0) shifted.Add(v > 50, truth[y * info.width + x + shift] != 0);
      }
    }
    std::printf("[mapping_checker] %d cell(s) off in x: %s\n", shift, shifted.Text().c_str());
  }
  const double coverage = static_cast<double>(reachable_seen) / reachable_total;
  std::printf(
      "[mapping_checker] map message: %s; %.4f counting the %ld disagreements within one "
      "cell of a wall; coverage %.3f\n",
      map_agreement.Text().c_str(), tolerant, band, coverage);
  // Measured (seed 5, deterministic): agreement 0.969 over 21306 observed cells, walls found
  // 895 / 919 (0.974), coverage 0.736; every one of the 656 disagreements lies within one
  // cell of a true wall (tolerant agreement 1.000). They are the band in front of wall faces:
  // the faces lie on cell edges, so with 2 cm range noise about half of the endpoints of rays
  // hitting a face land in the free cell before it, whose expected gain per ray is then
  // 0.5 * 0.85 - 0.5 * 0.4 > 0, so it ends up occupied. That band is ~3 % of the observed
  // cells whatever the noise (seeds 1 and 9 give 0.9695 and 0.9694); 0.96 leaves room for
  // 30 % more of it and still fails a map 3 cells off (0.945). A map 1 cell off scores 0.965
  // overall but finds only 0.934 of the walls, which the 0.95 wall bound catches; the tolerant
  // bound catches disagreements away from walls (rays through walls, a wrong raster).
  EXPECT_GT(map_agreement.Rate(), 0.96) << map_agreement.Text();
  EXPECT_GT(tolerant, 0.99) << map_agreement.Text();
  EXPECT_GT(map_agreement.found_occupied, 0.95 * map_agreement.true_occupied)
      << map_agreement.Text();
  // Measured 0.736: the route covers the corridor and four of the five rooms.
  EXPECT_GT(coverage, 0.65);

  ASSERT_TRUE(last_markers);
  ASSERT_FALSE(last_markers->markers.empty());
  EXPECT_EQ(last_markers->markers[0].type, visualization_msgs::Marker::CUBE_LIST);
  EXPECT_GT(last_markers->markers[0].points.size(), 100u);

  // Save: a bad prefix fails with a reason, a good one writes three files that read back.
  entropy_explorer::SaveMap bad_save;
  bad_save.request.prefix = "/nonexistent_dir_for_mapping_test/map";
  ASSERT_TRUE(ros::service::call("/mapping/save_map", bad_save));
  EXPECT_FALSE(bad_save.response.success);
  EXPECT_NE(bad_save.response.message.find("does not exist"), std::string::npos)
      << bad_save.response.message;

  char pattern[] = "/tmp/mapping_test_XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::string prefix = std::string(pattern) + "/map";
  entropy_explorer::SaveMap save;
  save.request.prefix = prefix;
  ASSERT_TRUE(ros::service::call("/mapping/save_map", save));
  ASSERT_TRUE(save.response.success) << save.response.message;
  ASSERT_EQ(save.response.files.size(), 3u);
  EXPECT_EQ(save.response.files[0], prefix + ".pgm");

  const YAML::Node yaml = YAML::LoadFile(prefix + ".yaml");
  EXPECT_EQ(yaml["image"].as<std::string>(), "map.pgm");
  EXPECT_DOUBLE_EQ(yaml["resolution"].as<double>(), 0.1);
  EXPECT_NEAR(yaml["origin"][0].as<double>(), info.origin.x(), 1e-9);
  EXPECT_DOUBLE_EQ(yaml["occupied_thresh"].as<double>(), 0.65);
  EXPECT_DOUBLE_EQ(yaml["free_thresh"].as<double>(), 0.196);
  const cv::Mat pgm = cv::imread(prefix + ".pgm", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(pgm.empty());
  ASSERT_EQ(pgm.cols, info.width);
  ASSERT_EQ(pgm.rows, info.height);
  octomap::OcTree tree(prefix + ".bt");
  EXPECT_GT(tree.getNumLeafNodes(), 0u);
  Agreement pgm_agreement;
  long bt_checked = 0, bt_mismatch = 0;
  for (int y = 0; y < info.height; ++y) {
    for (int x = 0; x < info.width; ++x) {
      const uint8_t v = pgm.at<uint8_t>(info.height - 1 - y, x);
      ASSERT_TRUE(v == 0 || v == 205 || v == 254) << "not trinary: " << int(v);
      if (v == 205) continue;
      pgm_agreement.Add(v == 0, truth[y * info.width + x] != 0);
      // The OctoMap holds the same cells: occupied where the PGM is, free where it is free.
      const Vec2 c = info.CellCenter(entropy_explorer::Cell(x, y));
      const octomap::OcTreeNode* node = tree.search(c.x(), c.y(), 0.05);
      ++bt_checked;
      if (node == nullptr || tree.isNodeOccupied(node) != (v == 0)) ++bt_mismatch;
    }
  }
  std::printf("[mapping_checker] saved PGM (P > 0.65 / < 0.196): %s\n",
              pgm_agreement.Text().c_str());
  // Measured 0.971 (20613 cells known at the save thresholds); same reasoning as above.
  EXPECT_GT(pgm_agreement.Rate(), 0.96) << pgm_agreement.Text();
  EXPECT_GT(bt_checked, 1000);
  EXPECT_EQ(bt_mismatch, 0) << "of " << bt_checked << " known PGM cells";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "mapping_checker");
  return RUN_ALL_TESTS();
}
