#include "entropy_explorer/ros/mapping_params.h"

#include <algorithm>

#include <XmlRpcValue.h>

#include <cmath>
#include <sstream>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/world/world_loader.h"
#include "entropy_explorer/core/world/world_raster.h"
#include "entropy_explorer/ros/params.h"

namespace entropy_explorer::ros_params {
namespace {

bool ToDouble(XmlRpc::XmlRpcValue& v, double* out) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    *out = static_cast<double>(v);
    return true;
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *out = static_cast<int>(v);
    return true;
  }
  return false;
}

/// Reads a list of exactly `n` numbers; false (with an error) when set but malformed.
bool ReadNumbers(const ros::NodeHandle& nh, const std::string& name, int n, double* out,
                 ValidationErrors* errors) {
  XmlRpc::XmlRpcValue list;
  if (!nh.getParam(name, list)) return false;
  bool ok = list.getType() == XmlRpc::XmlRpcValue::TypeArray && list.size() == n;
  for (int i = 0; ok && i < n; ++i) ok = ToDouble(list[i], &out[i]) && std::isfinite(out[i]);
  if (!ok) {
    errors->push_back("parameter '" + nh.resolveName(name) + "' must be a list of " +
                      std::to_string(n) + " finite numbers");
  }
  return ok;
}

}  // namespace

ValidationErrors MappingNodeConfig::Validate() const {
  ValidationErrors e;
  for (const std::string& g : grid.Validate()) e.push_back(g);
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    e.push_back("resolution_m must be > 0, got " + Num(resolution_m));
  }
  if (!(std::isfinite(margin_m) && margin_m >= 0.0)) {
    e.push_back("margin_m must be >= 0, got " + Num(margin_m));
  }
  if (!(std::isfinite(grow_slack_m) && grow_slack_m >= 0.0)) {
    e.push_back("grow_slack_m must be >= 0, got " + Num(grow_slack_m));
  }
  if (!(std::isfinite(max_range_m) && max_range_m >= 0.0)) {
    e.push_back("max_range_m must be >= 0 (0 = the scan's range_max), got " + Num(max_range_m));
  }
  if (!world_file.empty() && has_bounds) {
    e.push_back("set either world_file or bounds_min/bounds_max, not both");
  }
  if (has_bounds && (bounds_max.x() < bounds_min.x() || bounds_max.y() < bounds_min.y())) {
    e.push_back("bounds_max [" + Num(bounds_max.x()) + ", " + Num(bounds_max.y()) +
                "] must not be below bounds_min [" + Num(bounds_min.x()) + ", " +
                Num(bounds_min.y()) + "]");
  }
  if (fixed_frame.empty()) e.push_back("fixed_frame must not be empty");
  if (base_frame.empty()) e.push_back("base_frame must not be empty");
  if (publish_every_n_steps < 1) {
    e.push_back("publish_every_n_steps must be >= 1, got " + std::to_string(publish_every_n_steps));
  }
  if (markers_every_n_steps < 1) {
    e.push_back("markers_every_n_steps must be >= 1, got " + std::to_string(markers_every_n_steps));
  }
  for (double c : marker_colour) {
    if (!(c >= 0.0 && c <= 1.0)) {
      e.push_back("marker_colour components must be in [0, 1], got " + Num(c));
      break;
    }
  }
  if (!(marker_occupied_thresh >= 0.0 && marker_occupied_thresh < 1.0)) {
    e.push_back("marker_occupied_thresh must be in [0, 1), got " + Num(marker_occupied_thresh));
  }
  if (save_on_shutdown && save_prefix.empty()) {
    e.push_back("save_on_shutdown needs save_prefix");
  }
  if (scan_queue_size < 1) {
    e.push_back("scan_queue_size must be >= 1, got " + std::to_string(scan_queue_size));
  }
  return e;
}

std::vector<std::string> MappingNodeConfig::TfTargetFrames() const {
  std::vector<std::string> targets{fixed_frame, base_frame, MountFrame()};
  std::sort(targets.begin(), targets.end());
  targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
  return targets;
}

