#include "entropy_explorer/ros/map_builder.h"

#include <sys/stat.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "entropy_explorer/core/mapping/map_io.h"

namespace entropy_explorer::ros_mapping {
namespace {

std::string Num(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace

ValidationErrors MapBuilderConfig::Validate() const {
  ValidationErrors e = grid.Validate();
  const bool bounded = bounds.width != 0 || bounds.height != 0;
  if (bounded && (bounds.width <= 0 || bounds.height <= 0 || !std::isfinite(bounds.resolution_m) ||
                  bounds.resolution_m <= 0.0 || !bounds.origin.allFinite())) {
    e.push_back("bounds: not a valid grid (" + std::to_string(bounds.width) + " x " +
                std::to_string(bounds.height) + " cells of " + Num(bounds.resolution_m) + " m)");
  }
  if (bounded && static_cast<double>(bounds.width) * bounds.height >
                     static_cast<double>(mapping::OccupancyGrid::kMaxCells)) {
    e.push_back("bounds: " + std::to_string(bounds.width) + " x " + std::to_string(bounds.height) +
                " cells exceeds the grid's limit of " +
                std::to_string(mapping::OccupancyGrid::kMaxCells));
  }
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    e.push_back("resolution_m must be > 0, got " + Num(resolution_m));
  }
  if (!(std::isfinite(margin_m) && margin_m >= 0.0)) {
    e.push_back("margin_m must be >= 0, got " + Num(margin_m));
  }
  if (!(std::isfinite(grow_slack_m) && grow_slack_m >= 0.0)) {
    e.push_back("grow_slack_m must be >= 0, got " + Num(grow_slack_m));
  }
  return e;
}

const char* ToString(IntegrateResult result) {
  switch (result) {
    case IntegrateResult::kIntegrated:
      return "integrated";
    case IntegrateResult::kInvalidScan:
      return "invalid scan (non-finite pose or angles, or bad range limits)";
    case IntegrateResult::kOriginOutsideGrid:
      return "laser origin outside the map's bounds";
    case IntegrateResult::kGridLimit:
      return "map would exceed the grid's cell limit";
  }
  return "unknown";
}

MapBuilder::MapBuilder(const MapBuilderConfig& config) : config_(config) {
  const ValidationErrors errors = config_.Validate();
  if (!errors.empty()) {
    std::string message = "invalid map builder configuration:";
    for (const std::string& e : errors) message += "\n  - " + e;
    throw std::invalid_argument(message);
  }
  if (config_.bounds.width > 0) {
    grid_ = std::make_unique<mapping::OccupancyGrid>(config_.bounds, config_.grid);
    mirror_ = std::make_unique<mapping::OctomapMirror>(*grid_);
  }
}

void ScanBounds(const mapping::ScanView& scan, Vec2* lo, Vec2* hi) {
  *lo = scan.origin;
  *hi = scan.origin;
  for (int i = 0; i < scan.count; ++i) {
    double r = scan.ranges[i];
    if (std::isnan(r) || r == -std::numeric_limits<double>::infinity()) continue;
    if (r >= scan.range_max_m) {
      r = scan.range_max_m;
    } else if (r < scan.range_min_m) {
      continue;
    }
    const double angle = scan.angle_min_rad + i * scan.angle_increment_rad;
    const Vec2 end = scan.origin + r * Vec2(std::cos(angle), std::sin(angle));
    *lo = lo->cwiseMin(end);
    *hi = hi->cwiseMax(end);
  }
}

bool MapBuilder::GrowFor(const mapping::ScanView& scan) {
  // The box of the ray endpoints as IntegrateScan computes them, so the grown grid holds every
  // endpoint cell and no ray is clipped.
  Vec2 lo, hi;
  ScanBounds(scan, &lo, &hi);
  const Vec2 margin = Vec2::Constant(config_.margin_m);
  if (!grid_) {
    const GridInfo info =
        mapping::OccupancyGrid::GridForBounds(lo, hi, config_.margin_m, config_.resolution_m);
    if (info.width == 0) return false;
    grid_ = std::make_unique<mapping::OccupancyGrid>(info, config_.grid);
    mirror_ = std::make_unique<mapping::OctomapMirror>(*grid_);
    return true;
  }
  const GridInfo before = grid_->info();
  if (!grid_->GrowToContain(lo - margin, hi + margin, config_.grow_slack_m)) return false;
  if (!(grid_->info() == before)) ++num_growths_;
  return true;
}

IntegrateResult MapBuilder::Integrate(const mapping::ScanView& scan,
                                      mapping::ScanIntegrationStats* stats) {
  // Checked here as well as in the grid: an unbounded builder must not grow for a bad scan.
  const bool valid = scan.origin.allFinite() && std::isfinite(scan.angle_min_rad) &&
                     std::isfinite(scan.angle_increment_rad) && std::isfinite(scan.range_min_m) &&
                     std::isfinite(scan.range_max_m) && scan.range_min_m >= 0.0 &&
                     scan.range_max_m > scan.range_min_m && scan.count >= 0 &&
                     (scan.count == 0 || scan.ranges != nullptr);
  if (!valid) return IntegrateResult::kInvalidScan;
  if (config_.bounds.width == 0 && !GrowFor(scan)) return IntegrateResult::kGridLimit;
  const mapping::ScanIntegrationStats s =
      grid_->IntegrateScan(scan, config_.mirror_every_scan ? &touched_ : nullptr);
  if (stats != nullptr) *stats = s;
  switch (s.status) {
    case mapping::ScanStatus::kInvalidScan:
      return IntegrateResult::kInvalidScan;
    case mapping::ScanStatus::kOriginOutsideGrid:
      return IntegrateResult::kOriginOutsideGrid;
    case mapping::ScanStatus::kOk:
      break;
  }
  if (config_.mirror_every_scan) {
    mirror_->Update(*grid_, touched_);
  } else {
    mirror_stale_ = true;
  }
  return IntegrateResult::kIntegrated;
}

const mapping::OctomapMirror* MapBuilder::mirror() {
  if (!grid_) return nullptr;
  if (mirror_stale_) {
    mirror_->UpdateAll(*grid_);
    mirror_stale_ = false;
  }
  return mirror_.get();
}

bool MapBuilder::Save(const std::string& prefix, std::vector<std::string>* files,
                      std::string* error) {
  if (prefix.empty()) return Fail(error, "no file prefix given");
  if (!grid_) return Fail(error, "no scan has been integrated yet: there is no map to save");
  const size_t slash = prefix.find_last_of('/');
  if (slash != std::string::npos) {
    const std::string dir = slash == 0 ? "/" : prefix.substr(0, slash);
    struct stat st {};
    if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
      return Fail(error, "directory '" + dir + "' of prefix '" + prefix + "' does not exist");
    }
  }
  std::string io_error;
  if (!mapping::SaveMapPgmYaml(*grid_, prefix, &io_error)) return Fail(error, io_error);
  const std::string bt_path = prefix + ".bt";
  if (!mirror()->WriteBinary(bt_path)) return Fail(error, bt_path + ": cannot write the OctoMap");
  if (files != nullptr) *files = {prefix + ".pgm", prefix + ".yaml", bt_path};
  return true;
}

}  // namespace entropy_explorer::ros_mapping
