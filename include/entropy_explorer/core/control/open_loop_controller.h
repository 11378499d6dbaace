#pragma once

#include <cstddef>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::control {

struct OpenLoopControllerConfig {
  double nominal_speed_mps = 1.0;  ///< speed along the path, m/s

  ValidationErrors Validate() const;
};

/// Open-loop path follower (SPEC section 6, the PD controller's alternative): drives segment i
/// of the path (waypoint i to i+1) in its direction at the nominal speed for |seg_i| / v seconds,
/// by elapsed time alone; the position argument is ignored. A step that straddles the end of a
/// segment commands the mean velocity over the step, so an ideal plant p' = u lands exactly on
/// every waypoint. Same interface as PdController.
///
/// Not thread-safe.
class OpenLoopController {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit OpenLoopController(const OpenLoopControllerConfig& config);

  /// Replaces the path (map frame, metres) and resets the clock. The robot is assumed to be at
  /// the first waypoint. Fewer than 2 waypoints means Done() at once. Non-finite waypoints are a
  /// broken contract (std::invalid_argument).
  void SetPath(const std::vector<Vec2>& waypoints);

  /// Velocity command, m/s, for the next `dt_s` seconds; zero when Done(). A dt_s that is not
  /// finite or not positive gives zero and does not advance the clock.
  Vec2 Compute(const Vec2& position, double dt_s);

  /// True once the elapsed time reaches sum(|seg_i|) / v.
  bool Done() const { return index_ >= waypoints_.size(); }
  /// Index of the waypoint the current segment ends at; equals the path size when Done().
  std::size_t waypoint_index() const { return index_; }
  double elapsed_s() const { return elapsed_s_; }
  const OpenLoopControllerConfig& config() const { return config_; }

 private:
  /// Point on the path reached after `t` seconds at the nominal speed.
  Vec2 PositionAt(double t) const;
  /// Index of the waypoint that ends the segment being driven at time `t`.
  std::size_t IndexAt(double t) const;

  OpenLoopControllerConfig config_;
  std::vector<Vec2> waypoints_;
  std::vector<double> arrival_s_;  ///< time at which waypoint i is reached
  std::size_t index_ = 0;
  double elapsed_s_ = 0.0;
};

}  // namespace entropy_explorer::control
