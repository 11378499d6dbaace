#pragma once

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/localization/beacon.h"
#include "entropy_explorer/core/localization/beacon_association.h"

namespace entropy_explorer::localization {

/// KLD-sampling (Fox 2003; amcl's kld_err / kld_z, pf_min/max_particles): each resampling
/// draws as many particles as bound the K-L divergence between the sample and the posterior by
/// `epsilon` with probability 1 - delta, the posterior's support counted in bins.
struct KldConfig {
  bool enabled = false;
  double epsilon = 0.01;
  /// The upper 1 - delta quantile of the standard normal: 2.33 for delta = 0.01 (not 0.99, the
  /// probability itself: navigation2#4190).
  double z = 2.33;
  int min_particles = 100;
  int max_particles = 5000;
  /// Bin edge for counting the support k, metres (x and y).
  double bin_size_m = 0.1;
};

/// Fox's bound: n = (k - 1) / (2 epsilon) (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) z)^3
/// for k >= 2 bins; 0 for k < 2 (the caller's minimum applies). Rounded up.
int KldSampleCount(int k, double epsilon, double z);

struct ParticleFilterConfig {
  enum class Resample { kAdaptive, kAlways };

  int num_particles = 1000;
  /// Initial spread: particles ~ N(start, init_std_m^2 I).
  double init_std_m = 0.05;
  /// Per-step process noise sigma_p, metres (SPEC: sigma_u * dt).
  double process_noise_std_m = 0.01;
  /// kMahalanobis: the observations are assigned one-to-one (AssociateGated) to the confirmed
  /// beacons from the cloud's mean and covariance C, gated by association_gate_chi2 with
  /// S = C + P_b + R_cam; every particle is then weighted against its observation's beacon.
  /// kRadius (the report): per particle, the nearest confirmed beacon within r_b.
  Association association = Association::kMahalanobis;
  /// r_b for kRadius: an observed beacon is matched to the nearest mapped beacon within this
  /// distance, metres.
  double association_radius_m = 1.0;
  /// kMahalanobis gate on d^T S^-1 d (chi-square, 2 dof). 40 (about 6.3 sigma) is the mapper's
  /// new_beacon_chi2: every observation the mapper would not take for a new beacon weighs, also
  /// those beyond its 99 % gate. The filter's cloud does not know of odometry that lied (a
  /// collision the odometry did not see), and these looks are what pull it back; at 9.21, 1 of
  /// 15 tuning runs (office seed 2) diverged after such a glitch, at 40 none did.
  double association_gate_chi2 = 40.0;
  /// kAdaptive resamples when N_eff < resample_threshold * N; kAlways every correction (report).
  Resample resample = Resample::kAdaptive;
  double resample_threshold = 0.5;
  /// Off: every resampling keeps num_particles (the report). On: the count adapts per
  /// resampling, starting from num_particles.
  KldConfig kld;
  /// Master seed; the filter draws from DeriveSeed(seed, "particle_filter").
  std::uint64_t seed = 0;

  ValidationErrors Validate() const;
};

/// What one correction did.
struct CorrectionStats {
  /// Observations associated by at least one particle (these weighted the particles).
  int associated_observations = 0;
  /// Observations no particle could associate: new beacons, not weighted.
  int new_beacon_observations = 0;
  /// 1 when every weight came out -inf / non-finite and the correction was skipped.
  int degenerate_corrections = 0;
  /// 1 when the particles were resampled.
  int resampled = 0;
  /// Effective sample size 1 / sum w_i^2 after the correction (before resampling).
  double n_eff = 0.0;
  /// log sum_i w_i p_i: the log of the weighted mean likelihood of this correction's
  /// measurements (weights before it); NaN when nothing was weighted.
  double log_mean_likelihood = std::numeric_limits<double>::quiet_NaN();
};

/// Log of sum(exp(v)), stable for large |v|. -inf entries contribute nothing; an empty or all -inf
/// input gives -inf; a NaN or +inf entry gives NaN or +inf (callers treat it as degenerate).
double LogSumExp(const std::vector<double>& v);

/// Low-variance (systematic) resampling: N = weights.size() pointers at (k + u0) / N, k = 0..N-1,
/// on the cumulative sum of the normalised weights; returns the selected index for each pointer
/// (ascending). `u0` is in [0, 1). Particle i is selected floor(N w_i) or ceil(N w_i) times.
/// Weights must be finite, >= 0, and not all zero (they are normalised here).
std::vector<int> SystematicResample(const std::vector<double>& weights, double u0);

/// SystematicResample into out[0..n] (n + 1 entries: out[n] is scratch), without allocating.
void SystematicResampleInto(const double* weights, int n, double u0, int* out);

/// Particle filter over the 2D robot position (SPEC section 6, "Particle filter"), particles
/// stored as structure-of-arrays. Map frame, metres. Noise from ZigguratNormalSampler on the
/// filter's own mt19937_64 stream (BlockMt19937_64). Per particle an update allocates nothing once
/// the scratch buffers have grown to the particle and observation counts (kMahalanobis
/// association allocates a few vectors of the observation and beacon counts). Not thread-safe.
class ParticleFilter {
 public:
  /// Throws std::invalid_argument when `config` does not validate.
  explicit ParticleFilter(const ParticleFilterConfig& config);

  /// Draws the particles from N(start, init_std_m^2 I) with uniform weights.
  void Initialize(const Vec2& start);

  /// p_i += displacement_m + N(0, sigma_p^2 I); displacement_m is u * dt (e.g. an odometry
  /// increment), metres.
  void Predict(const Vec2& displacement_m);

