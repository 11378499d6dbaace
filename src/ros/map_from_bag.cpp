#include "entropy_explorer/ros/map_from_bag.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "entropy_explorer/ros/bag_input.h"
#include "entropy_explorer/ros/map_builder.h"
#include "entropy_explorer/ros/mapping_conversions.h"

namespace entropy_explorer::ros_mapping {
namespace {

MapFromBagReport Fail(MapFromBagReport report, MapFromBagStatus status, const std::string& error) {
  report.status = status;
  report.error = error;
  return report;
}

}  // namespace

ValidationErrors MapFromBagOptions::Validate() const {
  ValidationErrors e = grid.Validate();
  if (bag_path.empty()) e.push_back("no bag file given");
  if (out_prefix.empty()) e.push_back("no output prefix given (--out PREFIX)");
  if (StripSlash(scan_topic).empty()) e.push_back("the scan topic must not be empty");
  if (fixed_frame.empty()) e.push_back("the fixed frame must not be empty");
  if (base_frame.empty()) e.push_back("the base frame must not be empty");
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    e.push_back("resolution must be > 0 m, got " + std::to_string(resolution_m));
  }
  if (!(std::isfinite(margin_m) && margin_m >= 0.0)) {
    e.push_back("margin must be >= 0 m, got " + std::to_string(margin_m));
  }
  if (!(std::isfinite(max_range_m) && max_range_m >= 0.0)) {
    e.push_back("max range must be >= 0 m (0 = the scans' range_max), got " +
                std::to_string(max_range_m));
  }
  return e;
}

std::size_t MapFromBagReport::scans_skipped() const {
  std::size_t n = 0;
  for (const auto& [reason, count] : skipped) n += count;
  return n;
}

