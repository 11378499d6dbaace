#include "entropy_explorer/core/localization/particle_filter.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::localization {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Sum over the single-beacon observations of -0.5 (delta + e)^T A (delta + e), delta = p_i -
// centre, e = centre + z - b: -0.5 delta^T Q delta - delta^T g + k.
struct QuadraticForm {
  double q_a = 0.0, q_b = 0.0, q_c = 0.0, g_x = 0.0, g_y = 0.0, k = 0.0;

  // Adds the term of observation z of beacon b (inverse innovation covariance s_inv).
  void Add(const Vec2& b, const Mat2& s_inv, const Vec2& z, const Vec2& centre) {
    const double a = s_inv(0, 0), off = 0.5 * (s_inv(0, 1) + s_inv(1, 0)), c = s_inv(1, 1);
    const double ex = centre.x() - (b.x() - z.x());
    const double ey = centre.y() - (b.y() - z.y());
    q_a += a;
    q_b += off;
    q_c += c;
    g_x += a * ex + off * ey;
    g_y += off * ex + c * ey;
    k += -0.5 * (a * ex * ex + 2.0 * off * ex * ey + c * ey * ey);
  }

  // Evaluates the form at every particle (x, y) and adds it to *ll (or stores it, with
  // overwrite).
  void AddTo(const Vec2& centre, const std::vector<double>& x, const std::vector<double>& y,
             bool overwrite, std::vector<double>* ll_out) const {
    const int n = static_cast<int>(ll_out->size());
    const double cx0 = centre.x();
    const double cy0 = centre.y();
    const double ha = -0.5 * q_a, hc = -0.5 * q_c;
    double* ll = ll_out->data();
    if (!overwrite) {
      for (int i = 0; i < n; ++i) {
        const double dx = x[i] - cx0;
        const double dy = y[i] - cy0;
        ll[i] += ha * dx * dx - q_b * dx * dy + hc * dy * dy - g_x * dx - g_y * dy + k;
      }
    } else {
      for (int i = 0; i < n; ++i) {
        const double dx = x[i] - cx0;
        const double dy = y[i] - cy0;
        ll[i] = ha * dx * dx - q_b * dx * dy + hc * dy * dy - g_x * dx - g_y * dy + k;
      }
    }
  }
};

enum class BoxReach { kAll, kNone, kSome };

// Whether every, no, or only some point of the box [lo, hi] lies within sqrt(r2) of (cx, cy):
// its farthest corner and its nearest point decide.
BoxReach ReachOfBox(const Vec2& lo, const Vec2& hi, double cx, double cy, double r2) {
  const double far_x = std::max(std::abs(lo.x() - cx), std::abs(hi.x() - cx));
  const double far_y = std::max(std::abs(lo.y() - cy), std::abs(hi.y() - cy));
  if (far_x * far_x + far_y * far_y <= r2) return BoxReach::kAll;
  const double near_x = std::max({lo.x() - cx, 0.0, cx - hi.x()});
  const double near_y = std::max({lo.y() - cy, 0.0, cy - hi.y()});
  if (near_x * near_x + near_y * near_y > r2) return BoxReach::kNone;
  return BoxReach::kSome;
}

}  // namespace

ValidationErrors ParticleFilterConfig::Validate() const {
  ValidationErrors errors;
  auto bad = [&errors](const std::string& field, double value, const std::string& rule) {
    std::ostringstream out;
    out << "particle_filter." << field << " = " << value << ": " << rule;
    errors.push_back(out.str());
  };
  if (num_particles < 1) bad("num_particles", num_particles, "must be >= 1");
  if (!(std::isfinite(init_std_m) && init_std_m >= 0.0))
    bad("init_std_m", init_std_m, "must be finite and >= 0");
  if (!(std::isfinite(process_noise_std_m) && process_noise_std_m >= 0.0))
    bad("process_noise_std_m", process_noise_std_m, "must be finite and >= 0");
  if (!(std::isfinite(association_radius_m) && association_radius_m > 0.0))
    bad("association_radius_m", association_radius_m, "must be finite and > 0");
  if (association != Association::kRadius && association != Association::kMahalanobis)
    bad("association", static_cast<int>(association), "must be radius or mahalanobis");
  if (!(std::isfinite(association_gate_chi2) && association_gate_chi2 > 0.0))
    bad("association_gate_chi2", association_gate_chi2, "must be finite and > 0");
  if (resample != Resample::kAdaptive && resample != Resample::kAlways)
    bad("resample", static_cast<int>(resample), "must be adaptive or always");
  if (!(resample_threshold > 0.0 && resample_threshold <= 1.0))
    bad("resample_threshold", resample_threshold, "must be in (0, 1]");
  if (kld.enabled) {
    if (!(std::isfinite(kld.epsilon) && kld.epsilon > 0.0 && kld.epsilon < 1.0))
      bad("kld.epsilon", kld.epsilon, "must be in (0, 1)");
    if (!(std::isfinite(kld.z) && kld.z > 0.0))
      bad("kld.z", kld.z, "must be > 0 (a normal quantile, e.g. 2.33 for 99 %)");
    if (kld.min_particles < 1) bad("kld.min_particles", kld.min_particles, "must be >= 1");
    if (kld.max_particles < kld.min_particles)
      bad("kld.max_particles", kld.max_particles, "must be >= kld.min_particles");
    if (!(std::isfinite(kld.bin_size_m) && kld.bin_size_m > 0.0))
      bad("kld.bin_size_m", kld.bin_size_m, "must be > 0");
  }
  return errors;
}

