#include "entropy_explorer/core/control/scan_guard.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::control {

ValidationErrors ScanGuardConfig::Validate() const {
  ValidationErrors e;
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    e.push_back(Describe("scan_guard/resolution_m", resolution_m, "finite and > 0"));
  }
  if (!std::isfinite(radius_m) || radius_m <= 0.0) {
    e.push_back(Describe("scan_guard/radius_m", radius_m, "finite and > 0"));
  } else if (std::isfinite(resolution_m) && resolution_m > 0.0 &&
             radius_m / resolution_m > 2000.0) {
    e.push_back(Describe("scan_guard/radius_m", radius_m,
                         "at most 2000 cells of resolution_m (" + Num(resolution_m) + ")"));
  }
  if (!FiniteAtLeast(margin_m, 0.0)) {
    e.push_back(Describe("scan_guard/margin_m", margin_m, "finite and >= 0"));
  }
  if (horizon_steps < 1 || horizon_steps > 100) {
    e.push_back(Describe("scan_guard/horizon_steps", horizon_steps, "in [1, 100]"));
  }
  return e;
}

namespace {

// The guard of the scan: the map guard's with the scan's margin and horizon, without its speed
// limit unless asked (a limit that reaches the full speed at any clearance above zero).
SafetyConfig ScanSafety(const ScanGuardConfig& config, SafetyConfig safety) {
  safety.guard_margin_m = config.margin_m;
  safety.guard_horizon_steps = config.horizon_steps;
  if (!config.speed_limit) {
    safety.slow_clearance_m = 0.0;
    safety.full_speed_clearance_m = 1e-9;
  }
  return safety;
}

}  // namespace

ScanGuard::ScanGuard(const ScanGuardConfig& config, const SafetyConfig& safety)
    : config_(Validated(config, "ScanGuardConfig")), guard_(ScanSafety(config_, safety)) {
  const int half = static_cast<int>(std::ceil(config_.radius_m / config_.resolution_m));
  info_.resolution_m = config_.resolution_m;
  info_.width = 2 * half;
  info_.height = 2 * half;
  info_.origin = Vec2(-half * config_.resolution_m, -half * config_.resolution_m);
  mask_.assign(static_cast<std::size_t>(info_.NumCells()), 0);
}

bool ScanGuard::SetScan(const mapping::ScanView& scan) {
  has_scan_ = false;
  points_ = 0;
  if (!scan.origin.allFinite() || !std::isfinite(scan.angle_min_rad) ||
      !std::isfinite(scan.angle_increment_rad) || !std::isfinite(scan.range_min_m) ||
      !std::isfinite(scan.range_max_m) || scan.count < 0 || (scan.count > 0 && !scan.ranges)) {
    return false;
  }
  std::fill(mask_.begin(), mask_.end(), 0);
  mapping::ForEachReturn(scan, [&](int, const Vec2& end) {
    const Cell c = info_.WorldToCell(end);
    if (!info_.Contains(c)) return;
    std::uint8_t& m = mask_[info_.Index(c)];
    if (!m) ++points_;
    m = 1;
  });
  has_scan_ = clearance_.SetObstacles(info_, mask_);
  return has_scan_;
}

void ScanGuard::Clear() {
  has_scan_ = false;
  points_ = 0;
}

SafeCommand ScanGuard::Apply(const Vec2& command, double dt_s, double max_speed_mps) const {
  if (!config_.enabled || !has_scan_) {
    SafeCommand out;
    out.command = command;
    out.clearance_m = std::numeric_limits<double>::infinity();
    out.speed_limit_mps = max_speed_mps;
    return out;
  }
  return guard_.Apply(clearance_, Vec2::Zero(), command, dt_s, max_speed_mps);
}

}  // namespace entropy_explorer::control
