#include "entropy_explorer/core/localization/recovery.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::localization {

const char* ToString(TrackingState state) {
  switch (state) {
    case TrackingState::kTracking:
      return "tracking";
    case TrackingState::kUncertain:
      return "uncertain";
    case TrackingState::kRecovering:
      return "recovering";
  }
  return "unknown";
}

ValidationErrors RecoveryConfig::Validate() const {
  ValidationErrors e;
  auto bad = [&e](const std::string& field, double value, const std::string& rule) {
    std::ostringstream out;
    out << "recovery." << field << " = " << value << ": " << rule;
    e.push_back(out.str());
  };
  if (!(alpha_slow > 0.0 && alpha_slow < 1.0)) bad("alpha_slow", alpha_slow, "must be in (0, 1)");
  if (!(alpha_fast > alpha_slow && alpha_fast <= 1.0))
    bad("alpha_fast", alpha_fast, "must be in (alpha_slow, 1]");
  if (!(uncertain_p > 0.0 && uncertain_p < 1.0))
    bad("uncertain_p", uncertain_p, "must be in (0, 1)");
  if (!(recover_p >= uncertain_p && recover_p < 1.0))
    bad("recover_p", recover_p, "must be in [uncertain_p, 1)");
  if (warmup_steps < 0) bad("warmup_steps", warmup_steps, "must be >= 0");
  if (scan_candidates < 0) bad("scan_candidates", scan_candidates, "must be >= 0");
  if (keep_candidates < 1) bad("keep_candidates", keep_candidates, "must be >= 1");
  if (!(std::isfinite(keep_within) && keep_within >= 0.0))
    bad("keep_within", keep_within, "must be >= 0");
  if (!(std::isfinite(min_gain) && min_gain >= 0.0)) bad("min_gain", min_gain, "must be >= 0");
  if (cooldown_steps < 0) bad("cooldown_steps", cooldown_steps, "must be >= 0");
  if (!(std::isfinite(injection_std_m) && injection_std_m >= 0.0))
    bad("injection_std_m", injection_std_m, "must be >= 0");
  if (!(std::isfinite(candidate_clearance_m) && candidate_clearance_m >= 0.0))
    bad("candidate_clearance_m", candidate_clearance_m, "must be >= 0");
  if (!(std::isfinite(near_radius_m) && near_radius_m >= 0.0))
    bad("near_radius_m", near_radius_m, "must be >= 0");
  if (near_candidates < 0) bad("near_candidates", near_candidates, "must be >= 0");
  if (!(std::isfinite(far_gain) && far_gain >= 0.0)) bad("far_gain", far_gain, "must be >= 0");
  if (far_confirm_steps < 0) bad("far_confirm_steps", far_confirm_steps, "must be >= 0");
  if (max_unjudged_steps < 0) bad("max_unjudged_steps", max_unjudged_steps, "must be >= 0");
  if (!(std::isfinite(see_through_margin_m) && see_through_margin_m >= 0.0))
    bad("see_through_margin_m", see_through_margin_m, "must be >= 0");
  if (!(std::isfinite(expected_beacon_range_m) && expected_beacon_range_m >= 0.0))
    bad("expected_beacon_range_m", expected_beacon_range_m, "must be >= 0");
  if (!(std::isfinite(expected_beacon_radius_m) && expected_beacon_radius_m > 0.0))
    bad("expected_beacon_radius_m", expected_beacon_radius_m, "must be > 0");
  if (expected_beacon_misses < 0)
    bad("expected_beacon_misses", expected_beacon_misses, "must be >= 0");
  return e;
}

AugmentedMcl::AugmentedMcl(const RecoveryConfig& config)
    : config_(Validated(config, "RecoveryConfig")) {}

void AugmentedMcl::Update(double log_likelihood_per_term) {
  if (!std::isfinite(log_likelihood_per_term)) return;
  unjudged_in_a_row_ = 0;
  const double w_avg = std::exp(log_likelihood_per_term);
  if (steps_ == 0) {
    w_slow_ = w_avg;
    w_fast_ = w_avg;
  } else {
    w_slow_ += config_.alpha_slow * (w_avg - w_slow_);
    w_fast_ += config_.alpha_fast * (w_avg - w_fast_);
  }
  ++steps_;
  const double p = InjectionProbability();
  state_ = !config_.enabled || p <= config_.uncertain_p ? TrackingState::kTracking
           : p <= config_.recover_p                     ? TrackingState::kUncertain
                                                        : TrackingState::kRecovering;
}

void AugmentedMcl::Unjudged() {
  ++unjudged_in_a_row_;
  if (config_.max_unjudged_steps > 0 && unjudged_in_a_row_ >= config_.max_unjudged_steps) {
    state_ = TrackingState::kTracking;
  }
}

double AugmentedMcl::StepProbability(double log_likelihood_per_term) const {
  if (steps_ <= config_.warmup_steps || !(w_slow_ > 0.0) ||
      !std::isfinite(log_likelihood_per_term)) {
    return 0.0;
  }
  return std::max(0.0, 1.0 - std::exp(log_likelihood_per_term) / w_slow_);
}

double AugmentedMcl::InjectionProbability() const {
  if (steps_ <= config_.warmup_steps || !(w_slow_ > 0.0)) return 0.0;
  return std::max(0.0, 1.0 - w_fast_ / w_slow_);
}