int KldSampleCount(int k, double epsilon, double z) {
  if (k < 2) return 0;
  const double a = 2.0 / (9.0 * (k - 1));
  const double b = 1.0 - a + std::sqrt(a) * z;
  return static_cast<int>(std::ceil((k - 1) / (2.0 * epsilon) * b * b * b));
}

double LogSumExp(const std::vector<double>& v) {
  double m = kNegInf;
  for (double e : v) {
    if (std::isnan(e)) return std::numeric_limits<double>::quiet_NaN();
    m = std::max(m, e);
  }
  if (!std::isfinite(m)) return m;
  double sum = 0.0;
  for (double e : v) sum += std::exp(e - m);
  return m + std::log(sum);
}

void SystematicResampleInto(const double* weights, int n, double u0, int* out) {
  if (n == 0) return;
  double total = 0.0;
  for (int i = 0; i < n; ++i) total += weights[i];
  int last_positive = n - 1;
  while (last_positive > 0 && !(weights[last_positive] > 0.0)) --last_positive;
  // On the cumulative weights scaled to sum n, pointer k sits at k + u0 and takes the first
  // particle whose cumulative weight c_i exceeds it. Branch-free: particle i owns the pointers
  // count(i-1) .. count(i)-1, count(i) = #{k : k + u0 < c_i} = ceil(c_i - u0) clamped to [0, n],
  // so it is written at out[count(i-1)] (the last writer of a position is the one particle with
  // copies there; out[n] takes the writes of particles left without pointers) and a running
  // maximum fills each run. The last positive particle takes every pointer left (rounding).
  const double scale = n / total;
  for (int k = 0; k < n; ++k) out[k] = 0;
  double cumulative = 0.0;
  int before = 0;
  for (int i = 0; i < last_positive; ++i) {
    cumulative += weights[i] * scale;
    // ceil by truncation (std::ceil is a library call without SSE4.1): x > -1 here.
    const double x = std::min(cumulative - u0, static_cast<double>(n));
    const int t = static_cast<int>(x);
    out[before] = i;
    before = t + (static_cast<double>(t) < x);
  }
  out[before] = last_positive;
  for (int k = 1; k < n; ++k) out[k] = std::max(out[k], out[k - 1]);
}

std::vector<int> SystematicResample(const std::vector<double>& weights, double u0) {
  const int n = static_cast<int>(weights.size());
  std::vector<int> out(n + 1);
  SystematicResampleInto(weights.data(), n, u0, out.data());
  out.resize(n);
  return out;
}

ParticleFilter::ParticleFilter(const ParticleFilterConfig& config)
    : config_(config), rng_(DeriveSeed(config.seed, "particle_filter")) {
  ThrowIfErrors(config.Validate(), "invalid ParticleFilterConfig:");
  Initialize(Vec2::Zero());
}

void ParticleFilter::Initialize(const Vec2& start) {
  const int n = config_.num_particles;
  x_.resize(n);
  y_.resize(n);
  noise_.resize(2 * static_cast<size_t>(n));
  normal_.Fill(rng_, noise_.data(), 2 * n);
  for (int i = 0; i < n; ++i) {
    x_[i] = start.x() + config_.init_std_m * noise_[2 * i];
    y_[i] = start.y() + config_.init_std_m * noise_[2 * i + 1];
  }
  log_w_.assign(n, -std::log(static_cast<double>(n)));
  ancestors_.resize(n);
  std::iota(ancestors_.begin(), ancestors_.end(), 0);
  ++resample_count_;
}

