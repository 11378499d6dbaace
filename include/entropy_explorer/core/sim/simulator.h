#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/sim/camera_model.h"
#include "entropy_explorer/core/sim/fault_schedule.h"
#include "entropy_explorer/core/sim/lidar_model.h"
#include "entropy_explorer/core/sim/segment_index.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::sim {

struct SimulatorConfig {
  /// Simulation step, seconds.
  double dt_s = 0.1;
  /// Standard deviation of each component of the velocity noise w, m/s.
  double control_noise_std_mps = 0.1;
  /// Radius of the robot's collision disc, metres.
  double robot_radius_m = 0.1;
  /// Commands faster than this are rejected (callers should reject them first and warn).
  double max_command_speed_mps = 5.0;
  LidarConfig lidar;
  CameraConfig camera;
  /// Master seed; the motion, LiDAR and camera streams are derived from it (DeriveSeed).
  std::uint64_t seed = 0;

  /// Every problem found, including the lidar's and camera's (prefixed "lidar." / "camera.").
  ValidationErrors Validate() const;
};

struct StepResult {
  /// The swept disc met a wall; the robot stopped just short of first contact.
  bool collided = false;
  /// The command was non-finite or faster than max_command_speed_mps and was replaced by zero
  /// (the step still happens, with noise).
  bool command_rejected = false;
};

/// First-order holonomic plant with control noise, swept-disc collisions, LiDAR and camera
/// (SPEC section 6): p[k+1] = p[k] + (u[k] + w[k]) dt, w ~ N(0, sigma_u^2 I).
/// Independent random streams (motion, lidar, camera, faults), each a std::mt19937_64 seeded
/// with DeriveSeed(seed, "sim_motion" / "sim_lidar" / "sim_camera" / "faults"), so e.g.
/// scanning more often does not change the trajectory, and a run with faults draws the same
/// motion and sensor noise as one without. Same world, config, faults and call sequence ->
/// bit-identical run. Not thread-safe.
///
/// Faults (see FaultSchedule) act by the time of the current step: a kidnap puts the true
/// position at its target when a step reaches at_s (not counted as path or collision; odometry
/// is not told), an odometry_bias changes the odometry's increment of the steps that start in
/// its window, and beacon_blackout, lidar_dropout and beam_noise change what ObserveBeacons()
/// and Scan() return at the steps in their windows.
class Simulator {
 public:
  /// Throws std::invalid_argument listing every Validate() error and every ValidateFaults()
  /// error of `faults` against this world and robot radius.
  Simulator(world::World world, const SimulatorConfig& config, FaultSchedule faults = {});

  /// Back to step 0 at world.start (true and odometry), counters cleared, streams restarted
  /// (a kidnap at 0 s acts again).
  void Reset();

  /// Advances one step with velocity command `command_mps` (map frame): true position moves by
  /// (u + w) dt with swept-disc collision; odometry moves by u dt (it knows neither noise nor
  /// collisions) or as an active odometry_bias says; then any kidnap due at the new step.
  StepResult Step(const Vec2& command_mps);

  std::int64_t step() const { return step_; }
  /// step * dt, seconds.
  double time_s() const { return static_cast<double>(step_) * config_.dt_s; }
  const Vec2& true_position() const { return true_position_; }
  const Vec2& odom_position() const { return odom_position_; }
  int collisions() const { return collisions_; }
  /// Length of the true path travelled so far, metres (kidnaps do not count).
  double path_length_m() const { return path_length_m_; }
  /// Kidnaps applied so far.
  int kidnaps() const { return kidnaps_; }
  const FaultSchedule& faults() const { return faults_; }
  /// Indices into faults().faults() of the faults acting at the current step, in file order:
  /// the window faults active at time_s() and the kidnaps applied on reaching this step.
  const std::vector<std::size_t>& active_faults() const { return active_faults_; }

  /// Noisy LiDAR scan at the current true position (see LidarModel::Scan), then the active
  /// beam_noise (AddBeamNoise) and lidar_dropout (DropRays), drawn from the faults stream.
  void Scan(std::vector<float>* ranges);
  /// Noisy beacon observations at the current true position (see CameraModel::Observe); none
  /// during a beacon_blackout (the camera stream advances as without it).
  void ObserveBeacons(std::vector<Vec2>* relative);

  const world::World& world() const { return world_; }
  const SimulatorConfig& config() const { return config_; }
  /// The LiDAR's effective configuration (angle increment resolved, never 0).
  const LidarConfig& lidar() const { return lidar_.config(); }
  Mat2 camera_covariance() const { return camera_.Covariance(); }
  const SegmentIndex& index() const { return index_; }

 private:
  // Applies the kidnaps due between the previous step's time and now; updates active_faults_.
  void EnterStep(double previous_time_s);

  world::World world_;
  SimulatorConfig config_;
  SegmentIndex index_;
  LidarModel lidar_;
  CameraModel camera_;
  FaultSchedule faults_;

  std::mt19937_64 motion_rng_;
  std::mt19937_64 lidar_rng_;
  std::mt19937_64 camera_rng_;
  NormalSampler motion_normal_;
  NormalSampler lidar_normal_;
  NormalSampler camera_normal_;
  std::mt19937_64 faults_rng_;
  NormalSampler faults_normal_;

  std::int64_t step_ = 0;
  Vec2 true_position_ = Vec2::Zero();
  Vec2 odom_position_ = Vec2::Zero();
  int collisions_ = 0;
  double path_length_m_ = 0.0;
  int kidnaps_ = 0;
  std::vector<std::size_t> active_faults_;
};

}  // namespace entropy_explorer::sim
