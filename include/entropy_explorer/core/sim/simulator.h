#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/sim/camera_model.h"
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
/// Three independent random streams (motion, lidar, camera), each a std::mt19937_64 seeded with
/// DeriveSeed(seed, "sim_motion" / "sim_lidar" / "sim_camera"), so e.g. scanning more often
/// does not change the trajectory. Same world, config and call sequence -> bit-identical run.
/// Not thread-safe.
class Simulator {
 public:
  /// Throws std::invalid_argument listing every Validate() error.
  Simulator(world::World world, const SimulatorConfig& config);

  /// Back to step 0 at world.start (true and odometry), counters cleared, streams restarted.
  void Reset();

  /// Advances one step with velocity command `command_mps` (map frame): true position moves by
  /// (u + w) dt with swept-disc collision; odometry moves by u dt (it knows neither noise nor
  /// collisions).
  StepResult Step(const Vec2& command_mps);

  std::int64_t step() const { return step_; }
  /// step * dt, seconds.
  double time_s() const { return static_cast<double>(step_) * config_.dt_s; }
  const Vec2& true_position() const { return true_position_; }
  const Vec2& odom_position() const { return odom_position_; }
  int collisions() const { return collisions_; }
  /// Length of the true path travelled so far, metres.
  double path_length_m() const { return path_length_m_; }

  /// Noisy LiDAR scan at the current true position (see LidarModel::Scan).
  void Scan(std::vector<float>* ranges);
  /// Noisy beacon observations at the current true position (see CameraModel::Observe).
  void ObserveBeacons(std::vector<Vec2>* relative);

  const world::World& world() const { return world_; }
  const SimulatorConfig& config() const { return config_; }
  /// The LiDAR's effective configuration (angle increment resolved, never 0).
  const LidarConfig& lidar() const { return lidar_.config(); }
  Mat2 camera_covariance() const { return camera_.Covariance(); }
  const SegmentIndex& index() const { return index_; }

 private:
  world::World world_;
  SimulatorConfig config_;
  SegmentIndex index_;
  LidarModel lidar_;
  CameraModel camera_;

  std::mt19937_64 motion_rng_;
  std::mt19937_64 lidar_rng_;
  std::mt19937_64 camera_rng_;
  NormalSampler motion_normal_;
  NormalSampler lidar_normal_;
  NormalSampler camera_normal_;

  std::int64_t step_ = 0;
  Vec2 true_position_ = Vec2::Zero();
  Vec2 odom_position_ = Vec2::Zero();
  int collisions_ = 0;
  double path_length_m_ = 0.0;
};

}  // namespace entropy_explorer::sim
