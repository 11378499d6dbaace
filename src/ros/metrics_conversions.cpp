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

MetricsPtr ToMetricsMsg(const metrics::StepMetrics& m, const ros_msgs::StepClock& clock) {
  return ToMetricsMsg(m, clock.StampOf(m.step));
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

metrics::StepRecord TruePositionPart(const nav_msgs::Odometry& truth) {
  metrics::StepRecord part;
  part.true_position = ToEigen(truth.pose.pose.position);
  return part;
}

metrics::StepRecord OdometryPart(const nav_msgs::Odometry& odom) {
  metrics::StepRecord part;
  part.odom_position = ToEigen(odom.pose.pose.position);
  return part;
}

metrics::StepRecord EstimatePart(const geometry_msgs::PoseWithCovarianceStamped& pose) {
  metrics::StepRecord part;
  part.estimated_position = ToEigen(pose.pose.pose.position);
  return part;
}

metrics::StepRecord SimulatorPart(const SimulatorStatus& status) {
  metrics::StepRecord part;
  part.collisions = status.collisions;
  part.path_length_m = status.path_length_m;
  return part;
}

metrics::StepRecord BeaconMapPart(const BeaconMap& map) {
  metrics::StepRecord part;
  part.mapped_beacons = ToBeaconPositions(map);
  return part;
}

metrics::StepRecord EntropyPart(const MapStep& step) {
  metrics::StepRecord part;
  part.normalized_entropy = step.normalized_entropy;
  return part;
}

metrics::StepRecord PlanPart(const nav_msgs::Path& plan) {
  metrics::StepRecord part;
  part.plan = ToPolyline(plan);
  return part;
}

metrics::StepRecord PlanningTimePart(const PlannerStatus& status) {
  metrics::StepRecord part;
  part.planning_time_ms = status.last_planning_time_ms;
  return part;
}

metrics::StepRecord ExplorationPart(const ExplorationStatus& status) {
  metrics::StepRecord part;
  part.goals_blacklisted = status.goals_blacklisted;
  if (status.reachable_frontier_cells >= 0) {
    part.reachable_frontier_cells = status.reachable_frontier_cells;
  }
  if (!status.stop_reason.empty()) part.stop_reason = status.stop_reason;
  return part;
}

}  // namespace entropy_explorer::ros_conv
