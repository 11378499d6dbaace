#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/slam2d/slam_2d.h"

namespace entropy_explorer::ros_mapping {

/// Options of slam_from_bag (graph SLAM of a laser log with odometry tf).
struct SlamFromBagOptions {
  std::string bag_path;
  std::string out_prefix;  ///< writes <prefix>.tum, .odom.tum, .pgm, .yaml, .bt
  std::string scan_topic = "scan";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  /// Both 0 = slam's (after params_path); > 0 overrides it. The resolution is the submaps' and
  /// the saved map's; no return is used beyond a scan's range_max either way.
  double resolution_m = 0.0;
  double max_range_m = 0.0;
  /// A YAML file of Slam2dConfig fields (config/slam_from_bag.yaml lists them), loaded over
  /// `slam`; "" = none.
  std::string params_path;
  slam2d::Slam2dConfig slam;

  ValidationErrors Validate() const;
};

/// How SlamFromBag ended; ExitCode() gives the tool's exit status (map_from_bag's codes, plus
/// kNoOdometry).
enum class SlamFromBagStatus {
  kOk = 0,
  kBadOptions = 2,
  kBagUnreadable = 3,
  kNoScans = 4,
  kNoScanUsed = 5,
  kWriteFailed = 6,
  kGridTooLarge = 7,
  kNoOdometry = 8,  ///< the bag's tf has no odom_frame -> base_frame transform
};

struct SlamFromBagReport {
  SlamFromBagStatus status = SlamFromBagStatus::kOk;
  std::string error;
  std::string scan_topic;
  std::size_t tf_transforms = 0;
  std::size_t scans_total = 0;
  std::size_t scans_used = 0;
  std::map<std::string, std::size_t> skipped;  ///< reason -> scans
  slam2d::Slam2dStats slam;
  double log_duration_s = 0.0;  ///< from the first to the last scan used
  double wall_s = 0.0;          ///< reading, SLAM and writing
  GridInfo grid;
  std::vector<std::string> files;

  int ExitCode() const { return static_cast<int>(status); }
  std::size_t scans_skipped() const;
  /// log_duration_s / wall_s (0 when not measured).
  double RealTimeFactor() const { return wall_s > 0.0 ? log_duration_s / wall_s : 0.0; }
};

/// Reads the bag's tf (as map_from_bag) and its LaserScan messages in order; for each scan the
/// odometry pose of base_frame in odom_frame and the laser's mounting in base_frame, both
/// interpolated at the scan's stamp, feed slam2d::Slam2d. Writes the trajectory of base_frame
/// in the map frame (one TUM line per scan used; <prefix>.odom.tum holds the raw odometry of the
/// same scans, for comparison), and the map of the nodes' scans at their
/// optimised poses (map_server PGM + YAML, OctoMap .bt, through MapBuilder as map_from_bag).
/// Scans without odometry at their stamp, or with bad fields, are skipped and counted.
SlamFromBagReport SlamFromBag(const SlamFromBagOptions& options,
                              const std::function<void(std::size_t, std::size_t)>& progress = {});

/// Scans used / skipped with reasons, nodes, submaps, loop closures, timing, files.
std::string FormatReport(const SlamFromBagReport& report);

}  // namespace entropy_explorer::ros_mapping