void ParticleFilter::Predict(const Vec2& displacement_m) {
  const double dx = displacement_m.x();
  const double dy = displacement_m.y();
  const double s = config_.process_noise_std_m;
  const int n = NumParticles();
  noise_.resize(2 * static_cast<size_t>(n));
  normal_.Fill(rng_, noise_.data(), 2 * n);
  const double* noise = noise_.data();
  double* x = x_.data();
  double* y = y_.data();
  for (int i = 0; i < n; ++i) {
    x[i] += dx + s * noise[2 * i];
    y[i] += dy + s * noise[2 * i + 1];
  }
}

CorrectionStats ParticleFilter::WithReweight(CorrectionStats stats,
                                             const std::vector<double>& log_likelihoods) {
  const CorrectionStats reweight = Reweight(log_likelihoods);
  stats.degenerate_corrections = reweight.degenerate_corrections;
  stats.resampled = reweight.resampled;
  stats.n_eff = reweight.n_eff;
  stats.log_mean_likelihood = reweight.log_mean_likelihood;
  return stats;
}

std::vector<int> ParticleFilter::AssignObservations(const std::vector<Vec2>& relative_observations,
                                                    const BeaconSet& mapped_beacons,
                                                    const Mat2& camera_cov) const {
  const Vec2 mean = Mean();
  std::vector<Vec2> positions;
  positions.reserve(relative_observations.size());
  for (const Vec2& z : relative_observations) positions.push_back(mean + z);
  const double gate = config_.association_gate_chi2;
  return AssociateGated(positions, Covariance() + camera_cov, mapped_beacons, gate, gate,
                        /*confirmed_only=*/true);
}

CorrectionStats ParticleFilter::WithoutCorrection(
    CorrectionStats stats, const std::vector<double>* extra_log_likelihoods) {
  if (extra_log_likelihoods != nullptr) return WithReweight(stats, *extra_log_likelihoods);
  double sum_w2 = 0.0;
  for (double lw : log_w_) sum_w2 += std::exp(2.0 * lw);
  stats.n_eff = 1.0 / sum_w2;
  return stats;
}

ParticleFilter::Cloud ParticleFilter::BoundCloud() const {
  const int n = NumParticles();
  double lo_x = x_[0], hi_x = x_[0], lo_y = y_[0], hi_y = y_[0];
  for (int i = 1; i < n; ++i) {
    lo_x = std::min(lo_x, x_[i]);
    hi_x = std::max(hi_x, x_[i]);
    lo_y = std::min(lo_y, y_[i]);
    hi_y = std::max(hi_y, y_[i]);
  }
  Cloud cloud;
  cloud.lo = Vec2(lo_x, lo_y);
  cloud.hi = Vec2(hi_x, hi_y);
  cloud.centre = 0.5 * (cloud.lo + cloud.hi);
  cloud.rho = 0.5 * (cloud.hi - cloud.lo).norm();
  return cloud;
}

int ParticleFilter::NearbyCandidates(const Vec2& z, const BeaconSet& mapped_beacons,
                                     const Mat2& camera_cov, const Cloud& cloud) {
  const double r_b = config_.association_radius_m;
  // Beacons in the cloud's box (shifted by z) grown by r_b: the only ones any q_i can reach.
  const double bx0 = cloud.lo.x() + z.x() - r_b, bx1 = cloud.hi.x() + z.x() + r_b;
  const double by0 = cloud.lo.y() + z.y() - r_b, by1 = cloud.hi.y() + z.y() + r_b;
  candidates_.clear();
  for (int j = 0; j < static_cast<int>(mapped_beacons.size()); ++j) {
    if (!mapped_beacons[j].confirmed) continue;
    const Vec2& b = mapped_beacons[j].position;
    if (b.x() >= bx0 && b.x() <= bx1 && b.y() >= by0 && b.y() <= by1) candidates_.push_back(j);
  }
  if (candidates_.empty()) return 0;
  // Shorten the list with the triangle inequality: every q_i lies within `rho` of the cloud
  // centre's prediction qc, so beacon b can be some particle's nearest only when
  // |qc - b| <= d1 + 2 rho (d1: distance from qc to the nearest beacon), and can associate only
  // when |qc - b| <= r_b + rho.
  const Vec2 qc = cloud.centre + z;
  double d1 = std::numeric_limits<double>::infinity();
  for (int j : candidates_) d1 = std::min(d1, (mapped_beacons[j].position - qc).norm());
  const double keep = std::min(d1 + 2.0 * cloud.rho, r_b + cloud.rho);
  cand_x_.clear();
  cand_y_.clear();
  cand_a_.clear();
  cand_b_.clear();
  cand_c_.clear();
  for (int j : candidates_) {
    const BeaconEstimate& b = mapped_beacons[j];
    if ((b.position - qc).norm() > keep) continue;
    cand_x_.push_back(b.position.x());
    cand_y_.push_back(b.position.y());
    const Mat2 s_inv = (b.covariance + camera_cov).inverse();
    cand_a_.push_back(s_inv(0, 0));
    cand_b_.push_back(0.5 * (s_inv(0, 1) + s_inv(1, 0)));
    cand_c_.push_back(s_inv(1, 1));
  }
  return static_cast<int>(cand_x_.size());
}

