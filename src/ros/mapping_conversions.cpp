#include "entropy_explorer/ros/mapping_conversions.h"

#include <tf2/exceptions.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace entropy_explorer::ros_conv {
namespace {

std::optional<Eigen::Isometry3d> ToIsometry(const geometry_msgs::Transform& t) {
  const Eigen::Vector3d p(t.translation.x, t.translation.y, t.translation.z);
  Eigen::Quaterniond q(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
  if (!p.allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-9) return std::nullopt;
  q.normalize();
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = q.toRotationMatrix();
  iso.translation() = p;
  return iso;
}

geometry_msgs::Transform ToTransform(const Eigen::Isometry3d& iso) {
  geometry_msgs::Transform t;
  t.translation.x = iso.translation().x();
  t.translation.y = iso.translation().y();
  t.translation.z = iso.translation().z();
  const Eigen::Quaterniond q(iso.linear());
  t.rotation.w = q.w();
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  return t;
}

LaserPoseLookup Failure(const std::string& reason, const std::string& detail) {
  LaserPoseLookup r;
  r.reason = reason;
  r.detail = detail;
  return r;
}

void FillInfo(const mapping::OccupancyGrid& grid, const std::string& frame, const ros::Time& stamp,
              nav_msgs::OccupancyGrid* msg) {
  const GridInfo& info = grid.info();
  msg->header.frame_id = frame;
  msg->header.stamp = stamp;
  msg->info.map_load_time = stamp;
  msg->info.resolution = static_cast<float>(info.resolution_m);
  msg->info.width = static_cast<uint32_t>(info.width);
  msg->info.height = static_cast<uint32_t>(info.height);
  msg->info.origin.position.x = info.origin.x();
  msg->info.origin.position.y = info.origin.y();
  msg->info.origin.position.z = 0.0;
  msg->info.origin.orientation.x = 0.0;
  msg->info.origin.orientation.y = 0.0;
  msg->info.origin.orientation.z = 0.0;
  msg->info.origin.orientation.w = 1.0;
}

}  // namespace

std::string LaserScanProblem(const sensor_msgs::LaserScan& scan) {
  if (scan.header.frame_id.empty()) return "empty frame_id";
  if (scan.ranges.empty()) return "no beams";
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment)) {
    return "non-finite angle_min or angle_increment";
  }
  if (scan.angle_increment == 0.0f && scan.ranges.size() > 1) {
    return "angle_increment is 0 with " + std::to_string(scan.ranges.size()) + " beams";
  }
  if (!std::isfinite(scan.range_min) || !std::isfinite(scan.range_max) || scan.range_min < 0.0f) {
    return "range_min / range_max not finite and >= 0";
  }
  if (scan.range_min >= scan.range_max) return "range_min >= range_max";
  return "";
}

std::optional<LaserPose2D> ToLaserPose2D(const geometry_msgs::Transform& fixed_from_laser) {
  const std::optional<Eigen::Isometry3d> iso = ToIsometry(fixed_from_laser);
  if (!iso) return std::nullopt;
  const Eigen::Matrix3d& r = iso->linear();
  LaserPose2D pose;
  pose.origin = iso->translation().head<2>();
  pose.handedness = r(2, 2) >= 0.0 ? 1 : -1;
  // The laser's x axis projected on the map plane; when it is vertical, the heading follows
  // from its y axis instead (still exact for the in-plane beams of a level scan).
  if (std::hypot(r(0, 0), r(1, 0)) > 1e-9) {
    pose.yaw_rad = std::atan2(r(1, 0), r(0, 0));
  } else {
    pose.yaw_rad = std::atan2(r(1, 1), r(0, 1)) - pose.handedness * M_PI / 2.0;
  }
  return pose;
}

