#include "entropy_explorer/core/localization/slam.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::localization {

LikelihoodFieldConfig OwnMapLikelihoodField() {
  LikelihoodFieldConfig c;
  c.beams = 60;
  c.sigma_hit_m = 0.09;
  c.obstacle_hits = 2;
  c.unknown_distance_m = 0.09;
  c.frontier_radius_m = 0.15;
  c.fill_ray_gaps = true;
  return c;
}

const char* ToString(Sensors sensors) {
  switch (sensors) {
    case Sensors::kBeacons:
      return "beacons";
    case Sensors::kLidar:
      return "lidar";
    case Sensors::kBoth:
      return "both";
  }
  return "unknown";
}

std::optional<Sensors> ParseSensors(const std::string& name) {
  for (Sensors s : {Sensors::kBeacons, Sensors::kLidar, Sensors::kBoth}) {
    if (name == ToString(s)) return s;
  }
  return std::nullopt;
}

ValidationErrors SlamConfig::Validate() const {
  ValidationErrors errors = pf.Validate();
  for (const std::string& e : mapper.Validate()) errors.push_back(e);
  for (const std::string& e : lidar.Validate()) errors.push_back(e);
  for (const std::string& e : lidar_map.Validate()) errors.push_back("lidar_map: " + e);
  for (const std::string& e : recovery.Validate()) errors.push_back(e);
  if (!(std::isfinite(lidar_map_resolution_m) && lidar_map_resolution_m >= 0.01 &&
        lidar_map_resolution_m <= 1.0)) {
    errors.push_back("lidar_map_resolution_m = " + std::to_string(lidar_map_resolution_m) +
                     ": must be in [0.01, 1]");
  }
  if (!(std::isfinite(recovery_gate_chi2) && recovery_gate_chi2 > 0.0)) {
    errors.push_back("recovery_gate_chi2 = " + std::to_string(recovery_gate_chi2) +
                     ": must be > 0");
  }
  if (sensors != Sensors::kBeacons && sensors != Sensors::kLidar && sensors != Sensors::kBoth) {
    errors.push_back("sensors: must be beacons, lidar or both");
  }
  return errors;
}

const char* ToString(StepStatus status) {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kNonFiniteOdometry:
      return "non-finite odometry displacement";
    case StepStatus::kNonFiniteObservation:
      return "non-finite beacon observation";
    case StepStatus::kInvalidCameraCovariance:
      return "camera covariance not finite, symmetric and positive definite";
  }
  return "unknown";
}

Slam::Slam(const SlamConfig& config, const Vec2& start)
    : config_(Validated(config, "SlamConfig")),
      field_(config.lidar),
      mcl_(config.recovery),
      recovery_rng_(DeriveSeed(config.pf.seed, "recovery")) {
  if (!start.allFinite()) throw std::invalid_argument("Slam: non-finite start position");
  if (config.mapper.type == BeaconMapperType::kFastSlam) {
    fastslam_ = std::make_unique<FastSlam>(config.pf, config.mapper);
    fastslam_->Initialize(start);
  } else {
    pf_ = std::make_unique<ParticleFilter>(config.pf);
    pf_->Initialize(start);
    mapper_ = MakeBeaconMapper(config.mapper);
  }
}

