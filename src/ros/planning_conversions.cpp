#include "entropy_explorer/ros/planning_conversions.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "entropy_explorer/core/planning/path_smoothing.h"
#include "entropy_explorer/ros/conversions.h"

namespace entropy_explorer::ros_conv {

std::string OccupancyGridProblem(const nav_msgs::OccupancyGrid& msg, const std::string& frame) {
  const nav_msgs::MapMetaData& info = msg.info;
  std::ostringstream out;
  if (info.width == 0 || info.height == 0) {
    out << "empty grid (" << info.width << " x " << info.height << ")";
  } else if (msg.data.size() != static_cast<std::size_t>(info.width) * info.height) {
    out << "data has " << msg.data.size() << " cells, expected width * height = "
        << static_cast<std::size_t>(info.width) * info.height;
  } else if (!std::isfinite(info.resolution) || info.resolution <= 0.0f) {
    out << "resolution " << info.resolution << " must be finite and > 0";
  } else if (!AllFinite(info.origin.position.x, info.origin.position.y)) {
    out << "origin is not finite";
  } else if (std::abs(info.origin.orientation.x) > 1e-9 ||
             std::abs(info.origin.orientation.y) > 1e-9 ||
             std::abs(info.origin.orientation.z) > 1e-9) {
    out << "rotated origin (only the identity orientation is supported)";
  } else if (msg.header.frame_id != frame) {
    out << "frame '" << msg.header.frame_id << "', expected '" << frame << "'";
  }
  return out.str();
}

void FromOccupancyGridMsg(const nav_msgs::OccupancyGrid& msg, GridInfo* info,
                          std::vector<float>* probability, std::vector<std::uint8_t>* known) {
  info->width = static_cast<int>(msg.info.width);
  info->height = static_cast<int>(msg.info.height);
  info->resolution_m = msg.info.resolution;
  info->origin = Vec2(msg.info.origin.position.x, msg.info.origin.position.y);
  probability->resize(msg.data.size());
  known->resize(msg.data.size());
  for (std::size_t i = 0; i < msg.data.size(); ++i) {
    const int v = msg.data[i];
    const bool is_known = v >= 0 && v <= 100;
    (*probability)[i] = is_known ? static_cast<float>(v) / 100.0f : 0.5f;
    (*known)[i] = is_known ? 1 : 0;
  }
}

nav_msgs::PathPtr ToPathMsg(const std::vector<Vec2>& path, const std::string& frame,
                            const ros::Time& stamp, const ros::Time& plan_stamp) {
  nav_msgs::PathPtr msg(new nav_msgs::Path);
  msg->header.frame_id = frame;
  msg->header.stamp = stamp;
  msg->poses.resize(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    geometry_msgs::PoseStamped& pose = msg->poses[i];
    pose.header.frame_id = frame;
    pose.header.stamp = plan_stamp;
    pose.pose.position = ToPoint(path[i]);
    pose.pose.orientation.w = 1.0;
  }
  return msg;
}

std::optional<std::vector<Vec2>> FromPathMsg(const nav_msgs::Path& msg) {
  std::vector<Vec2> path;
  path.reserve(msg.poses.size());
  for (const geometry_msgs::PoseStamped& pose : msg.poses) {
    if (!AllFinite(pose.pose.position.x, pose.pose.position.y)) return std::nullopt;
    path.push_back(ToEigen(pose.pose.position));
  }
  return path;
}

bool IsNoGoal(const geometry_msgs::PoseStamped& msg) {
  return msg.header.frame_id.empty() || std::isnan(msg.pose.position.x) ||
         std::isnan(msg.pose.position.y);
}

geometry_msgs::PoseStamped MakeNoGoal(const ros::Time& stamp) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = stamp;
  msg.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  msg.pose.position.y = std::numeric_limits<double>::quiet_NaN();
  msg.pose.orientation.w = 1.0;
  return msg;
}

PlannerStatusPtr MakePlannerStatus(const ros::Time& stamp, const std::string& frame,
                                   const planning::Replanner& replanner,
                                   const planning::ReplanOutcome& outcome,
                                   double last_planning_time_ms, std::uint32_t rejected_messages) {
  PlannerStatusPtr status(new PlannerStatus);
  status->header.stamp = stamp;
  status->header.frame_id = frame;
  status->has_map = replanner.has_map();
  status->has_goal = replanner.goal().has_value();
  status->replan_reason = planning::ToString(outcome.reason);
  status->last_status = replanner.plans() > 0 ? planning::ToString(replanner.last_status()) : "";
  status->plans = static_cast<std::uint32_t>(replanner.plans());
  status->failures = static_cast<std::uint32_t>(replanner.failures());
  status->path_poses = static_cast<std::uint32_t>(replanner.path().size());
  status->path_length_m = planning::PolylineLength(replanner.path());
  status->last_planning_time_ms = last_planning_time_ms;
  status->rejected_messages = rejected_messages;
  status->path_narrow = replanner.path_narrow();
  status->narrow_plans = static_cast<std::uint32_t>(replanner.narrow_plans());
  status->astar_fallbacks = static_cast<std::uint32_t>(replanner.astar_fallbacks());
  return status;
}

}  // namespace entropy_explorer::ros_conv
