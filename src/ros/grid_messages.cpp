#include "entropy_explorer/ros/grid_messages.h"

#include <algorithm>
#include <cmath>

namespace entropy_explorer::ros_conv {

std::optional<GridInfo> GridInfoOf(const nav_msgs::OccupancyGrid& msg) {
  const auto& q = msg.info.origin.orientation;
  const bool unrotated = std::abs(q.x) < 1e-9 && std::abs(q.y) < 1e-9 && std::abs(q.z) < 1e-9;
  if (!unrotated || msg.info.width == 0 || msg.info.height == 0 ||
      !(msg.info.resolution > 0.0f) || !std::isfinite(msg.info.origin.position.x) ||
      !std::isfinite(msg.info.origin.position.y) ||
      msg.data.size() != static_cast<size_t>(msg.info.width) * msg.info.height) {
    return std::nullopt;
  }
  GridInfo info;
  info.width = static_cast<int>(msg.info.width);
  info.height = static_cast<int>(msg.info.height);
  info.resolution_m = msg.info.resolution;
  info.origin = Vec2(msg.info.origin.position.x, msg.info.origin.position.y);
  return info;
}

bool FromOccupancyGridMsg(const nav_msgs::OccupancyGrid& msg,
                          std::optional<mapping::OccupancyGrid>* grid) {
  const std::optional<GridInfo> info = GridInfoOf(msg);
  if (!info) return false;
  if (!*grid || !((*grid)->info() == *info)) grid->emplace(*info);
  mapping::OccupancyGrid& g = **grid;
  float lut[101];
  for (int v = 0; v <= 100; ++v) {
    const double p = v / 100.0;
    const double l = p <= 0.0 ? -1e9 : p >= 1.0 ? 1e9 : std::log(p / (1.0 - p));
    lut[v] = static_cast<float>(std::clamp(l, g.config().l_min, g.config().l_max));
  }
  for (int i = 0; i < info->NumCells(); ++i) {
    const int v = msg.data[i];
    const float l = (v < 0 || v > 100) ? 0.0f : lut[v];
    g.SetLogOdds(info->CellOfIndex(i), l);
  }
  return true;
}

double KnownFraction(const nav_msgs::OccupancyGrid& msg) {
  if (msg.data.empty()) return 0.0;
  const auto known = std::count_if(msg.data.begin(), msg.data.end(), [](int8_t v) { return v >= 0; });
  return static_cast<double>(known) / static_cast<double>(msg.data.size());
}

nav_msgs::OccupancyGridPtr LayerToGridMsg(const cv::Mat& layer, double max_value,
                                          const GridInfo& info, const std::string& frame,
                                          const ros::Time& stamp) {
  nav_msgs::OccupancyGridPtr msg(new nav_msgs::OccupancyGrid);
  msg->header.frame_id = frame;
  msg->header.stamp = stamp;
  msg->info.width = info.width;
  msg->info.height = info.height;
  msg->info.resolution = static_cast<float>(info.resolution_m);
  msg->info.origin.position.x = info.origin.x();
  msg->info.origin.position.y = info.origin.y();
  msg->info.origin.orientation.w = 1.0;
  msg->data.assign(static_cast<size_t>(info.NumCells()), 0);
  if (layer.rows != info.height || layer.cols != info.width || layer.type() != CV_32F ||
      !(max_value > 0.0)) {
    return msg;
  }
  for (int y = 0; y < info.height; ++y) {
    const float* row = layer.ptr<float>(y);
    for (int x = 0; x < info.width; ++x) {
      const double v = std::clamp(row[x] / max_value, 0.0, 1.0);
      msg->data[static_cast<size_t>(y) * info.width + x] = static_cast<int8_t>(std::lround(100.0 * v));
    }
  }
  return msg;
}

}  // namespace entropy_explorer::ros_conv
