#include "entropy_explorer/core/sim/fault_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::sim {
namespace {

// Step times are step * dt in floating point (600 * 0.1 = 60.00000000000001): compare with a
// tolerance far below any step.
constexpr double kTimeTolerance = 1e-9;

std::string Pt(const Vec2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

bool IsWindow(FaultKind kind) { return kind != FaultKind::kKidnap; }

void ValidateTimes(const Fault& f, const std::string& entry, ValidationErrors* errors) {
  if (f.kind == FaultKind::kKidnap) {
    if (!FiniteAtLeast(f.from_s, 0.0))
      errors->push_back(entry + ".at_s: " + Num(f.from_s) + " must be a finite time >= 0 s");
    return;
  }
  const bool from_ok = FiniteAtLeast(f.from_s, 0.0);
  const bool to_ok = FiniteAtLeast(f.to_s, 0.0);
  if (!from_ok)
    errors->push_back(entry + ".from_s: " + Num(f.from_s) + " must be a finite time >= 0 s");
  if (!to_ok) errors->push_back(entry + ".to_s: " + Num(f.to_s) + " must be a finite time >= 0 s");
  if (from_ok && to_ok && f.from_s > f.to_s) {
    errors->push_back(entry + ".from_s: " + Num(f.from_s) + " is after to_s " + Num(f.to_s) +
                      " (the window must not end before it starts)");
  }
}

void ValidateKidnapTarget(const Fault& f, const std::string& entry, const world::World& world,
                          double robot_radius_m, ValidationErrors* errors) {
  const std::string where = entry + ".to: " + Pt(f.to);
  if (!f.to.allFinite()) {
    errors->push_back(where + " is not a finite point");
    return;
  }
  const bool inside_boundary =
      f.to.x() > world.boundary_min.x() && f.to.y() > world.boundary_min.y() &&
      f.to.x() < world.boundary_max.x() && f.to.y() < world.boundary_max.y();
  if (!inside_boundary) {
    errors->push_back(where + " is outside the world's boundary [" + Pt(world.boundary_min) +
                      ", " + Pt(world.boundary_max) + "]");
    return;
  }
  if (!world.IsFree(f.to)) {
    errors->push_back(where + " is inside a wall (an obstacle or a solid image cell)");
    return;
  }
  const double clearance = world.DistanceToWalls(f.to);
  if (clearance < robot_radius_m) {
    errors->push_back(where + " is " + Num(clearance) + " m from the nearest wall, closer than " +
                      "the robot radius " + Num(robot_radius_m) + " m");
  }
}

void ValidateParameters(const Fault& f, const std::string& entry, ValidationErrors* errors) {
  switch (f.kind) {
    case FaultKind::kLidarDropout:
      if (!(std::isfinite(f.fraction) && f.fraction > 0.0 && f.fraction <= 1.0))
        errors->push_back(entry + ".fraction: " + Num(f.fraction) + " must be in (0, 1]");
      break;
    case FaultKind::kBeamNoise:
      if (!(std::isfinite(f.std_m) && f.std_m > 0.0))
        errors->push_back(entry + ".std_m: " + Num(f.std_m) + " must be finite and > 0 m");
      break;
    case FaultKind::kOdometryBias:
      if (!f.scale.allFinite())
        errors->push_back(entry + ".scale: " + Pt(f.scale) + " must be finite");
      if (!f.offset_mps.allFinite())
        errors->push_back(entry + ".offset_mps: " + Pt(f.offset_mps) + " must be finite");
      break;
    case FaultKind::kKidnap:
    case FaultKind::kBeaconBlackout:
      break;
  }
}

}  // namespace

std::string FaultKindName(FaultKind kind) {
  switch (kind) {
    case FaultKind::kKidnap:
      return "kidnap";
    case FaultKind::kBeaconBlackout:
      return "beacon_blackout";
    case FaultKind::kLidarDropout:
      return "lidar_dropout";
    case FaultKind::kOdometryBias:
      return "odometry_bias";
    case FaultKind::kBeamNoise:
      return "beam_noise";
  }
  return "unknown";
}

bool Fault::ActiveAt(double t_s) const {
  return IsWindow(kind) && from_s <= t_s + kTimeTolerance && t_s + kTimeTolerance < to_s;
}

ValidationErrors ValidateFault(const Fault& fault, std::size_t index, const world::World& world,
                               double robot_radius_m) {
  ValidationErrors errors;
  const std::string entry = "faults[" + std::to_string(index) + "]";
  ValidateTimes(fault, entry, &errors);
  ValidateParameters(fault, entry, &errors);
  if (fault.kind == FaultKind::kKidnap)
    ValidateKidnapTarget(fault, entry, world, robot_radius_m, &errors);
  return errors;
}

ValidationErrors ValidateFaults(const std::vector<Fault>& faults, const world::World& world,
                                double robot_radius_m) {
  ValidationErrors errors;
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const ValidationErrors e = ValidateFault(faults[i], i, world, robot_radius_m);
    errors.insert(errors.end(), e.begin(), e.end());
  }
  return errors;
}

