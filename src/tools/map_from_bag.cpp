// map_from_bag: builds the occupancy grid (PGM + YAML + OctoMap .bt) from the LaserScan and tf
// messages of a bag, offline, with the same mapping as the mapping nodelet.
#include "entropy_explorer/ros/map_from_bag.h"
#include "entropy_explorer/ros/bag_input.h"

#include <ros/time.h>

#include <iostream>
#include <string>

namespace {

constexpr const char* kUsage =
    "usage: rosrun entropy_explorer map_from_bag BAG --out PREFIX [options]\n"
    "  Builds a map from the sensor_msgs/LaserScan and /tf, /tf_static messages of BAG (poses\n"
    "  interpolated at each scan's stamp; the map is sized to fit the data) and writes\n"
    "  PREFIX.pgm + PREFIX.yaml (map_server, trinary 0.65 / 0.196) and PREFIX.bt (OctoMap).\n"
    "options:\n"
    "  --out PREFIX            output path without extension (required)\n"
    "  --scan-topic T          LaserScan topic (default scan; with or without leading '/')\n"
    "  --fixed-frame F         map frame of the poses (default map)\n"
    "  --base-frame B          robot frame whose pose is used (default base_link)\n"
    "  --laser-mount-frame M   frame the laser is mounted on (default: the base frame)\n"
    "  --resolution R          cell size in m (default 0.1)\n"
    "  --margin M              free room around the data in m (default 1.0)\n"
    "  --max-range R           integrate returns up to R m (default: each scan's range_max)\n"
    "  -h, --help              this text\n"
    "exit status: 0 ok, 2 bad arguments, 3 bag unreadable, 4 no scans on the topic,\n"
    "  5 no scan usable (no pose at their stamps / bad scans), 6 output not writable,\n"
    "  7 the data span more cells than a grid may have at this resolution\n";

}  // namespace

int main(int argc, char** argv) {
  entropy_explorer::ros_mapping::MapFromBagOptions options;
  const int status = entropy_explorer::ros_mapping::ParseBagToolArgs(
      argc, argv, "map_from_bag", kUsage,
      {{{"--out", &options.out_prefix},
       {"--scan-topic", &options.scan_topic},
       {"--fixed-frame", &options.fixed_frame},
       {"--base-frame", &options.base_frame},
       {"--laser-mount-frame", &options.laser_mount_frame}},
       {{"--resolution", &options.resolution_m},
       {"--margin", &options.margin_m},
       {"--max-range", &options.max_range_m}}},
      &options.bag_path);
  if (status >= 0) return status;

  ros::Time::init();
  const auto report = entropy_explorer::ros_mapping::MapFromBag(
      options, entropy_explorer::ros_mapping::StderrProgress("map_from_bag"));
  const std::string summary = entropy_explorer::ros_mapping::FormatReport(report);
  (report.ExitCode() == 0 ? std::cout : std::cerr) << summary;
  return report.ExitCode();
}
