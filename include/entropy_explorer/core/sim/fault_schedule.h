#pragma once

#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/sim/lidar_model.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::sim {

enum class FaultKind {
  kKidnap,          ///< the true robot is teleported; odometry is not told
  kBeaconBlackout,  ///< the camera sees no beacon
  kLidarDropout,    ///< a share of the LiDAR's rays return nothing (+Inf)
  kOdometryBias,    ///< odometry integrates scale * u * dt + offset * dt instead of u * dt
  kBeamNoise,       ///< extra Gaussian noise on every LiDAR range
};

/// The name used in fault files, simulator/status and the results ("kidnap", "beacon_blackout",
/// "lidar_dropout", "odometry_bias", "beam_noise").
std::string FaultKindName(FaultKind kind);

/// One injected fault. Times are sim seconds since step 0. A window fault acts at the steps
/// whose time t satisfies from_s <= t < to_s (within 1e-9 s); a kidnap has from_s = to_s = at_s
/// and acts once, at the first step whose time reaches at_s. Only the fields of its kind are
/// used.
struct Fault {
  FaultKind kind = FaultKind::kBeaconBlackout;
  double from_s = 0.0;
  double to_s = 0.0;
  /// kidnap: where the true robot is put, map frame, metres.
  Vec2 to = Vec2::Zero();
  /// lidar_dropout: share of the rays lost, in (0, 1].
  double fraction = 1.0;
  /// odometry_bias: per-axis factor on the commanded velocity (map axes).
  Vec2 scale = Vec2::Ones();
  /// odometry_bias: velocity added to the odometry, m/s (map axes).
  Vec2 offset_mps = Vec2::Zero();
  /// beam_noise: standard deviation of the extra range noise, metres, > 0.
  double std_m = 0.0;

  /// True when this window fault acts at time t_s (false for a kidnap).
  bool ActiveAt(double t_s) const;
};

/// Every problem of `faults`, each message "faults[<i>].<key>: <reason>": a negative or
/// non-finite time, from_s > to_s, a fraction outside (0, 1], std_m <= 0, a non-finite scale or
/// offset, and a kidnap target that is outside the world's boundary, inside a wall, or closer
/// than `robot_radius_m` to one. Empty means valid.
ValidationErrors ValidateFaults(const std::vector<Fault>& faults, const world::World& world,
                                double robot_radius_m);

/// The problems of one fault, named as entry `index` of a list (see ValidateFaults).
ValidationErrors ValidateFault(const Fault& fault, std::size_t index, const world::World& world,
                               double robot_radius_m);

/// The faults of a run, in file order, and what each does at a given time. The effects that
/// need randomness (ray dropout, beam noise) take the caller's stream, so the simulator draws
/// them from its own "faults" stream (DeriveSeed(seed, "faults")) and its other streams are the
/// same with and without faults. Immutable after construction; thread-safe.
class FaultSchedule {
 public:
  FaultSchedule() = default;
  /// Does not validate: see ValidateFaults (the loader and the simulator call it).
  explicit FaultSchedule(std::vector<Fault> faults) : faults_(std::move(faults)) {}

  const std::vector<Fault>& faults() const { return faults_; }
  bool empty() const { return faults_.empty(); }

  /// Indices of the window faults active at t_s, in file order.
  std::vector<std::size_t> ActiveAt(double t_s) const;
  /// Indices of the kidnaps that act at a step of time t_s whose previous step had time
  /// previous_t_s (previous_t_s < at_s <= t_s, within 1e-9 s). For step 0 pass previous_t_s < 0,
  /// so a kidnap at 0 s acts at step 0.
  std::vector<std::size_t> KidnapsBetween(double previous_t_s, double t_s) const;

  /// A beacon_blackout is active at t_s.
  bool BeaconsBlackedOut(double t_s) const;
  /// The largest fraction of the lidar_dropouts active at t_s, 0 when none.
  double DropoutFraction(double t_s) const;
  /// Standard deviation of the extra range noise at t_s: the root sum of squares of the active
  /// beam_noise entries' std_m, 0 when none.
  double BeamNoiseStd(double t_s) const;
  /// The odometry's displacement for command `u_mps` over the step [t_s, t_s + dt_s): u * dt
  /// with every odometry_bias active at t_s applied in file order (scale, then offset).
  Vec2 OdometryIncrement(double t_s, const Vec2& u_mps, double dt_s) const;

 private:
  std::vector<Fault> faults_;
};

/// Adds N(0, std_m^2) to every finite range of `ranges`, then clamps as LidarModel::Scan does
/// (below min_range -> -Inf, above max_range -> max_range). Draws one normal sample per ray,
/// also for +-Inf rays, so the stream does not depend on the geometry.
void AddBeamNoise(double std_m, const LidarConfig& lidar, std::mt19937_64& rng,
                  NormalSampler& normal, std::vector<float>* ranges);

/// Sets ceil(fraction * n) of the n rays of `ranges` to +Inf (no return, REP 117), a uniformly
/// random subset drawn from `rng` (partial Fisher-Yates, platform-independent draws).
/// `fraction` is clamped to [0, 1].
void DropRays(double fraction, std::mt19937_64& rng, std::vector<float>* ranges);

}  // namespace entropy_explorer::sim