std::vector<std::size_t> FaultSchedule::ActiveAt(double t_s) const {
  std::vector<std::size_t> active;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (faults_[i].ActiveAt(t_s)) active.push_back(i);
  }
  return active;
}

std::vector<std::size_t> FaultSchedule::KidnapsBetween(double previous_t_s, double t_s) const {
  std::vector<std::size_t> due;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    if (f.kind != FaultKind::kKidnap) continue;
    if (previous_t_s + kTimeTolerance < f.from_s && f.from_s <= t_s + kTimeTolerance) {
      due.push_back(i);
    }
  }
  return due;
}

bool FaultSchedule::BeaconsBlackedOut(double t_s) const {
  return std::any_of(faults_.begin(), faults_.end(), [t_s](const Fault& f) {
    return f.kind == FaultKind::kBeaconBlackout && f.ActiveAt(t_s);
  });
}

double FaultSchedule::DropoutFraction(double t_s) const {
  double fraction = 0.0;
  for (const Fault& f : faults_) {
    if (f.kind == FaultKind::kLidarDropout && f.ActiveAt(t_s))
      fraction = std::max(fraction, f.fraction);
  }
  return fraction;
}

double FaultSchedule::BeamNoiseStd(double t_s) const {
  double variance = 0.0;
  for (const Fault& f : faults_) {
    if (f.kind == FaultKind::kBeamNoise && f.ActiveAt(t_s)) variance += f.std_m * f.std_m;
  }
  return std::sqrt(variance);
}

Vec2 FaultSchedule::OdometryIncrement(double t_s, const Vec2& u_mps, double dt_s) const {
  Vec2 increment = u_mps * dt_s;
  for (const Fault& f : faults_) {
    if (f.kind != FaultKind::kOdometryBias || !f.ActiveAt(t_s)) continue;
    increment = Vec2(f.scale.cwiseProduct(increment) + f.offset_mps * dt_s);
  }
  return increment;
}

void AddBeamNoise(double std_m, const LidarConfig& lidar, std::mt19937_64& rng,
                  NormalSampler& normal, std::vector<float>* ranges) {
  for (float& range : *ranges) {
    const double noise = std_m * normal(rng);
    if (!std::isfinite(range)) continue;
    const double r = static_cast<double>(range) + noise;
    if (r < lidar.min_range_m) {
      range = -std::numeric_limits<float>::infinity();
    } else if (r > lidar.max_range_m) {
      range = static_cast<float>(lidar.max_range_m);
    } else {
      range = static_cast<float>(r);
    }
  }
}

void DropRays(double fraction, std::mt19937_64& rng, std::vector<float>* ranges) {
  const std::size_t n = ranges->size();
  const double share = std::clamp(fraction, 0.0, 1.0);
  const auto count = std::min<std::size_t>(
      n, static_cast<std::size_t>(std::ceil(share * static_cast<double>(n) - 1e-9)));
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t k = 0; k < count; ++k) {
    const auto pick = k + std::min(n - k - 1, static_cast<std::size_t>(
                                                  NormalSampler::Uniform(rng) *
                                                  static_cast<double>(n - k)));
    std::swap(order[k], order[pick]);
    (*ranges)[order[k]] = std::numeric_limits<float>::infinity();
  }
}

}  // namespace entropy_explorer::sim
