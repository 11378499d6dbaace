#include "entropy_explorer/ros/slam_from_bag.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "entropy_explorer/core/slam2d/se2.h"
#include "entropy_explorer/core/slam2d/slam_params.h"
#include "entropy_explorer/core/slam2d/trajectory.h"
#include "entropy_explorer/ros/bag_input.h"
#include "entropy_explorer/ros/map_builder.h"
#include "entropy_explorer/ros/mapping_conversions.h"

namespace entropy_explorer::ros_mapping {
namespace {

SlamFromBagReport Fail(SlamFromBagReport report, SlamFromBagStatus status,
                       const std::string& error) {
  report.status = status;
  report.error = error;
  return report;
}

/// The scan seen from base pose `pose` in the map frame, for MapBuilder.
mapping::ScanView MapView(const slam2d::BaseScan& scan, const Pose2& pose, double max_range_m) {
  mapping::ScanView view;
  view.origin = slam2d::Transform(pose, scan.laser_origin);
  view.angle_min_rad = pose.yaw + scan.angle_min_rad;
  view.angle_increment_rad = scan.angle_increment_rad;
  view.ranges = scan.ranges.data();
  view.count = static_cast<int>(scan.ranges.size());
  view.range_min_m = scan.range_min_m;
  view.range_max_m = std::min(scan.range_max_m, max_range_m);
  return view;
}

std::string Join(const ValidationErrors& errors, const std::string& prefix = "") {
  std::string message;
  for (const std::string& e : errors) message += (message.empty() ? "" : "; ") + prefix + e;
  return message;
}

/// The SLAM's configuration: `options.slam`, the params file over it, the command line's
/// resolution and range over that. "" or the problems.
std::string ResolveConfig(const SlamFromBagOptions& options, slam2d::Slam2dConfig* config) {
  if (const ValidationErrors errors = options.Validate(); !errors.empty()) return Join(errors);
  *config = options.slam;
  if (!options.params_path.empty()) {
    const ValidationErrors problems = slam2d::LoadSlam2dParams(options.params_path, config);
    if (!problems.empty()) return Join(problems);
  }
  if (options.resolution_m > 0.0) config->resolution_m = options.resolution_m;
  if (options.max_range_m > 0.0) config->max_range_m = options.max_range_m;
  return Join(config->Validate(), "slam: ");
}

/// The scan in base_link with its odometry pose, or nullopt with the reason it is skipped.
std::optional<slam2d::BaseScan> ToBaseScan(const sensor_msgs::LaserScan& msg,
                                           const tf2::BufferCore& tf,
                                           const SlamFromBagOptions& options,
                                           bool no_return_clears, std::string* reason) {
  if (const std::string problem = ros_conv::LaserScanProblem(msg); !problem.empty()) {
    *reason = "invalid scan: " + problem;
    return std::nullopt;
  }
  const ros_conv::LaserPoseLookup odom = ros_conv::LookupLaserPose(
      tf, options.odom_frame, options.base_frame, options.base_frame, options.base_frame,
      msg.header.stamp);
  if (!odom.pose) {
    *reason = "no odometry at the scan's stamp: " + odom.reason;
    return std::nullopt;
  }
  const ros_conv::LaserPoseLookup mount =
      ros_conv::LookupLaserPose(tf, options.base_frame, options.base_frame, options.base_frame,
                                msg.header.frame_id, msg.header.stamp);
  if (!mount.pose) {
    *reason = "no laser mounting at the scan's stamp: " + mount.reason;
    return std::nullopt;
  }
  slam2d::BaseScan scan;
  scan.stamp_s = msg.header.stamp.toSec();
  scan.odom = Pose2{odom.pose->origin.x(), odom.pose->origin.y(), odom.pose->yaw_rad};
  scan.laser_origin = mount.pose->origin;
  scan.angle_min_rad = mount.pose->yaw_rad + mount.pose->handedness * msg.angle_min;
  scan.angle_increment_rad = mount.pose->handedness * msg.angle_increment;
  scan.range_min_m = msg.range_min;
  scan.range_max_m = msg.range_max;
  scan.ranges = msg.ranges;
  if (!no_return_clears) slam2d::Slam2d::SkipNoReturns(msg.range_max, &scan.ranges);
  return scan;
}

/// Writes the two trajectories and the map of the nodes' scans at their optimised poses (grid
/// sized to fit them); the written files go to report->files.
SlamFromBagReport SaveOutputs(const SlamFromBagOptions& options,
                              const slam2d::Slam2dConfig& config, const slam2d::Slam2d& slam,
                              const std::vector<slam2d::BaseScan>& scans,
                              SlamFromBagReport report) {
  const std::string tum_path = options.out_prefix + ".tum";
  std::string error;
  if (!slam2d::WriteTum(tum_path, slam.Trajectory(), &error)) {
    return Fail(report, SlamFromBagStatus::kWriteFailed, error);
  }
  // The raw odometry at the same scans, for comparison (relations_error reads both).
  std::vector<slam2d::StampedPose2> odometry;
  odometry.reserve(scans.size());
  for (const slam2d::BaseScan& scan : scans) odometry.push_back({scan.stamp_s, scan.odom});
  const std::string odom_path = options.out_prefix + ".odom.tum";
  if (!slam2d::WriteTum(odom_path, odometry, &error)) {
    return Fail(report, SlamFromBagStatus::kWriteFailed, error);
  }
  const auto node_view = [&](int i) {
    return MapView(scans[slam.NodeScanIndex(i)], slam.NodePose(i), config.max_range_m);
  };
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int i = 0; i < slam.num_nodes(); ++i) {
    Vec2 a, b;
    ScanBounds(node_view(i), &a, &b);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
  MapBuilderConfig builder_config;
  builder_config.bounds = mapping::OccupancyGrid::GridForBounds(lo, hi, 1.0, config.resolution_m);
  if (builder_config.bounds.width == 0) {
    std::ostringstream m;
    m << "the scans span " << (hi - lo).x() << " x " << (hi - lo).y() << " m: more than "
      << mapping::OccupancyGrid::kMaxCells << " cells at " << config.resolution_m
      << " m (use a coarser --resolution or a smaller --max-range)";
    return Fail(report, SlamFromBagStatus::kGridTooLarge, m.str());
  }
  builder_config.mirror_every_scan = false;
  MapBuilder builder(builder_config);
  for (int i = 0; i < slam.num_nodes(); ++i) builder.Integrate(node_view(i));
  report.grid = builder.grid()->info();
  if (!builder.Save(options.out_prefix, &report.files, &error)) {
    return Fail(report, SlamFromBagStatus::kWriteFailed, error);
  }
  report.files.insert(report.files.begin(), {tum_path, odom_path});
  return report;
}

/// True when `path` can be created or overwritten (the file is left empty).
bool Writable(const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  return static_cast<bool>(out);
}

}  // namespace

ValidationErrors SlamFromBagOptions::Validate() const {
  ValidationErrors e;
  if (bag_path.empty()) e.push_back("no bag file given");
  if (out_prefix.empty()) e.push_back("no output prefix given (--out PREFIX)");
  if (StripSlash(scan_topic).empty()) e.push_back("the scan topic must not be empty");
  if (odom_frame.empty()) e.push_back("the odometry frame must not be empty");
  if (base_frame.empty()) e.push_back("the base frame must not be empty");
  if (!(std::isfinite(resolution_m) && resolution_m >= 0.0)) {
    e.push_back("resolution must be > 0 m (0 = the parameters', default " +
                std::to_string(slam.resolution_m) + " m), got " + std::to_string(resolution_m));
  }
  if (!(std::isfinite(max_range_m) && max_range_m >= 0.0)) {
    e.push_back("max range must be >= 0 m (0 = the default " + std::to_string(slam.max_range_m) +
                " m), got " + std::to_string(max_range_m));
  }
  slam2d::Slam2dConfig config = slam;
  if (std::isfinite(resolution_m) && resolution_m > 0.0) config.resolution_m = resolution_m;
  if (std::isfinite(max_range_m) && max_range_m > 0.0) config.max_range_m = max_range_m;
  for (const std::string& m : config.Validate()) e.push_back("slam: " + m);
  return e;
}

std::size_t SlamFromBagReport::scans_skipped() const {
  std::size_t n = 0;
  for (const auto& [reason, count] : skipped) n += count;
  return n;
}

SlamFromBagReport SlamFromBag(const SlamFromBagOptions& options,
                              const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  SlamFromBagReport report;
  slam2d::Slam2dConfig config;
  if (const std::string problem = ResolveConfig(options, &config); !problem.empty()) {
    return Fail(report, SlamFromBagStatus::kBadOptions, problem);
  }
  rosbag::Bag bag;
  if (const std::string problem = OpenBag(options.bag_path, &bag); !problem.empty()) {
    return Fail(report, SlamFromBagStatus::kBagUnreadable, problem);
  }
  const std::string tum_path = options.out_prefix + ".tum";
  std::vector<slam2d::BaseScan> scans;
  slam2d::Slam2d slam(config);
  try {
    std::string topic_error;
    report.scan_topic = FindScanTopic(bag, options.bag_path, options.scan_topic, &topic_error);
    if (report.scan_topic.empty()) return Fail(report, SlamFromBagStatus::kNoScans, topic_error);
    const std::unique_ptr<tf2::BufferCore> tf = LoadBagTf(bag, &report.tf_transforms);
    if (!tf->canTransform(options.odom_frame, options.base_frame, ros::Time(0))) {
      std::string message = "no odometry in the bag's tf: no transform " + options.odom_frame +
                             " -> " + options.base_frame +
                             " (set --odom-frame / --base-frame to the bag's frames)";
      const std::string frames = tf->allFramesAsString();
      message += frames.empty() ? "; the bag has no /tf or /tf_static transforms"
                                : "\nframes in the bag's tf:\n" + frames;
      return Fail(report, SlamFromBagStatus::kNoOdometry, message);
    }
    if (!Writable(tum_path)) {
      return Fail(report, SlamFromBagStatus::kWriteFailed, tum_path + ": cannot be written");
    }
    rosbag::View view(bag, rosbag::TopicQuery(report.scan_topic));
    const std::size_t total = view.size();
    const std::size_t every = std::max<std::size_t>(1, total / 100);
    for (const rosbag::MessageInstance& m : view) {
      ++report.scans_total;
      const sensor_msgs::LaserScan::ConstPtr msg = m.instantiate<sensor_msgs::LaserScan>();
      std::string reason;
      std::optional<slam2d::BaseScan> scan;
      if (!msg) {
        reason = "not a sensor_msgs/LaserScan";
      } else if (!scans.empty() && msg->header.stamp.toSec() < scans.back().stamp_s) {
        reason = "stamp before the previous scan's";
      } else {
        scan = ToBaseScan(*msg, *tf, options, config.no_return_clears, &reason);
      }
      if (scan) {
        slam.AddScan(*scan);
        scans.push_back(std::move(*scan));
        ++report.scans_used;
      } else {
        ++report.skipped[reason];
      }
      const std::size_t index = report.scans_total;
      if (progress && (index % every == 0 || index == total)) progress(index, total);
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    std::remove(tum_path.c_str());
    return Fail(report, SlamFromBagStatus::kBagUnreadable,
                options.bag_path + ": error while reading the bag: " + e.what());
  }
  if (scans.empty()) {
    std::string message = "none of the " + std::to_string(report.scans_total) + " scans on " +
                          report.scan_topic + " could be used";
    for (const auto& [why, count] : report.skipped) {
      message += "; " + std::to_string(count) + " x " + why;
    }
    std::remove(tum_path.c_str());
    return Fail(report, SlamFromBagStatus::kNoScanUsed, message);
  }
  report.log_duration_s = scans.back().stamp_s - scans.front().stamp_s;
  slam.Finish();
  report.slam = slam.stats();
  report = SaveOutputs(options, config, slam, scans, std::move(report));
  report.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string FormatReport(const SlamFromBagReport& report) {
  std::ostringstream s;
  s << FormatScanCounts(report.scan_topic, report.scans_total, report.scans_used, report.skipped,
                        report.tf_transforms);
  if (report.slam.nodes > 0) {
    const slam2d::Slam2dStats& st = report.slam;
    s << "nodes " << st.nodes << ", submaps " << st.submaps << ", local matches rejected "
      << st.local_matches_rejected << "\n";
    if (st.insertions_refused > 0) {
      s << "scans not wholly inserted (a submap would exceed the grid size limit): "
        << st.insertions_refused << "\n";
    }
    s << "loop closures: " << st.loop_searches << " searched, " << st.loop_candidates
      << " found, " << st.loop_closures << " accepted; " << st.optimizations
      << " optimisations\n";
    char line[160];
    std::snprintf(line, sizeof(line),
                  "time: local matching %.1f s, loop search %.1f s, optimisation %.1f s\n",
                  st.local_matching_s, st.loop_search_s, st.optimization_s);
    s << line;
  }
  if (report.grid.width > 0) {
    s << "map: " << report.grid.width << " x " << report.grid.height << " cells of "
      << report.grid.resolution_m << " m, origin [" << report.grid.origin.x() << ", "
      << report.grid.origin.y() << "]\n";
  }
  if (report.wall_s > 0.0) {
    char line[160];
    std::snprintf(line, sizeof(line), "log %.1f s processed in %.1f s wall: %.1fx real time\n",
                  report.log_duration_s, report.wall_s, report.RealTimeFactor());
    s << line;
  }
  for (const std::string& f : report.files) s << "wrote " << f << "\n";
  if (report.status != SlamFromBagStatus::kOk) s << "error: " << report.error << "\n";
  return s.str();
}

}  // namespace entropy_explorer::ros_mapping