int ParticleFilter::NearestCandidateLogLikelihoods(const Vec2& z, int m) {
  const int n = NumParticles();
  const double r2 = config_.association_radius_m * config_.association_radius_m;
  const double zx = z.x();
  const double zy = z.y();
  double* ll = weights_.data();
  int associated = 0;
  for (int i = 0; i < n; ++i) {
    const double qx = x_[i] + zx;
    const double qy = y_[i] + zy;
    int best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int c = 0; c < m; ++c) {
      const double dx = qx - cand_x_[c];
      const double dy = qy - cand_y_[c];
      const double d2 = dx * dx + dy * dy;
      best = d2 < best_d2 ? c : best;
      best_d2 = std::min(d2, best_d2);
    }
    const double dx = qx - cand_x_[best];
    const double dy = qy - cand_y_[best];
    const bool inside = best_d2 <= r2;
    const double maha =
        cand_a_[best] * dx * dx + 2.0 * cand_b_[best] * dx * dy + cand_c_[best] * dy * dy;
    ll[i] = inside ? -0.5 * maha : kNegInf;
    associated += inside;
  }
  return associated;
}

CorrectionStats ParticleFilter::Correct(const std::vector<Vec2>& relative_observations,
                                        const BeaconSet& mapped_beacons, const Mat2& camera_cov,
                                        const std::vector<double>* extra_log_likelihoods) {
  CorrectionStats stats;
  const int n = NumParticles();
  const double r2 = config_.association_radius_m * config_.association_radius_m;
  if (relative_observations.empty() || mapped_beacons.empty()) {
    stats.new_beacon_observations = static_cast<int>(relative_observations.size());
    return WithoutCorrection(stats, extra_log_likelihoods);
  }

  const Cloud cloud = BoundCloud();
  QuadraticForm form;
  bool per_particle = false;
  obs_ll_.resize(n);
  weights_.resize(n);
  // Adds beacon b's term for observation z to the quadratic form (every particle associates).
  auto add_quadratic = [&](const Vec2& b, const Mat2& s_inv, const Vec2& z) {
    form.Add(b, s_inv, z, cloud.centre);
    ++stats.associated_observations;
  };
  const bool gated = config_.association == Association::kMahalanobis;
  const std::vector<int> assigned =
      gated ? AssignObservations(relative_observations, mapped_beacons, camera_cov)
            : std::vector<int>();

  for (size_t o = 0; o < relative_observations.size(); ++o) {
    const Vec2& z = relative_observations[o];
    if (gated) {
      if (assigned[o] < 0) {
        ++stats.new_beacon_observations;
      } else {
        const BeaconEstimate& b = mapped_beacons[assigned[o]];
        add_quadratic(b.position, (b.covariance + camera_cov).inverse(), z);
      }
      continue;
    }
    const int m = NearbyCandidates(z, mapped_beacons, camera_cov, cloud);
    if (m == 0) {
      ++stats.new_beacon_observations;
      continue;
    }
    if (m == 1) {
      // One beacon: the particles that associate are those within r_b of c = b - z. When the
      // whole box is (its farthest corner), every particle does and the term joins the quadratic
      // form; when none of it is (its nearest point), no particle does.
      const BoxReach reach =
          ReachOfBox(cloud.lo, cloud.hi, cand_x_[0] - z.x(), cand_y_[0] - z.y(), r2);
      if (reach == BoxReach::kAll) {
        Mat2 s_inv;
        s_inv << cand_a_[0], cand_b_[0], cand_b_[0], cand_c_[0];
        add_quadratic(Vec2(cand_x_[0], cand_y_[0]), s_inv, z);
        continue;
      }
      if (reach == BoxReach::kNone) {
        ++stats.new_beacon_observations;
        continue;
      }
    }
    // Some particles may associate and others not, or several beacons compete: per particle.
    if (NearestCandidateLogLikelihoods(z, m) == 0) {
      ++stats.new_beacon_observations;
      continue;
    }
    ++stats.associated_observations;
    const double* ll = weights_.data();
    if (per_particle) {
      for (int i = 0; i < n; ++i) obs_ll_[i] += ll[i];
    } else {
      std::copy(ll, ll + n, obs_ll_.begin());
      per_particle = true;
    }
  }

  if (stats.associated_observations == 0) {
    return WithoutCorrection(stats, extra_log_likelihoods);
  }
  form.AddTo(cloud.centre, x_, y_, /*overwrite=*/!per_particle, &obs_ll_);
  if (extra_log_likelihoods != nullptr) {
    double* ll = obs_ll_.data();
    const double* e = extra_log_likelihoods->data();
    for (int i = 0; i < n; ++i) ll[i] += e[i];
  }
  return WithReweight(stats, obs_ll_);
}