MapFromBagReport MapFromBag(const MapFromBagOptions& options,
                            const std::function<void(std::size_t, std::size_t)>& progress) {
  MapFromBagReport report;
  const ValidationErrors errors = options.Validate();
  if (!errors.empty()) {
    std::string message;
    for (const std::string& e : errors) message += (message.empty() ? "" : "; ") + e;
    return Fail(report, MapFromBagStatus::kBadOptions, message);
  }
  rosbag::Bag bag;
  if (const std::string problem = OpenBag(options.bag_path, &bag); !problem.empty()) {
    return Fail(report, MapFromBagStatus::kBagUnreadable, problem);
  }

  try {
    std::string topic_error;
    report.scan_topic = FindScanTopic(bag, options.bag_path, options.scan_topic, &topic_error);
    if (report.scan_topic.empty()) return Fail(report, MapFromBagStatus::kNoScans, topic_error);

    // All of the bag's tf first, so that every scan's pose can be interpolated.
    const std::unique_ptr<tf2::BufferCore> tf_buffer = LoadBagTf(bag, &report.tf_transforms);
    const tf2::BufferCore& tf = *tf_buffer;

    // Pass 1: every scan's pose, and the box of all ray endpoints, so that the grid is made
    // once with the data's exact extent (no growth, no slack).
    const std::string mount =
        options.laser_mount_frame.empty() ? options.base_frame : options.laser_mount_frame;
    rosbag::View scans(bag, rosbag::TopicQuery(report.scan_topic));
    const std::size_t total = scans.size();
    std::vector<std::optional<ros_conv::LaserPose2D>> poses;
    poses.reserve(total);
    Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
    Vec2 hi = -lo;
    for (const rosbag::MessageInstance& m : scans) {
      ++report.scans_total;
      poses.emplace_back();
      const sensor_msgs::LaserScan::ConstPtr scan = m.instantiate<sensor_msgs::LaserScan>();
      std::string reason;
      if (!scan) {
        reason = "not a sensor_msgs/LaserScan";
      } else if (const std::string problem = ros_conv::LaserScanProblem(*scan); !problem.empty()) {
        reason = "invalid scan: " + problem;
      } else {
        const ros_conv::LaserPoseLookup pose =
            ros_conv::LookupLaserPose(tf, options.fixed_frame, options.base_frame, mount,
                                      scan->header.frame_id, scan->header.stamp);
        if (!pose.pose) {
          reason = pose.reason;
        } else {
          poses.back() = pose.pose;
          Vec2 scan_lo, scan_hi;
          ScanBounds(ros_conv::ToScanView(*scan, *pose.pose, options.max_range_m), &scan_lo,
                     &scan_hi);
          lo = lo.cwiseMin(scan_lo);
          hi = hi.cwiseMax(scan_hi);
        }
      }
      if (!reason.empty()) ++report.skipped[reason];
    }
    const auto no_scan_used = [&]() {
      std::string message = "none of the " + std::to_string(report.scans_total) + " scans on " +
                            report.scan_topic + " could be used";
      for (const auto& [why, count] : report.skipped) {
        message += "; " + std::to_string(count) + " x " + why;
      }
      if (report.tf_transforms == 0) message += "; the bag has no /tf or /tf_static transforms";
      const std::string frames = tf.allFramesAsString();
      if (!frames.empty()) message += "\nframes in the bag's tf:\n" + frames;
      return Fail(report, MapFromBagStatus::kNoScanUsed, message);
    };
    if (!lo.allFinite()) return no_scan_used();

    MapBuilderConfig builder_config;
    builder_config.bounds =
        mapping::OccupancyGrid::GridForBounds(lo, hi, options.margin_m, options.resolution_m);
    if (builder_config.bounds.width == 0) {
      std::ostringstream m;
      m << "the scans span " << (hi - lo).x() << " x " << (hi - lo).y() << " m: more than "
        << mapping::OccupancyGrid::kMaxCells << " cells at " << options.resolution_m
        << " m (use a coarser --resolution or a smaller --max-range)";
      return Fail(report, MapFromBagStatus::kGridTooLarge, m.str());
    }
    builder_config.grid = options.grid;
    builder_config.mirror_every_scan = false;
    MapBuilder builder(builder_config);

    // Pass 2: integrate.
    const std::size_t every = std::max<std::size_t>(1, total / 100);
    std::size_t index = 0;
    for (const rosbag::MessageInstance& m : scans) {
      const std::optional<ros_conv::LaserPose2D>& pose = poses[index++];
      if (pose) {
        const sensor_msgs::LaserScan::ConstPtr scan = m.instantiate<sensor_msgs::LaserScan>();
        const IntegrateResult result =
            builder.Integrate(ros_conv::ToScanView(*scan, *pose, options.max_range_m));
        if (result == IntegrateResult::kIntegrated) {
          ++report.scans_used;
        } else {
          ++report.skipped[ToString(result)];
        }
      }
      if (progress && (index % every == 0 || index == total)) progress(index, total);
    }
    bag.close();
    if (report.scans_used == 0) return no_scan_used();
    report.grid = builder.grid()->info();
    report.normalized_entropy = builder.NormalizedEntropy();
    std::string error;
    if (!builder.Save(options.out_prefix, &report.files, &error)) {
      return Fail(report, MapFromBagStatus::kWriteFailed, error);
    }
  } catch (const rosbag::BagException& e) {
    return Fail(report, MapFromBagStatus::kBagUnreadable,
                options.bag_path + ": error while reading the bag: " + e.what());
  }
  return report;
}

std::string FormatReport(const MapFromBagReport& report) {
  std::ostringstream s;
  s << FormatScanCounts(report.scan_topic, report.scans_total, report.scans_used, report.skipped,
                        report.tf_transforms);
  if (report.grid.width > 0) {
    s << "map: " << report.grid.width << " x " << report.grid.height << " cells of "
      << report.grid.resolution_m << " m, origin [" << report.grid.origin.x() << ", "
      << report.grid.origin.y() << "], normalised entropy " << report.normalized_entropy << "\n";
  }
  for (const std::string& f : report.files) s << "wrote " << f << "\n";
  if (report.status != MapFromBagStatus::kOk) s << "error: " << report.error << "\n";
  return s.str();
}

}  // namespace entropy_explorer::ros_mapping