MappingNodeConfig LoadMappingNodeConfig(const ros::NodeHandle& pnh) {
  MappingNodeConfig c;
  ValidationErrors e;
  Read(pnh, "world_file", &c.world_file, &e);
  double lo[2] = {0.0, 0.0}, hi[2] = {0.0, 0.0};
  const bool has_min = ReadNumbers(pnh, "bounds_min", 2, lo, &e);
  const bool has_max = ReadNumbers(pnh, "bounds_max", 2, hi, &e);
  if (pnh.hasParam("bounds_min") != pnh.hasParam("bounds_max")) {
    e.push_back("bounds_min and bounds_max must be set together");
  }
  c.has_bounds = has_min && has_max;
  c.bounds_min = Vec2(lo[0], lo[1]);
  c.bounds_max = Vec2(hi[0], hi[1]);
  Read(pnh, "resolution_m", &c.resolution_m, &e);
  Read(pnh, "margin_m", &c.margin_m, &e);
  Read(pnh, "grow_slack_m", &c.grow_slack_m, &e);
  Read(pnh, "max_range_m", &c.max_range_m, &e);
  Read(pnh, "l_free", &c.grid.l_free, &e);
  Read(pnh, "l_occ", &c.grid.l_occ, &e);
  Read(pnh, "l_min", &c.grid.l_min, &e);
  Read(pnh, "l_max", &c.grid.l_max, &e);
  Read(pnh, "fixed_frame", &c.fixed_frame, &e);
  Read(pnh, "base_frame", &c.base_frame, &e);
  Read(pnh, "laser_mount_frame", &c.laser_mount_frame, &e);
  Read(pnh, "publish_every_n_steps", &c.publish_every_n_steps, &e);
  Read(pnh, "markers_every_n_steps", &c.markers_every_n_steps, &e);
  Read(pnh, "markers_height_colour", &c.markers_height_colour, &e);
  ReadNumbers(pnh, "marker_colour", 4, c.marker_colour.data(), &e);
  Read(pnh, "marker_occupied_thresh", &c.marker_occupied_thresh, &e);
  Read(pnh, "save_prefix", &c.save_prefix, &e);
  Read(pnh, "save_on_shutdown", &c.save_on_shutdown, &e);
  Read(pnh, "scan_queue_size", &c.scan_queue_size, &e);
  const ValidationErrors v = c.Validate();
  e.insert(e.end(), v.begin(), v.end());
  ThrowIfInvalid("mapping (" + pnh.getNamespace() + ")", e);
  return c;
}

ros_mapping::MapBuilderConfig ToMapBuilderConfig(const MappingNodeConfig& config) {
  ros_mapping::MapBuilderConfig b;
  b.resolution_m = config.resolution_m;
  b.margin_m = config.margin_m;
  b.grow_slack_m = config.grow_slack_m;
  b.grid = config.grid;
  if (!config.world_file.empty()) {
    world::WorldLoaderConfig loader;
    loader.grid_resolution_m = config.resolution_m;
    loader.grid_margin_m = config.margin_m;
    const world::WorldLoadResult r = world::LoadWorldFile(config.world_file, loader);
    if (!r.ok()) {
      ThrowIfInvalid("mapping world", r.errors.empty() ? ValidationErrors{config.world_file +
                                                                          ": could not be loaded"}
                                                       : r.errors);
    }
    b.bounds = world::WorldGridInfo(*r.world, config.resolution_m, config.margin_m);
  } else if (config.has_bounds) {
    b.bounds = mapping::OccupancyGrid::GridForBounds(config.bounds_min, config.bounds_max,
                                                     config.margin_m, config.resolution_m);
    if (b.bounds.width == 0) {
      ThrowIfInvalid("mapping", {"bounds_min/bounds_max with margin_m give a grid over the limit "
                                 "of " +
                                 std::to_string(mapping::OccupancyGrid::kMaxCells) + " cells"});
    }
  }
  return b;
}

}  // namespace entropy_explorer::ros_params
