// slam_from_bag: graph SLAM of a laser log (LaserScan + odometry tf): writes the trajectory
// (TUM) and the map (PGM + YAML + OctoMap .bt) of a bag, offline.
#include "entropy_explorer/ros/slam_from_bag.h"
#include "entropy_explorer/ros/bag_input.h"

#include <ros/time.h>

#include <iostream>
#include <string>

namespace {

constexpr const char* kUsage =
    "usage: rosrun entropy_explorer slam_from_bag BAG --out PREFIX [options]\n"
    "  Estimates the robot's trajectory from the sensor_msgs/LaserScan messages and the odometry\n"
    "  tf of BAG (scan matching against submaps, loop closures, a pose graph) and writes\n"
    "  PREFIX.tum (base frame in the map frame, one line per scan: stamp x y z qx qy qz qw),\n"
    "  PREFIX.pgm + PREFIX.yaml (map_server) and PREFIX.bt (OctoMap); PREFIX.odom.tum holds the\n"
    "  raw odometry of the same scans (rosrun entropy_explorer relations_error scores either).\n"
    "options:\n"
    "  --out PREFIX            output path without extension (required)\n"
    "  --scan-topic T          LaserScan topic (default scan; with or without leading '/')\n"
    "  --odom-frame F          odometry frame of the bag's tf (default odom)\n"
    "  --base-frame B          robot frame (default base_link)\n"
    "  --params FILE           SLAM parameters (YAML; config/slam_from_bag.yaml lists every key\n"
    "                          with its unit and default); keys left out keep the default\n"
    "  --resolution R          submap and map cell size in m (default 0.05; wins over --params)\n"
    "  --max-range R           use returns up to R m (default 20, never beyond range_max)\n"
    "  -h, --help              this text\n"
    "exit status: 0 ok, 2 bad arguments, 3 bag unreadable, 4 no scans on the topic,\n"
    "  5 no scan usable, 6 output not writable, 7 the map would have too many cells,\n"
    "  8 no odometry (no odom -> base transform in the bag's tf)\n";

}  // namespace

int main(int argc, char** argv) {
  entropy_explorer::ros_mapping::SlamFromBagOptions options;
  const int status = entropy_explorer::ros_mapping::ParseBagToolArgs(
      argc, argv, "slam_from_bag", kUsage,
      {{{"--out", &options.out_prefix},
       {"--scan-topic", &options.scan_topic},
       {"--odom-frame", &options.odom_frame},
       {"--base-frame", &options.base_frame},
       {"--params", &options.params_path}},
       {{"--resolution", &options.resolution_m},
       {"--max-range", &options.max_range_m}}},
      &options.bag_path);
  if (status >= 0) return status;

  ros::Time::init();
  const auto report = entropy_explorer::ros_mapping::SlamFromBag(
      options, entropy_explorer::ros_mapping::StderrProgress("slam_from_bag"));
  const std::string summary = entropy_explorer::ros_mapping::FormatReport(report);
  (report.ExitCode() == 0 ? std::cout : std::cerr) << summary;
  return report.ExitCode();
}