double ParticleFilter::LogMeanLikelihood(const std::vector<double>& log_likelihoods) const {
  // LogSumExp of log_w + ll, term for term the same arithmetic.
  const int n = NumParticles();
  double m = kNegInf;
  for (int i = 0; i < n; ++i) {
    const double e = log_w_[i] + log_likelihoods[i];
    if (std::isnan(e)) return std::numeric_limits<double>::quiet_NaN();
    m = std::max(m, e);
  }
  if (!std::isfinite(m)) return m;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += std::exp(log_w_[i] + log_likelihoods[i] - m);
  return m + std::log(sum);
}

CorrectionStats ParticleFilter::Reweight(const std::vector<double>& log_likelihoods) {
  CorrectionStats stats;
  const int n = NumParticles();
  weights_.resize(n);
  double* w = weights_.data();
  const double* lw = log_w_.data();
  const double* ll = log_likelihoods.data();
  double m = kNegInf;
  bool has_nan = false;
  for (int i = 0; i < n; ++i) {
    const double v = lw[i] + ll[i];
    w[i] = v;
    has_nan |= std::isnan(v);
    m = std::max(m, v);
  }
  if (has_nan || !std::isfinite(m)) {
    stats.degenerate_corrections = 1;
    double sum_w2 = 0.0;
    for (double e : log_w_) sum_w2 += std::exp(2.0 * e);
    stats.n_eff = 1.0 / sum_w2;
    return stats;
  }
  // exp(v - m) in Eigen packets. Weights below 1e-300 of the best particle's are 0: Eigen's exp
  // clamps its argument (-inf gives e^-709.8, not 0), and this also keeps subnormals out.
  Eigen::Map<Eigen::ArrayXd> wa(w, n);
  wa = (wa - m).max(-700.0).exp();
  wa = (wa >= 1e-300).select(wa, 0.0);
  const double sum = wa.sum();
  const double inv_sum = 1.0 / sum;
  const double sum_w2 = wa.matrix().squaredNorm() * inv_sum * inv_sum;
  stats.n_eff = 1.0 / sum_w2;
  stats.log_mean_likelihood = m + std::log(sum);
  if (config_.resample == ParticleFilterConfig::Resample::kAlways ||
      stats.n_eff < config_.resample_threshold * n) {
    Resample();
    stats.resampled = 1;
    return stats;
  }
  const double shift = m + std::log(sum);
  for (int i = 0; i < n; ++i) log_w_[i] = log_w_[i] + ll[i] - shift;
  return stats;
}