LaserPoseLookup LookupLaserPose(const tf2::BufferCore& tf, const std::string& fixed_frame,
                                const std::string& base_frame, const std::string& mount_frame,
                                const std::string& laser_frame, const ros::Time& stamp) {
  geometry_msgs::Transform fixed_from_laser;
  try {
    if (mount_frame == base_frame) {
      fixed_from_laser = tf.lookupTransform(fixed_frame, laser_frame, stamp).transform;
    } else {
      const auto fixed_from_base =
          ToIsometry(tf.lookupTransform(fixed_frame, base_frame, stamp).transform);
      const auto mount_from_laser =
          ToIsometry(tf.lookupTransform(mount_frame, laser_frame, stamp).transform);
      if (!fixed_from_base || !mount_from_laser) {
        return Failure("invalid transform", "non-finite transform or zero quaternion");
      }
      fixed_from_laser = ToTransform(*fixed_from_base * *mount_from_laser);
    }
  } catch (const tf2::ExtrapolationException& e) {
    return Failure("no pose at the scan's stamp (tf extrapolation)", e.what());
  } catch (const tf2::LookupException& e) {
    return Failure("frame unknown to tf", e.what());
  } catch (const tf2::ConnectivityException& e) {
    return Failure("frames not connected in tf", e.what());
  } catch (const tf2::TransformException& e) {
    return Failure("tf lookup failed", e.what());
  }
  LaserPoseLookup r;
  r.pose = ToLaserPose2D(fixed_from_laser);
  if (!r.pose) return Failure("invalid transform", "non-finite transform or zero quaternion");
  return r;
}

mapping::ScanView ToScanView(const sensor_msgs::LaserScan& scan, const LaserPose2D& pose,
                             double max_range_m) {
  mapping::ScanView view;
  view.origin = pose.origin;
  view.angle_min_rad = pose.yaw_rad + pose.handedness * static_cast<double>(scan.angle_min);
  view.angle_increment_rad = pose.handedness * static_cast<double>(scan.angle_increment);
  view.ranges = scan.ranges.data();
  view.count = static_cast<int>(scan.ranges.size());
  view.range_min_m = scan.range_min;
  view.range_max_m = max_range_m > 0.0 ? std::min<double>(scan.range_max, max_range_m)
                                       : static_cast<double>(scan.range_max);
  return view;
}

void ToOccupancyGridMsg(const mapping::OccupancyGrid& grid, const std::string& frame,
                        const ros::Time& stamp, nav_msgs::OccupancyGrid* msg) {
  FillInfo(grid, frame, stamp, msg);
  grid.ToOccupancy(&msg->data);
}

void ToEntropyGridMsg(const mapping::OccupancyGrid& grid, const std::string& frame,
                      const ros::Time& stamp, nav_msgs::OccupancyGrid* msg) {
  FillInfo(grid, frame, stamp, msg);
  grid.EntropyLayer(&msg->data);
}

std_msgs::ColorRGBA HeightColour(double h) {
  h -= std::floor(h);
  h *= 6.0;
  const int sector = static_cast<int>(std::floor(h));
  double f = h - sector;
  if (sector % 2 == 0) f = 1.0 - f;  // rising in odd sectors, falling in even ones
  const float n = static_cast<float>(1.0 - f);
  std_msgs::ColorRGBA c;
  c.a = 1.0f;
  switch (sector) {
    case 0:
      c.r = 1.0f;
      c.g = n;
      c.b = 0.0f;
      break;
    case 1:
      c.r = n;
      c.g = 1.0f;
      c.b = 0.0f;
      break;
    case 2:
      c.r = 0.0f;
      c.g = 1.0f;
      c.b = n;
      break;
    case 3:
      c.r = 0.0f;
      c.g = n;
      c.b = 1.0f;
      break;
    case 4:
      c.r = n;
      c.g = 0.0f;
      c.b = 1.0f;
      break;
    default:
      c.r = 1.0f;
      c.g = 0.0f;
      c.b = n;
      break;
  }
  return c;
}

visualization_msgs::MarkerArray MakeOccupiedCellMarkers(const std::vector<Vec2>& centres,
                                                        double resolution_m,
                                                        const std::string& frame,
                                                        const ros::Time& stamp,
                                                        const OccupiedMarkerStyle& style) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = "occupied_cells";
  m.id = 0;
  m.type = visualization_msgs::Marker::CUBE_LIST;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = resolution_m;
  m.color = style.colour;
  if (centres.empty()) {
    m.action = visualization_msgs::Marker::DELETE;
    array.markers.push_back(m);
    return array;
  }
  m.action = visualization_msgs::Marker::ADD;
  const double z = resolution_m / 2.0;
  m.points.reserve(centres.size());
  for (const Vec2& c : centres) {
    geometry_msgs::Point p;
    p.x = c.x();
    p.y = c.y();
    p.z = z;
    m.points.push_back(p);
  }
  if (style.height_colour) {
    // octomap_server colours a cell HeightColour(0.8 * (1 - relative height)); the mirror is
    // one z slice, so every cell is at relative height 0.
    m.colors.assign(m.points.size(), HeightColour(0.8));
  }
  array.markers.push_back(m);
  return array;
}

}  // namespace entropy_explorer::ros_conv