StepStatus Slam::Step(const Vec2& odom_displacement_m,
                      const std::vector<Vec2>& relative_observations, const Mat2& camera_cov,
                      const mapping::ScanView* scan) {
  StepStatus status = StepStatus::kOk;
  if (!odom_displacement_m.allFinite()) {
    status = StepStatus::kNonFiniteOdometry;
  } else if (!IsValidCovariance(camera_cov)) {
    status = StepStatus::kInvalidCameraCovariance;
  } else {
    for (const Vec2& z : relative_observations) {
      if (!z.allFinite()) status = StepStatus::kNonFiniteObservation;
    }
  }
  if (status != StepStatus::kOk) {
    ++stats_.rejected_steps;
    return status;
  }

  CorrectionStats c;
  {
    // FastSLAM (the whole filter, its particles carrying their own landmarks) and the particle
    // filter with a beacon mapper share the LiDAR, the alarm and the recovery: the likelihood
    // field on the filter's own map, shared by every particle and drawn at the estimate.
    ParticleFilter& pf = fastslam_ ? fastslam_->mutable_particles() : *pf_;
    const bool lidar = scan != nullptr && config_.sensors != Sensors::kBeacons;
    const BeamEndpoints beams = lidar ? SelectBeams(*scan, config_.lidar.beams) : BeamEndpoints();
    pf.Predict(odom_displacement_m);
    // The scan is judged once the field is active; the beams scored are those whose endpoint
    // at the estimate is known and off the map's edge (all, with frontier_radius_m 0).
    const bool judge_lidar = lidar && field_.Active() && beams.size() > 0;
    double step_p = 0.0;  // this step's own 1 - w / w_slow (AugmentedMcl::StepProbability)
    const BeamEndpoints scored = judge_lidar ? ScoredBeams(beams, pf.Mean()) : BeamEndpoints();
    const bool weigh_lidar = scored.size() > 0;
    if (weigh_lidar) LidarWeights(pf, scored);
    const BeaconSet beacons = Beacons();
    const BeaconSet none;
    // What the alarm judges: the particle filter's whole measurement likelihood (the LiDAR and
    // the confirmed beacons that weighed), with the observations that weighed.
    double judged_ll = std::numeric_limits<double>::quiet_NaN();
    int judged_observations = 0;
    if (fastslam_) {
      // FastSLAM's landmark likelihoods score every new or tentative landmark at the gate's
      // edge, a drop the averages would take for a lost filter each time new beacons come into
      // view: its alarm judges the LiDAR alone.
      if (weigh_lidar) judged_ll = pf.LogMeanLikelihood(lidar_ll_);
      // With sensors lidar the observations still map every particle's landmarks, unweighed.
      // The landmarks are written only while the last step was judged to fit (as the mapper
      // below: FastSLAM weighs and maps in one pass, so it follows the verdict a step late).
      c = fastslam_->Correct(relative_observations, camera_cov,
                             weigh_lidar ? &lidar_ll_ : nullptr,
                             config_.sensors != Sensors::kLidar, maps_open_);
    } else {
      c = pf_->Correct(relative_observations, config_.sensors == Sensors::kLidar ? none : beacons,
                       camera_cov, weigh_lidar ? &lidar_ll_ : nullptr);
      judged_ll = c.log_mean_likelihood;
      judged_observations = config_.sensors == Sensors::kLidar ? 0 : c.associated_observations;
    }
    if (judge_lidar) {
      stats_.lidar_steps += weigh_lidar;
      // The average likelihood per informative term: endpoints on unknown cells (judged at
      // the mean) add the same constant to every particle and say nothing about the fit.
      // The beams not scored for being near the frontier still tell how well the estimate
      // fits (a kidnapped filter's misfit beams often end there): they count here, judged at
      // the mean.
      const Vec2 mean = pf.Mean();
      int known = 0;
      for (int j = 0; j < scored.size(); ++j) {
        known += field_.KnownAt(mean + Vec2(scored.x[j], scored.y[j]));
      }
      const int unknown = scored.size() - known;
      double frontier_ll = 0.0;
      int through = 0;
      // One pass over the beams at the mean, for two kinds of term the scored set leaves out:
      // - a beam ending on a known cell near the frontier (not scored) still tells the fit;
      // - a beam that ends on unknown ground only by passing through a mapped wall says the
      //   estimate is wrong: it scores as a miss (far from every obstacle) at full weight, not
      //   beam_weight's (seeing through a wall is no matter of endpoint noise). The likelihood
      //   field alone never sees this: a kidnapped filter's beams that ran out of its map
      //   through the boundary wall were left unjudged, and it kept tracking 7 m off.
      const bool frontier_terms = config_.lidar.frontier_radius_m > 0.0;
      const double margin = config_.recovery.see_through_margin_m;
      if (frontier_terms || margin > 0.0) {
        for (int j = 0; j < beams.size(); ++j) {
          const Vec2 end = mean + Vec2(beams.x[j], beams.y[j]);
          if (field_.KnownAt(end)) {
            if (!frontier_terms || !field_.NearFrontier(end)) continue;
            frontier_ll += config_.lidar.beam_weight * field_.LogLikelihoodAtPoint(end);
            ++known;
          } else if (margin > 0.0 && field_.RayCrossesObstacle(mean, end, margin)) {
            ++through;
          }
        }
      }
      // The misses are added after the frontier terms, in beam order (the sums stay the same).
      const double miss = field_.LogLikelihoodAt(config_.lidar.max_distance_m);
      for (int k = 0; k < through; ++k) frontier_ll += miss;
      known += through;
      stats_.see_through_beams += through;
      // Confirmed beacons the camera should see from the mean but did not: each is as many
      // misses as RecoveryConfig::expected_beacon_misses says (the beacons are not weighed
      // with sensors lidar).
      const int unseen = config_.sensors == Sensors::kLidar
                             ? 0
                             : UnseenBeacons(config_.recovery, field_, beacons,
                                             relative_observations, mean);
      const int unseen_misses = unseen * config_.recovery.expected_beacon_misses;
      frontier_ll += unseen_misses * miss;
      known += unseen_misses;
      stats_.unseen_beacons += unseen;
      const int terms = known + judged_observations;
      // Nothing weighed (NaN: no beam scored, no beacon associated) is judged only on beams
      // that saw through walls and beacons unseen: every return beyond the map through its
      // walls is no new ground, and a beacon in clear view is no new beacon.
      const double weighed_ll =
          std::isnan(judged_ll) && through + unseen_misses > 0 ? 0.0 : judged_ll;
      if (known >= 5 && std::isfinite(weighed_ll)) {
        const double per_term =
            (weighed_ll + frontier_ll -
             unknown * config_.lidar.beam_weight * field_.unknown_value()) /
            terms;
        step_p = mcl_.StepProbability(per_term);
        mcl_.Update(per_term);
      } else {
        mcl_.Unjudged();
      }
      if (mcl_.state() == TrackingState::kRecovering) {
        Recover(&pf, beams, relative_observations, beacons, camera_cov);
      } else {
        far_hypothesis_.reset();
      }
      stats_.uncertain_steps += mcl_.state() == TrackingState::kUncertain;
      stats_.recovering_steps += mcl_.state() == TrackingState::kRecovering;
    }
    // The maps grow only from a pose the measurements agree with: while tracking, and not from
    // a step that fits as badly as an alarm (a lost filter's first scans, which would redraw
    // the map to fit the wrong pose before the averages notice).
    maps_open_ = mcl_.state() == TrackingState::kTracking && step_p <= config_.recovery.uncertain_p;
    if (maps_open_) {
      if (!fastslam_) mapper_->Update(relative_observations, *pf_, camera_cov);
      if (lidar) IntegrateScan(*scan);
    }
  }
  ++stats_.steps;
  stats_.associated_observations += c.associated_observations;
  stats_.new_beacon_observations += c.new_beacon_observations;
  stats_.degenerate_corrections += c.degenerate_corrections;
  stats_.resamples += c.resampled;
  stats_.last = c;
  return StepStatus::kOk;
}

