#include "entropy_explorer/ros/metrics_conversions.h"

#include "entropy_explorer/ros/conversions.h"

namespace entropy_explorer::ros_conv {

MetricsPtr ToMetricsMsg(const metrics::StepMetrics& m, const ros::Time& stamp) {
  MetricsPtr msg(new Metrics);
  msg->header.stamp = stamp;
  msg->step = static_cast<std::uint64_t>(m.step);
  msg->localization_error_m = m.localization_error_m;
  msg->odometry_error_m = m.odometry_error_m;
  msg->beacon_mse_m2 = m.beacons.mse_m2;
  msg->beacons_true = static_cast<std::uint32_t>(m.beacons.true_count);
  msg->beacons_mapped = static_cast<std::uint32_t>(m.beacons.mapped_count);
  msg->beacons_missed = static_cast<std::uint32_t>(m.beacons.missed);
  msg->beacons_spurious = static_cast<std::uint32_t>(m.beacons.spurious);
  msg->normalized_entropy = m.normalized_entropy;
  msg->coverage = m.coverage;
  msg->path_length_m = m.path_length_m;
  msg->cross_track_error_m = m.cross_track_error_m;
  msg->collisions = m.collisions;
  msg->planning_time_ms = m.planning_time_ms;
  return msg;
}

GridInfo ToGridInfo(const nav_msgs::MapMetaData& info) {
  GridInfo g;
  g.width = static_cast<int>(info.width);
  g.height = static_cast<int>(info.height);
  g.resolution_m = info.resolution;
  g.origin = Vec2(info.origin.position.x, info.origin.position.y);
  return g;
}

std::vector<Vec2> ToPolyline(const nav_msgs::Path& path) {
  std::vector<Vec2> points;
  points.reserve(path.poses.size());
  for (const auto& pose : path.poses) points.push_back(ToEigen(pose.pose.position));
  return points;
}

std::vector<Vec2> ToBeaconPositions(const BeaconMap& map) {
  std::vector<Vec2> points;
  points.reserve(map.beacons.size());
  for (const auto& b : map.beacons) {
    if (b.confirmed) points.push_back(ToEigen(b.position));
  }
  return points;
}

}  // namespace entropy_explorer::ros_conv