  /// Weights the particles against the confirmed mapped beacons (tentative ones are ignored) and
  /// resamples per the config. For each observation z (beacon relative to the robot, metres) and
  /// its beacon b, log w_i += -0.5 d^T S^-1 d, d = p_i + z - b, S = P_b + camera_cov.
  /// kMahalanobis: b is the observation's beacon by AssociateGated (one-to-one, gated with the
  /// cloud covariance added to S); an observation without one does not weight.
  /// kRadius: b is, per particle, the nearest beacon to q_i = p_i + z within r_b. An observation
  /// no particle can associate does not weight (a new beacon); a particle that cannot associate
  /// an observation some other particle does gets log-weight -inf. If no weight stays finite the
  /// correction is skipped (particles and weights unchanged). Inputs must be finite (Slam checks
  /// them). Observations whose particles all associate one beacon (always with kMahalanobis) are
  /// summed into one quadratic form in the particle position, so the cost per particle does not
  /// grow with them.
  /// `extra_log_likelihoods` (size NumParticles(), or nullptr): further per-particle
  /// log-likelihoods of this step (the LiDAR term), added before the one normalisation; with
  /// them the filter is reweighted even when no observation associates.
  CorrectionStats Correct(const std::vector<Vec2>& relative_observations,
                          const BeaconSet& mapped_beacons, const Mat2& camera_cov,
                          const std::vector<double>* extra_log_likelihoods = nullptr);

  /// Adds log_likelihoods[i] to particle i's log-weight, normalises, and resamples per the config.
  /// The shared back end of Correct() and of FastSlam. Size must equal NumParticles().
  CorrectionStats Reweight(const std::vector<double>& log_likelihoods);
  /// log sum_i w_i exp(log_likelihoods[i]) over the current (normalised) weights: what Reweight
  /// reports as log_mean_likelihood, without changing anything. NaN if any term is NaN.
  double LogMeanLikelihood(const std::vector<double>& log_likelihoods) const;

  /// Moves particles `indices[k]` to `positions[k]` (recovery's injection), gives each the
  /// weight 1 / N before renormalising, and makes them their own ancestors. Sizes must match,
  /// indices be in range.
  void ReplaceParticles(const std::vector<int>& indices, const std::vector<Vec2>& positions);
  /// Appends particles at `positions` (recovery with a KLD-shrunk filter), each with the weight
  /// 1 / N of the filter before, then renormalises; they are their own ancestors.
  void AppendParticles(const std::vector<Vec2>& positions);
  /// Weighted mean and covariance (sum w_i (p_i - mean)(p_i - mean)^T) of the particles.
  Vec2 Mean() const;
  Mat2 Covariance() const;

  int NumParticles() const { return static_cast<int>(x_.size()); }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  /// Normalised log-weights (log-sum-exp = 0).
  const std::vector<double>& log_weights() const { return log_w_; }
  std::vector<double> Weights() const;
  Vec2 Particle(int i) const { return Vec2(x_[i], y_[i]); }
  /// For every current particle, the index of the particle it was copied from by the last
  /// resampling (identity after Initialize). `resample_count()` tells when that changed.
  const std::vector<int>& Ancestors() const { return ancestors_; }
  std::uint64_t resample_count() const { return resample_count_; }
  const ParticleFilterConfig& config() const { return config_; }

 private:
  void Resample();
  /// KLD-sampling's count for the current weights_ (unnormalised, of the current particles).
  int KldCount(double total_weight);
  CorrectionStats WithReweight(CorrectionStats stats, const std::vector<double>& log_likelihoods);
  // kMahalanobis: per observation, its beacon in `mapped_beacons` or < 0.
  std::vector<int> AssignObservations(const std::vector<Vec2>& relative_observations,
                                      const BeaconSet& mapped_beacons,
                                      const Mat2& camera_cov) const;
  /// The stats of a correction without associated observations: n_eff of the weights as they
  /// are, or the reweight by `extra_log_likelihoods` alone when given.
  CorrectionStats WithoutCorrection(CorrectionStats stats,
                                    const std::vector<double>* extra_log_likelihoods);
  /// The particles' bounding box [lo, hi], its centre and half its diagonal rho.
  struct Cloud {
    Vec2 lo;
    Vec2 hi;
    Vec2 centre;
    double rho;
  };
  Cloud BoundCloud() const;
  /// kRadius: fills cand_* with the confirmed beacons that can be some particle's nearest for
  /// observation z and lie within its reach (the cloud's box and centre bound both); returns
  /// how many.
  int NearbyCandidates(const Vec2& z, const BeaconSet& mapped_beacons, const Mat2& camera_cov,
                       const Cloud& cloud);
  /// kRadius: per particle, into weights_, -0.5 x the Mahalanobis form of its nearest of the m
  /// candidates for observation z (-inf beyond association_radius_m); returns how many
  /// particles associate.
  int NearestCandidateLogLikelihoods(const Vec2& z, int m);

  ParticleFilterConfig config_;
  BlockMt19937_64 rng_;
  ZigguratNormalSampler normal_;
  std::vector<double> x_;
  std::vector<double> y_;
  std::vector<double> log_w_;
  std::vector<int> ancestors_;
  std::uint64_t resample_count_ = 0;
  // Scratch buffers reused across calls.
  std::vector<double> obs_ll_;
  std::vector<double> weights_;
  std::vector<double> x_tmp_;
  std::vector<double> y_tmp_;
  std::vector<double> noise_;
  std::vector<int> resampled_;
  std::vector<int> candidates_;
  std::vector<std::int64_t> kld_bins_;
  std::vector<double> cand_x_, cand_y_, cand_a_, cand_b_, cand_c_;
};

}  // namespace entropy_explorer::localization
