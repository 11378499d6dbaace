#pragma once

#include <cstdint>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::control {

struct RecoveryHoldConfig {
  /// Command zero while the localization is `recovering` (false: drive on). Off by default: it
  /// trades recoveries of the default mapper for fewer collisions (README).
  bool enabled = false;
  /// Longest hold of one loss of track, s of sim time: an episode starts at the first
  /// `recovering` step after `tracking` and ends at the next `tracking` step; past this budget
  /// the robot drives again (new views can help a filter that cannot recover where it stands).
  /// 0 = no limit.
  double max_hold_s = 15.0;

  /// Every problem, each naming its parameter ("recovery_hold/max_hold_s = ...").
  ValidationErrors Validate() const;
};

/// Whether a step's command must be zero because the robot's estimate is being recovered. The
/// estimate is wrong while the filter recovers (a kidnap, or a drift the alarm caught), and so is
/// every command steered by it: the kidnapped robot of a FastSLAM run drove into walls 5-16 times
/// while lost. Holding still costs time, and a filter that stands sees one view only, which
/// can make its recovery slower. Not thread-safe.
class RecoveryHold {
 public:
  /// Throws std::invalid_argument listing every problem when `config` is invalid.
  explicit RecoveryHold(const RecoveryHoldConfig& config);

  /// One step of `dt_s` (sim time) in the localization's state `recovering` / `tracking` (a step
  /// that is neither, `uncertain`, continues the episode without holding). Returns true when
  /// the step's command must be zero.
  bool Step(bool recovering, bool tracking, double dt_s);

  /// The last Step()'s answer.
  bool holding() const { return holding_; }
  /// Steps held since construction, and episodes (losses of track) seen.
  std::uint64_t held_steps() const { return held_steps_; }
  std::uint64_t episodes() const { return episodes_; }
  /// Sim time held in the current episode, s.
  double episode_held_s() const { return episode_held_s_; }
  const RecoveryHoldConfig& config() const { return config_; }

 private:
  RecoveryHoldConfig config_;
  bool in_episode_ = false;
  bool holding_ = false;
  double episode_held_s_ = 0.0;
  std::uint64_t held_steps_ = 0;
  std::uint64_t episodes_ = 0;
};

}  // namespace entropy_explorer::control
