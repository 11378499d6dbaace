#include "entropy_explorer/ros/simulator_messages.h"

#include <cmath>

#include "entropy_explorer/ros/conversions.h"

namespace entropy_explorer::ros_msgs {

StepClock::StepClock(double start_time_s, double dt_s)
    : start_ns_(std::llround(start_time_s * 1e9)), dt_ns_(std::llround(dt_s * 1e9)) {}

ros::Time StepClock::StampOf(std::int64_t step) const {
  return ros_conv::StepStamp(start_ns_, dt_ns_, step);
}

std::int64_t StepClock::StepOf(const ros::Time& stamp) const {
  const std::int64_t offset = static_cast<std::int64_t>(stamp.toNSec()) - start_ns_;
  if (offset < 0 || offset % dt_ns_ != 0) return -2;
  return offset / dt_ns_;
}

std::int64_t StepClock::StepAtOrBefore(const ros::Time& stamp) const {
  const std::int64_t offset = static_cast<std::int64_t>(stamp.toNSec()) - start_ns_;
  return offset < 0 ? -1 : offset / dt_ns_;
}

tf2_msgs::TFMessagePtr MakeSimulatorTf(const ros::Time& stamp,
                                       const ros_params::SimulatorNodeConfig& config,
                                       const sim::Simulator& sim) {
  tf2_msgs::TFMessagePtr tf(new tf2_msgs::TFMessage);
  tf->transforms.push_back(ros_conv::TranslationTransform(stamp, config.odom_frame,
                                                          config.base_frame, sim.odom_position()));
  tf->transforms.push_back(ros_conv::TranslationTransform(stamp, config.map_frame,
                                                          config.truth_frame, sim.true_position()));
  if (config.publish_map_to_odom) {
    tf->transforms.push_back(
        ros_conv::TranslationTransform(stamp, config.map_frame, config.odom_frame, Vec2::Zero()));
  }
  return tf;
}

sensor_msgs::LaserScanPtr MakeLaserScan(const ros::Time& stamp, const std::string& frame,
                                        const sim::LidarConfig& lidar,
                                        const std::vector<float>& ranges) {
  sensor_msgs::LaserScanPtr scan(new sensor_msgs::LaserScan);
  scan->header.stamp = stamp;
  scan->header.frame_id = frame;
  const double increment = lidar.angle_increment_rad > 0.0
                               ? lidar.angle_increment_rad
                               : 2.0 * M_PI / std::max(1, lidar.num_rays);
  scan->angle_min = static_cast<float>(lidar.angle_min_rad);
  scan->angle_increment = static_cast<float>(increment);
  scan->angle_max = static_cast<float>(lidar.angle_min_rad + increment * (ranges.size() - 1));
  scan->range_min = static_cast<float>(lidar.min_range_m);
  scan->range_max = static_cast<float>(lidar.max_range_m);
  scan->time_increment = 0.0f;
  scan->scan_time = 0.0f;
  scan->ranges = ranges;
  return scan;
}

BeaconObservationsPtr MakeBeaconObservations(const ros::Time& stamp, const std::string& frame,
                                             const std::vector<Vec2>& relative, const Mat2& cov) {
  BeaconObservationsPtr msg(new BeaconObservations);
  msg->header.stamp = stamp;
  msg->header.frame_id = frame;
  msg->positions.reserve(relative.size());
  for (const Vec2& r : relative) msg->positions.push_back(ros_conv::ToPoint(r));
  msg->covariance = {cov(0, 0), cov(0, 1), cov(1, 0), cov(1, 1)};
  return msg;
}

visualization_msgs::MarkerArrayPtr MakeWorldMarkers(const world::World& world,
                                                   const std::string& frame) {
  visualization_msgs::MarkerArrayPtr markers(new visualization_msgs::MarkerArray);
  visualization_msgs::Marker walls;
  walls.header.frame_id = frame;
  walls.ns = "walls";
  walls.id = 0;
  walls.type = visualization_msgs::Marker::LINE_LIST;
  walls.action = visualization_msgs::Marker::ADD;
  walls.pose.orientation.w = 1.0;
  walls.scale.x = 0.05;
  walls.color.r = walls.color.g = walls.color.b = 0.15f;
  walls.color.a = 1.0f;
  for (const Segment& s : world.WallSegments()) {
    walls.points.push_back(ros_conv::ToPoint(s.a));
    walls.points.push_back(ros_conv::ToPoint(s.b));
  }
  markers->markers.push_back(walls);

  visualization_msgs::Marker beacons;
  beacons.header.frame_id = frame;
  beacons.ns = "beacons_true";
  beacons.id = 1;
  beacons.type = visualization_msgs::Marker::SPHERE_LIST;
  beacons.action = visualization_msgs::Marker::ADD;
  beacons.pose.orientation.w = 1.0;
  beacons.scale.x = beacons.scale.y = beacons.scale.z = 0.25;
  beacons.color.r = 1.0f;
  beacons.color.g = 0.75f;
  beacons.color.b = 0.0f;
  beacons.color.a = 1.0f;
  for (const Vec2& b : world.beacons) beacons.points.push_back(ros_conv::ToPoint(b));
  if (!beacons.points.empty()) markers->markers.push_back(beacons);
  return markers;
}

}  // namespace entropy_explorer::ros_msgs