BeamEndpoints Slam::ScoredBeams(const BeamEndpoints& beams, const Vec2& mean) const {
  if (config_.lidar.frontier_radius_m <= 0.0) return beams;
  BeamEndpoints out;
  out.x.reserve(beams.x.size());
  out.y.reserve(beams.y.size());
  for (int j = 0; j < beams.size(); ++j) {
    const Vec2 end = mean + Vec2(beams.x[j], beams.y[j]);
    if (!field_.KnownAt(end) || field_.NearFrontier(end)) continue;
    out.x.push_back(beams.x[j]);
    out.y.push_back(beams.y[j]);
  }
  return out;
}

void Slam::LidarWeights(const ParticleFilter& particles, const BeamEndpoints& beams) {
  const int n = particles.NumParticles();
  lidar_ll_.resize(n);
  field_.LogLikelihoods(particles.x().data(), particles.y().data(), n, 0.0, nullptr, beams,
                        lidar_ll_.data());
}

void Slam::Recover(ParticleFilter* pf, const BeamEndpoints& beams,
                   const std::vector<Vec2>& relative_observations, const BeaconSet& beacons,
                   const Mat2& camera_cov) {
  // p of the particles move to proposed poses; a filter that KLD-sampling shrank below
  // num_particles first grows back by the difference (a lost filter needs the numbers).
  const int n = pf->NumParticles();
  const double p = mcl_.InjectionProbability();
  const int k = static_cast<int>(std::lround(p * std::max(n, config_.pf.num_particles)));
  const int replace = std::min(k, static_cast<int>(std::lround(p * n)));
  if (k <= 0 || stats_.steps < next_injection_step_) return;
  double current = 0.0;
  const Vec2 mean = pf->Mean();
  std::vector<Vec2> hypothesis;
  if (far_hypothesis_) hypothesis.push_back(mean + far_hypothesis_->offset);
  std::vector<Candidate> candidates =
      ProposePoses(config_.recovery, field_, beams, relative_observations,
                   config_.sensors == Sensors::kLidar ? BeaconSet() : beacons, camera_cov,
                   config_.recovery_gate_chi2, mean, &current, recovery_rng_, hypothesis);
  ConfirmFar(mean, &candidates);
  // Only candidates clearly better than the estimate, and near the best of them: injecting at
  // poses that fit no better only scatters the cloud.
  if (candidates.empty() ||
      candidates.front().log_likelihood < current + config_.recovery.min_gain) {
    return;
  }
  const double floor = candidates.front().log_likelihood - config_.recovery.keep_within;
  while (candidates.back().log_likelihood < floor) candidates.pop_back();
  next_injection_step_ = stats_.steps + config_.recovery.cooldown_steps;
  // The k particles of lowest weight (ties: lowest index) move to the best candidates.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const std::vector<double>& lw = pf->log_weights();
  std::stable_sort(order.begin(), order.end(), [&lw](int a, int b) { return lw[a] < lw[b]; });
  order.resize(replace);
  const int keep = std::min<int>(config_.recovery.keep_candidates, candidates.size());
  std::vector<Vec2> positions(k);
  const double s = config_.recovery.injection_std_m;
  for (int i = 0; i < k; ++i) {
    const double u1 = std::max(NormalSampler::Uniform(recovery_rng_), 1e-300);
    const double u2 = NormalSampler::Uniform(recovery_rng_);
    const double r = s * std::sqrt(-2.0 * std::log(u1));
    positions[i] = candidates[i % keep].position +
                   Vec2(r * std::cos(2.0 * M_PI * u2), r * std::sin(2.0 * M_PI * u2));
  }
  pf->ReplaceParticles(order, std::vector<Vec2>(positions.begin(), positions.begin() + replace));
  pf->AppendParticles(std::vector<Vec2>(positions.begin() + replace, positions.end()));
  stats_.injected_particles += k;
}

