#include "entropy_explorer/core/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::sim {
namespace {

const SimulatorConfig& CheckedConfig(const SimulatorConfig& config) {
  ThrowIfErrors(config.Validate(), "invalid SimulatorConfig:");
  return config;
}

FaultSchedule CheckedFaults(FaultSchedule faults, const world::World& world,
                            const SimulatorConfig& config) {
  ThrowIfErrors(ValidateFaults(faults.faults(), world, config.robot_radius_m),
                "invalid fault schedule:");
  return faults;
}

}  // namespace

ValidationErrors SimulatorConfig::Validate() const {
  ValidationErrors errors;
  if (!std::isfinite(dt_s) || dt_s <= 0.0)
    errors.push_back("dt_s must be > 0 and finite, got " + Num(dt_s));
  if (!std::isfinite(control_noise_std_mps) || control_noise_std_mps < 0.0) {
    errors.push_back("control_noise_std_mps must be >= 0 and finite, got " +
                     Num(control_noise_std_mps));
  }
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0.0) {
    errors.push_back("robot_radius_m must be >= 0 and finite, got " + Num(robot_radius_m));
  }
  if (!std::isfinite(max_command_speed_mps) || max_command_speed_mps <= 0.0) {
    errors.push_back("max_command_speed_mps must be > 0 and finite, got " +
                     Num(max_command_speed_mps));
  }
  for (const std::string& e : lidar.Validate()) errors.push_back("lidar." + e);
  for (const std::string& e : camera.Validate()) errors.push_back("camera." + e);
  return errors;
}

Simulator::Simulator(world::World world, const SimulatorConfig& config, FaultSchedule faults)
    : world_(std::move(world)),
      config_(CheckedConfig(config)),
      index_(world_.WallSegments()),
      lidar_(config_.lidar),
      camera_(config_.camera),
      faults_(CheckedFaults(std::move(faults), world_, config_)) {
  Reset();
}

void Simulator::Reset() {
  motion_rng_.seed(DeriveSeed(config_.seed, "sim_motion"));
  lidar_rng_.seed(DeriveSeed(config_.seed, "sim_lidar"));
  camera_rng_.seed(DeriveSeed(config_.seed, "sim_camera"));
  motion_normal_ = NormalSampler();
  lidar_normal_ = NormalSampler();
  camera_normal_ = NormalSampler();
  faults_rng_.seed(DeriveSeed(config_.seed, "faults"));
  faults_normal_ = NormalSampler();
  step_ = 0;
  true_position_ = world_.start;
  odom_position_ = world_.start;
  collisions_ = 0;
  path_length_m_ = 0.0;
  kidnaps_ = 0;
  EnterStep(-1.0);
}

void Simulator::EnterStep(double previous_time_s) {
  const double now = time_s();
  active_faults_ = faults_.ActiveAt(now);
  const std::vector<std::size_t> kidnaps = faults_.KidnapsBetween(previous_time_s, now);
  for (const std::size_t i : kidnaps) {
    true_position_ = faults_.faults()[i].to;
    ++kidnaps_;
  }
  if (kidnaps.empty()) return;
  active_faults_.insert(active_faults_.end(), kidnaps.begin(), kidnaps.end());
  std::sort(active_faults_.begin(), active_faults_.end());
}

StepResult Simulator::Step(const Vec2& command_mps) {
  StepResult result;
  Vec2 u = command_mps;
  if (!u.allFinite() || u.norm() > config_.max_command_speed_mps) {
    u.setZero();
    result.command_rejected = true;
  }
  const double wx = motion_normal_(motion_rng_);
  const double wy = motion_normal_(motion_rng_);
  const Vec2 w = config_.control_noise_std_mps * Vec2(wx, wy);
  const Vec2 target = true_position_ + (u + w) * config_.dt_s;
  const double t = index_.SweepDisc(true_position_, target, config_.robot_radius_m);
  const Vec2 next = t < 1.0 ? Vec2(true_position_ + t * (target - true_position_)) : target;
  if (t < 1.0) {
    result.collided = true;
    ++collisions_;
  }
  path_length_m_ += (next - true_position_).norm();
  true_position_ = next;
  const double previous_time_s = time_s();
  odom_position_ += faults_.OdometryIncrement(previous_time_s, u, config_.dt_s);
  ++step_;
  EnterStep(previous_time_s);
  return result;
}

void Simulator::Scan(std::vector<float>* ranges) {
  lidar_.Scan(index_, true_position_, lidar_rng_, lidar_normal_, ranges);
  const double noise_std_m = faults_.BeamNoiseStd(time_s());
  if (noise_std_m > 0.0) {
    AddBeamNoise(noise_std_m, lidar_.config(), faults_rng_, faults_normal_, ranges);
  }
  const double dropout = faults_.DropoutFraction(time_s());
  if (dropout > 0.0) DropRays(dropout, faults_rng_, ranges);
}

void Simulator::ObserveBeacons(std::vector<Vec2>* relative) {
  camera_.Observe(index_, world_.beacons, true_position_, camera_rng_, camera_normal_, relative);
  if (faults_.BeaconsBlackedOut(time_s())) relative->clear();
}

}  // namespace entropy_explorer::sim
