#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/localization/beacon.h"
#include "entropy_explorer/core/localization/likelihood_field.h"

namespace entropy_explorer::localization {

/// What the filter believes about itself (`localization/status`).
enum class TrackingState {
  kTracking,    ///< measurements fit as well as they have on average
  kUncertain,   ///< they fit clearly worse: the maps are not extended, nothing injected yet
  kRecovering,  ///< they fit much worse: particles are injected at poses the observations propose
};
const char* ToString(TrackingState state);

/// Augmented MCL (Probabilistic Robotics 8.3.5; amcl's recovery_alpha_slow / _fast).
struct RecoveryConfig {
  bool enabled = true;
  double alpha_slow = 0.001;
  double alpha_fast = 0.1;
  /// p = max(0, 1 - w_fast / w_slow). Above uncertain_p the state is kUncertain; above
  /// recover_p it is kRecovering and p * N particles are injected per step.
  double uncertain_p = 0.3;
  double recover_p = 0.5;
  /// Steps after construction (or a recovery) before the averages may raise an alarm: w_slow
  /// needs time to learn what fitting looks like.
  int warmup_steps = 50;
  /// Candidate poses scored per recovering step: every (mapped beacon - observation) pair plus
  /// this many known-free cells of the LiDAR map drawn at random.
  int scan_candidates = 2000;
  /// Injected particles are drawn around the best `keep_candidates` candidates (only those
  /// within `keep_within` log-likelihood of the best) with this spread.
  int keep_candidates = 20;
  double keep_within = 3.0;
  /// A candidate must fit the observations better than the current estimate by this much
  /// (log-likelihood): a fit that is poor everywhere (new ground, a worn map) injects nothing.
  double min_gain = 5.0;
  /// Steps after an injection before the next one: the filter gets to weigh what it was given.
  int cooldown_steps = 10;
  double injection_std_m = 0.1;
  /// Candidate cells must be this far from mapped obstacles (the robot's radius), metres.
  double candidate_clearance_m = 0.1;
  /// Near before far: near_candidates more positions are drawn uniformly within near_radius_m of
  /// the estimate, and a candidate farther than near_radius_m is kept only when it fits better
  /// than the estimate and every near candidate by far_gain (log-likelihood). A filter that drifted
  /// is pulled back nearby instead of jumping to an equally good fit in a room that looks the
  /// same (a building of identical rooms); a kidnapped one, whose near candidates all fit badly,
  /// still jumps. 0 candidates and far_gain 0 = no preference.
  double near_radius_m = 2.0;
  int near_candidates = 200;
  double far_gain = 5.0;
  /// A far candidate must keep beating every near one by far_gain over this many steps (the
  /// place it proposes re-scored at every attempt, moved with the estimate) before particles go
  /// there; until then only near candidates are injected. A look-alike room can fit one scan
  /// better than a worn patch of the filter's own map (a building run jumped 22 m from an
  /// estimate 0.3 m off, and mapped there for 700 s); a kidnap's far fit keeps winning.
  /// 0 = at once.
  int far_confirm_steps = 20;
  /// A state other than kTracking returns to kTracking after this many steps in a row whose fit
  /// could not be judged (Unjudged: too few beams on known cells). While uncertain the maps are
  /// not extended, so on new ground nothing would ever be judged again and the verdict would
  /// hold for good (a building run stayed uncertain for 838 s at 0.04 m error, drifting on
  /// odometry into unmapped rooms). 0 = the state waits for a judged step.
  int max_unjudged_steps = 10;
  /// The alarm also judges the beams whose endpoint, at the estimate, lies on unknown ground:
  /// one whose ray from the estimate passes through a mapped obstacle more than this before its
  /// endpoint (it would have seen through a wall) counts as a miss. The margin spares the wall
  /// a beam really ended in (noise, the wall's thickness), metres; 0 = off.
  double see_through_margin_m = 0.3;
  /// An expected beacon that is not seen says the estimate is wrong: a confirmed beacon within
  /// expected_beacon_range_m of a pose, whose line of sight from the pose to it crosses only
  /// known free cells of the LiDAR map, while no observation of the step lies within
  /// expected_beacon_radius_m of it, is unseen. Each counts as expected_beacon_misses misses in
  /// the alarm (as many beams seen through a wall), and as one capped beacon miss
  /// (-0.5 gate_chi2, what an observation no beacon explains costs) in a recovery candidate's
  /// score. Steps without any observation are not judged so (the camera may be blind). Keep
  /// the range below the camera's (the simulator's camera/range_m, 10 m). A kidnapped filter
  /// that jumped along a corridor to a place whose walls fit as well is told apart by the
  /// beacons it should see there. 0 (range or misses) = off.
  double expected_beacon_range_m = 9.5;
  double expected_beacon_radius_m = 1.0;
  int expected_beacon_misses = 5;
  ValidationErrors Validate() const;
};

/// Confirmed beacons of `beacons` that a camera at `position` should see but did not
/// (RecoveryConfig::expected_beacon_range_m, see there); 0 when `relative_observations` is empty
/// or the rule is off.
int UnseenBeacons(const RecoveryConfig& config, const LikelihoodField& field,
                  const BeaconSet& beacons, const std::vector<Vec2>& relative_observations,
                  const Vec2& position);

/// The short- and long-term averages of the per-term measurement likelihood and the state they
/// imply. Not thread-safe.
class AugmentedMcl {
 public:
  explicit AugmentedMcl(const RecoveryConfig& config);
  /// One correction's average log-likelihood per measurement term (log of the weighted mean
  /// likelihood divided by the number of informative terms). NaN: nothing was measured, the
  /// averages and state stay.
  void Update(double log_likelihood_per_term);
  /// A step with a measurement whose fit cannot be judged (new ground): after
  /// max_unjudged_steps of these in a row the state returns to kTracking (the averages stay).
  void Unjudged();
  /// p = max(0, 1 - w_fast / w_slow), 0 during warm-up.
  double InjectionProbability() const;
  /// The same for one step's fit alone: max(0, 1 - exp(log_likelihood_per_term) / w_slow), 0
  /// during warm-up or for NaN. Slam maps no step whose value exceeds uncertain_p.
  double StepProbability(double log_likelihood_per_term) const;
  TrackingState state() const { return state_; }
  double w_slow() const { return w_slow_; }
  double w_fast() const { return w_fast_; }