void Slam::ConfirmFar(const Vec2& mean, std::vector<Candidate>* candidates) {
  const double r = config_.recovery.near_radius_m;
  auto far = [&mean, r](const Candidate& c) { return (c.position - mean).norm() > r; };
  const auto best_far = std::find_if(candidates->begin(), candidates->end(), far);
  if (best_far == candidates->end()) {
    far_hypothesis_.reset();  // nothing far beats the near poses now
    return;
  }
  // The same place as before (within near_radius_m of where it moved with the estimate), or
  // else a new hypothesis at the best far candidate.
  const Candidate* same = nullptr;
  if (far_hypothesis_) {
    const Vec2 place = mean + far_hypothesis_->offset;
    for (const Candidate& c : *candidates) {
      const double d = (c.position - place).norm();
      if (far(c) && d <= r && (!same || d < (same->position - place).norm())) same = &c;
    }
  }
  if (same) {
    far_hypothesis_->offset = same->position - mean;
  } else {
    far_hypothesis_ = FarHypothesis{best_far->position - mean, stats_.steps};
  }
  if (stats_.steps - far_hypothesis_->since_step >= config_.recovery.far_confirm_steps) {
    far_hypothesis_.reset();  // confirmed: the far candidates stay
    return;
  }
  candidates->erase(std::remove_if(candidates->begin(), candidates->end(), far),
                    candidates->end());
}

void Slam::IntegrateScan(const mapping::ScanView& scan) {
  mapping::ScanView at_mean = scan;
  at_mean.origin = Mean();
  const double reach = scan.range_max_m + 1.0;
  const Vec2 lo = at_mean.origin - Vec2(reach, reach), hi = at_mean.origin + Vec2(reach, reach);
  if (!lidar_map_) {
    const GridInfo info =
        mapping::OccupancyGrid::GridForBounds(lo, hi, 5.0, config_.lidar_map_resolution_m);
    if (info.NumCells() == 0) return;
    lidar_map_ = std::make_unique<mapping::OccupancyGrid>(info, config_.lidar_map);
    hits_.Reset(info);
  }
  if (!lidar_map_->GrowToContain(lo, hi, 5.0)) return;
  const GridInfo before = field_.info();
  const mapping::ScanIntegrationStats st = lidar_map_->IntegrateScan(at_mean, &touched_);
  if (st.status != mapping::ScanStatus::kOk) return;
  const bool count_hits = config_.lidar.obstacle_hits > 0;
  if (count_hits) {
    hits_.Follow(lidar_map_->info());
    hits_.AddEndpoints(at_mean, &touched_);
  }
  field_.Update(*lidar_map_, before == lidar_map_->info() ? &touched_ : nullptr,
                count_hits ? &hits_ : nullptr);
}

const ParticleFilter& Slam::filter() const { return fastslam_ ? fastslam_->particles() : *pf_; }

Vec2 Slam::Mean() const { return filter().Mean(); }

Mat2 Slam::Covariance() const { return filter().Covariance(); }

std::vector<Vec2> Slam::Particles() const {
  const ParticleFilter& f = filter();
  std::vector<Vec2> out(f.NumParticles());
  for (int i = 0; i < f.NumParticles(); ++i) out[i] = f.Particle(i);
  return out;
}

BeaconSet Slam::Beacons() const { return fastslam_ ? fastslam_->Beacons() : mapper_->Beacons(); }

}  // namespace entropy_explorer::localization