int ParticleFilter::KldCount(double total_weight) {
  const KldConfig& kld = config_.kld;
  // The support of the resampled set: bins of the particles that a draw of max_particles would
  // give at least half a copy.
  const double keep = 0.5 * total_weight / kld.max_particles;
  const double inv_bin = 1.0 / kld.bin_size_m;
  std::vector<std::int64_t>& bins = kld_bins_;
  bins.clear();
  for (size_t i = 0; i < x_.size(); ++i) {
    if (weights_[i] < keep) continue;
    const std::int64_t bx = static_cast<std::int64_t>(std::floor(x_[i] * inv_bin));
    const std::int64_t by = static_cast<std::int64_t>(std::floor(y_[i] * inv_bin));
    bins.push_back(bx * 4294967296LL + by);
  }
  std::sort(bins.begin(), bins.end());
  const int k = static_cast<int>(std::unique(bins.begin(), bins.end()) - bins.begin());
  return std::clamp(KldSampleCount(k, kld.epsilon, kld.z), kld.min_particles, kld.max_particles);
}

void ParticleFilter::Resample() {
  const int n = NumParticles();
  const double u0 = NormalSampler::Uniform(rng_);
  int m = n;
  if (config_.kld.enabled) {
    double total = 0.0;
    for (int i = 0; i < n; ++i) total += weights_[i];
    m = KldCount(total);
  }
  resampled_.resize(std::max(n, m) + 1);
  if (m == n) {
    SystematicResampleInto(weights_.data(), n, u0, resampled_.data());
  } else {
    // Systematic resampling with m pointers (k + u0) / m on the cumulative weights.
    double total = 0.0;
    for (int i = 0; i < n; ++i) total += weights_[i];
    const double step = total / m;
    double cumulative = weights_[0];
    int i = 0;
    for (int k = 0; k < m; ++k) {
      const double pointer = (k + u0) * step;
      while (pointer >= cumulative && i < n - 1) cumulative += weights_[++i];
      resampled_[k] = i;
    }
  }
  ancestors_.assign(resampled_.begin(), resampled_.begin() + m);
  x_tmp_.resize(m);
  y_tmp_.resize(m);
  const int* a = resampled_.data();
  for (int k = 0; k < m; ++k) {
    x_tmp_[k] = x_[a[k]];
    y_tmp_[k] = y_[a[k]];
  }
  x_.swap(x_tmp_);
  y_.swap(y_tmp_);
  log_w_.assign(m, -std::log(static_cast<double>(m)));
  ++resample_count_;
}

void ParticleFilter::ReplaceParticles(const std::vector<int>& indices,
                                      const std::vector<Vec2>& positions) {
  const int n = NumParticles();
  const double uniform = -std::log(static_cast<double>(n));
  for (size_t k = 0; k < indices.size(); ++k) {
    const int i = indices[k];
    x_[i] = positions[k].x();
    y_[i] = positions[k].y();
    log_w_[i] = uniform;
    ancestors_[i] = i;
  }
  const double shift = LogSumExp(log_w_);
  for (double& lw : log_w_) lw -= shift;
  ++resample_count_;
}

void ParticleFilter::AppendParticles(const std::vector<Vec2>& positions) {
  if (positions.empty()) return;
  const double uniform = -std::log(static_cast<double>(NumParticles()));
  for (const Vec2& p : positions) {
    ancestors_.push_back(NumParticles());
    x_.push_back(p.x());
    y_.push_back(p.y());
    log_w_.push_back(uniform);
  }
  const double shift = LogSumExp(log_w_);
  for (double& lw : log_w_) lw -= shift;
  ++resample_count_;
}

std::vector<double> ParticleFilter::Weights() const {
  std::vector<double> w(log_w_.size());
  for (size_t i = 0; i < w.size(); ++i) w[i] = std::exp(log_w_[i]);
  return w;
}

Vec2 ParticleFilter::Mean() const {
  double sx = 0.0, sy = 0.0, sw = 0.0;
  for (int i = 0; i < NumParticles(); ++i) {
    const double w = std::exp(log_w_[i]);
    sx += w * x_[i];
    sy += w * y_[i];
    sw += w;
  }
  return Vec2(sx / sw, sy / sw);
}

Mat2 ParticleFilter::Covariance() const {
  const Vec2 mean = Mean();
  double sxx = 0.0, sxy = 0.0, syy = 0.0, sw = 0.0;
  for (int i = 0; i < NumParticles(); ++i) {
    const double w = std::exp(log_w_[i]);
    const double dx = x_[i] - mean.x();
    const double dy = y_[i] - mean.y();
    sxx += w * dx * dx;
    sxy += w * dx * dy;
    syy += w * dy * dy;
    sw += w;
  }
  Mat2 c;
  c << sxx / sw, sxy / sw, sxy / sw, syy / sw;
  return c;
}

}  // namespace entropy_explorer::localization