 private:
  RecoveryConfig config_;
  double w_slow_ = 0.0;
  double w_fast_ = 0.0;
  int steps_ = 0;
  int unjudged_in_a_row_ = 0;
  TrackingState state_ = TrackingState::kTracking;
};

/// Candidate robot positions consistent with the current observations, best first, each with
/// its log-likelihood: positions b - z for every confirmed beacon b and observation z, and random
/// known-free cells of `field` (clearance from mapped obstacles >= candidate_clearance_m),
/// scored by the LiDAR field (when active) plus the beacon observations (each matched to its
/// nearest beacon, -0.5 d^T S^-1 d with S = P_b + camera_cov, capped at -0.5 gate_chi2).
struct Candidate {
  Vec2 position;
  double log_likelihood;
};
/// `current` is scored the same way into `current_log_likelihood` (not a candidate). Candidates
/// farther than near_radius_m from `current` that do not beat it and the best near one by
/// far_gain, or that explain fewer beacon observations (within gate_chi2 of a confirmed
/// beacon) than `current` does, are dropped. `also_score` are positions scored as candidates
/// too (a far hypothesis being confirmed).
std::vector<Candidate> ProposePoses(const RecoveryConfig& config, const LikelihoodField& field,
                                    const BeamEndpoints& beams,
                                    const std::vector<Vec2>& relative_observations,
                                    const BeaconSet& beacons, const Mat2& camera_cov,
                                    double gate_chi2, const Vec2& current,
                                    double* current_log_likelihood, std::mt19937_64& rng,
                                    const std::vector<Vec2>& also_score = {});

}  // namespace entropy_explorer::localization