int UnseenBeacons(const RecoveryConfig& config, const LikelihoodField& field,
                  const BeaconSet& beacons, const std::vector<Vec2>& relative_observations,
                  const Vec2& position) {
  const double range = config.expected_beacon_range_m;
  const double radius = config.expected_beacon_radius_m;
  if (range <= 0.0 || config.expected_beacon_misses <= 0 || relative_observations.empty()) {
    return 0;
  }
  int unseen = 0;
  for (const BeaconEstimate& b : beacons) {
    if (!b.confirmed || (b.position - position).squaredNorm() > range * range) continue;
    bool seen = false;
    for (const Vec2& z : relative_observations) {
      if ((position + z - b.position).squaredNorm() <= radius * radius) {
        seen = true;
        break;
      }
    }
    if (!seen && field.LineOfSightKnownFree(position, b.position, 0.0)) ++unseen;
  }
  return unseen;
}

std::vector<Candidate> ProposePoses(const RecoveryConfig& config, const LikelihoodField& field,
                                    const BeamEndpoints& beams,
                                    const std::vector<Vec2>& relative_observations,
                                    const BeaconSet& beacons, const Mat2& camera_cov,
                                    double gate_chi2, const Vec2& current,
                                    double* current_log_likelihood, std::mt19937_64& rng,
                                    const std::vector<Vec2>& also_score) {
  // Only confirmed beacons: a tentative one may be the lost filter's own mistake.
  BeaconSet confirmed;
  for (const BeaconEstimate& b : beacons) {
    if (b.confirmed) confirmed.push_back(b);
  }
  std::vector<Vec2> positions = {current};  // scored with the candidates, then set apart
  positions.insert(positions.end(), also_score.begin(), also_score.end());
  for (const BeaconEstimate& b : confirmed) {
    for (const Vec2& z : relative_observations) positions.push_back(b.position - z);
  }
  if (field.Active() && (config.scan_candidates > 0 || config.near_candidates > 0)) {
    const std::vector<int> free = field.KnownFreeCells(config.candidate_clearance_m);
    const GridInfo& info = field.info();
    for (int k = 0; k < config.scan_candidates && !free.empty(); ++k) {
      const int index = free[rng() % free.size()];
      const Vec2 jitter(NormalSampler::Uniform(rng) - 0.5, NormalSampler::Uniform(rng) - 0.5);
      positions.push_back(info.CellCenter(info.CellOfIndex(index)) + info.resolution_m * jitter);
    }
    if (config.near_candidates > 0 && !free.empty()) {
      // Uniform in the disc (r = R sqrt(u)), on known free cells only: a draw inside a wall or
      // in unknown space is skipped, so a disc mostly in a wall yields fewer candidates.
      for (int k = 0; k < config.near_candidates; ++k) {
        const double r = config.near_radius_m * std::sqrt(NormalSampler::Uniform(rng));
        const double a = 2.0 * M_PI * NormalSampler::Uniform(rng);
        const Vec2 p = current + Vec2(r * std::cos(a), r * std::sin(a));
        if (field.KnownFreeAt(p, config.candidate_clearance_m)) positions.push_back(p);
      }
    }
  }
  const int n = static_cast<int>(positions.size());
  std::vector<double> x(n), y(n), ll(n, 0.0);
  std::vector<int> explained(n, 0);  // observations within the gate of a confirmed beacon
  for (int i = 0; i < n; ++i) {
    x[i] = positions[i].x();
    y[i] = positions[i].y();
  }
  if (field.Active() && beams.size() > 0) {
    field.LogLikelihoods(x.data(), y.data(), n, 0.0, nullptr, beams, ll.data());
  }
  if (!confirmed.empty()) {
    std::vector<Mat2> s_inv(confirmed.size());
    for (size_t j = 0; j < confirmed.size(); ++j) {
      s_inv[j] = (confirmed[j].covariance + camera_cov).inverse();
    }
    for (int i = 0; i < n; ++i) {
      for (const Vec2& z : relative_observations) {
        const Vec2 q = positions[i] + z;
        double best = gate_chi2;
        for (size_t j = 0; j < confirmed.size(); ++j) {
          const Vec2 d = q - confirmed[j].position;
          best = std::min(best, d.dot(s_inv[j] * d));
        }
        explained[i] += best < gate_chi2;
        ll[i] += -0.5 * best;
      }
    }
  }
  // A beacon a candidate should see but the camera did not costs what an observation no beacon
  // explains costs (one capped miss): more would favour places with no mapped beacon in view
  // (a building run jumped 45 m to such a place when two beacons near the estimate seemed
  // unseen).
  if (config.expected_beacon_range_m > 0.0 && config.expected_beacon_misses > 0 &&
      !confirmed.empty() && !relative_observations.empty() && field.Active()) {
    const double miss = -0.5 * gate_chi2;
    for (int i = 0; i < n; ++i) {
      ll[i] += miss * UnseenBeacons(config, field, confirmed, relative_observations, positions[i]);
    }
  }
  *current_log_likelihood = ll[0];
  const double near2 = config.near_radius_m * config.near_radius_m;
  std::vector<char> near(n);
  double best_near = ll[0];
  for (int i = 1; i < n; ++i) {
    near[i] = (positions[i] - current).squaredNorm() <= near2;
    if (near[i]) best_near = std::max(best_near, ll[i]);
  }
  std::vector<Candidate> out;
  out.reserve(n - 1);
  // A far candidate must also explain every beacon observation the estimate explains: beacons
  // are what tells look-alike rooms apart, and the LiDAR gain can outweigh a capped miss.
  for (int i = 1; i < n; ++i) {
    if (near[i] || (ll[i] >= best_near + config.far_gain && explained[i] >= explained[0])) {
      out.push_back(Candidate{positions[i], ll[i]});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.log_likelihood > b.log_likelihood;
  });
  return out;
}

}  // namespace entropy_explorer::localization
