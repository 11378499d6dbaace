#include "entropy_explorer/core/localization/particle_filter.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace entropy_explorer::localization {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

std::string Joined(const ValidationErrors& errors) {
  std::ostringstream out;
  for (size_t i = 0; i < errors.size(); ++i) out << (i ? "; " : "") << errors[i];
  return out.str();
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
  if (resample != Resample::kAdaptive && resample != Resample::kAlways)
    bad("resample", static_cast<int>(resample), "must be adaptive or always");
  if (!(resample_threshold > 0.0 && resample_threshold <= 1.0))
    bad("resample_threshold", resample_threshold, "must be in (0, 1]");
  return errors;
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

std::vector<int> SystematicResample(const std::vector<double>& weights, double u0) {
  const int n = static_cast<int>(weights.size());
  std::vector<int> out(n);
  if (n == 0) return out;
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  int last_positive = n - 1;
  while (last_positive > 0 && !(weights[last_positive] > 0.0)) --last_positive;
  const double step = total / n;
  int i = 0;
  double cumulative = weights[0];
  for (int k = 0; k < n; ++k) {
    const double target = (k + u0) * step;
    // First index whose cumulative weight exceeds the pointer, so zero weights are never picked.
    while (cumulative <= target && i < last_positive) cumulative += weights[++i];
    out[k] = i;
  }
  return out;
}

ParticleFilter::ParticleFilter(const ParticleFilterConfig& config)
    : config_(config), rng_(DeriveSeed(config.seed, "particle_filter")) {
  const ValidationErrors errors = config.Validate();
  if (!errors.empty())
    throw std::invalid_argument("invalid ParticleFilterConfig: " + Joined(errors));
  Initialize(Vec2::Zero());
}

void ParticleFilter::Initialize(const Vec2& start) {
  const int n = config_.num_particles;
  x_.resize(n);
  y_.resize(n);
  for (int i = 0; i < n; ++i) {
    x_[i] = start.x() + config_.init_std_m * normal_(rng_);
    y_[i] = start.y() + config_.init_std_m * normal_(rng_);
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
  for (int i = 0; i < n; ++i) {
    x_[i] += dx + s * normal_(rng_);
    y_[i] += dy + s * normal_(rng_);
  }
}

CorrectionStats ParticleFilter::Correct(const std::vector<Vec2>& relative_observations,
                                        const BeaconSet& mapped_beacons, const Mat2& camera_cov) {
  CorrectionStats stats;
  const int n = NumParticles();
  const double r2 = config_.association_radius_m * config_.association_radius_m;
  obs_ll_.assign(n, 0.0);
  weights_.resize(n);  // per-observation scratch here; Reweight() overwrites it.

  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  if (!relative_observations.empty() && !mapped_beacons.empty()) {
    for (int i = 0; i < n; ++i) {
      lo.x() = std::min(lo.x(), x_[i]);
      hi.x() = std::max(hi.x(), x_[i]);
      lo.y() = std::min(lo.y(), y_[i]);
      hi.y() = std::max(hi.y(), y_[i]);
    }
  }

  std::vector<double> bx, by, sa, sb, sc;
  for (const Vec2& z : relative_observations) {
    const std::vector<int> candidates =
        mapped_beacons.empty()
            ? std::vector<int>()
            : BeaconsNearBox(mapped_beacons, lo + z, hi + z, config_.association_radius_m);
    if (candidates.empty()) {
      ++stats.new_beacon_observations;
      continue;
    }
    // Shorten the list with the triangle inequality: every q_i lies within `rho` of the cloud
    // centre's prediction qc, so beacon b can be some particle's nearest only when
    // |qc - b| <= d1 + 2 rho (d1: distance from qc to the nearest beacon), and can associate only
    // when |qc - b| <= r_b + rho. Usually one beacon is left, which takes the branch-free path.
    const Vec2 qc = 0.5 * (lo + hi) + z;
    const double rho = 0.5 * (hi - lo).norm();
    double d1 = std::numeric_limits<double>::infinity();
    for (int j : candidates) d1 = std::min(d1, (mapped_beacons[j].position - qc).norm());
    const double keep = std::min(d1 + 2.0 * rho, config_.association_radius_m + rho);
    bx.clear();
    by.clear();
    sa.clear();
    sb.clear();
    sc.clear();
    for (int j : candidates) {
      const BeaconEstimate& b = mapped_beacons[j];
      if ((b.position - qc).norm() > keep) continue;
      bx.push_back(b.position.x());
      by.push_back(b.position.y());
      const Mat2 s_inv = (b.covariance + camera_cov).inverse();
      sa.push_back(s_inv(0, 0));
      sb.push_back(0.5 * (s_inv(0, 1) + s_inv(1, 0)));
      sc.push_back(s_inv(1, 1));
    }
    const int m = static_cast<int>(bx.size());
    if (m == 0) {
      ++stats.new_beacon_observations;
      continue;
    }
    double* ll = weights_.data();
    int associated = 0;
    const double zx = z.x();
    const double zy = z.y();
    if (m == 1) {
      // The common case, one candidate: two vectorised passes (Eigen packets, at any -O level),
      // and a scalar pass only when some particle is out of reach.
      const Eigen::Map<const Eigen::ArrayXd> px(x_.data(), n);
      const Eigen::Map<const Eigen::ArrayXd> py(y_.data(), n);
      Eigen::Map<Eigen::ArrayXd> out(ll, n);
      const double cx = bx[0] - zx;
      const double cy = by[0] - zy;
      out = (-0.5 * sa[0]) * (px - cx).square() - sb[0] * ((px - cx) * (py - cy)) +
            (-0.5 * sc[0]) * (py - cy).square();
      const double max_d2 = ((px - cx).square() + (py - cy).square()).maxCoeff();
      if (max_d2 <= r2) {
        associated = n;
      } else {
        for (int i = 0; i < n; ++i) {
          const double dx = x_[i] - cx;
          const double dy = y_[i] - cy;
          if (dx * dx + dy * dy <= r2) {
            ++associated;
          } else {
            ll[i] = kNegInf;
          }
        }
      }
    } else {
      for (int i = 0; i < n; ++i) {
        const double qx = x_[i] + zx;
        const double qy = y_[i] + zy;
        int best = 0;
        double best_d2 = std::numeric_limits<double>::infinity();
        for (int c = 0; c < m; ++c) {
          const double dx = qx - bx[c];
          const double dy = qy - by[c];
          const double d2 = dx * dx + dy * dy;
          best = d2 < best_d2 ? c : best;
          best_d2 = std::min(d2, best_d2);
        }
        const double dx = qx - bx[best];
        const double dy = qy - by[best];
        const bool inside = best_d2 <= r2;
        const double maha = sa[best] * dx * dx + 2.0 * sb[best] * dx * dy + sc[best] * dy * dy;
        ll[i] = inside ? -0.5 * maha : kNegInf;
        associated += inside;
      }
    }
    if (associated == 0) {
      ++stats.new_beacon_observations;
      continue;
    }
    ++stats.associated_observations;
    Eigen::Map<Eigen::ArrayXd>(obs_ll_.data(), n) += Eigen::Map<const Eigen::ArrayXd>(ll, n);
  }

  if (stats.associated_observations == 0) {
    double sum_w2 = 0.0;
    for (double lw : log_w_) sum_w2 += std::exp(2.0 * lw);
    stats.n_eff = 1.0 / sum_w2;
    return stats;
  }
  const CorrectionStats reweight = Reweight(obs_ll_);
  stats.degenerate_corrections = reweight.degenerate_corrections;
  stats.resampled = reweight.resampled;
  stats.n_eff = reweight.n_eff;
  return stats;
}

CorrectionStats ParticleFilter::Reweight(const std::vector<double>& log_likelihoods) {
  CorrectionStats stats;
  const int n = NumParticles();
  weights_.resize(n);
  double m = kNegInf;
  bool has_nan = false;
  for (int i = 0; i < n; ++i) {
    const double v = log_w_[i] + log_likelihoods[i];
    weights_[i] = v;
    has_nan |= std::isnan(v);
    m = std::max(m, v);
  }
  if (has_nan || !std::isfinite(m)) {
    stats.degenerate_corrections = 1;
    double sum_w2 = 0.0;
    for (double lw : log_w_) sum_w2 += std::exp(2.0 * lw);
    stats.n_eff = 1.0 / sum_w2;
    return stats;
  }
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    weights_[i] = std::exp(weights_[i] - m);
    sum += weights_[i];
  }
  const double log_sum = std::log(sum);
  double sum_w2 = 0.0;
  const double inv_sum = 1.0 / sum;
  for (int i = 0; i < n; ++i) {
    log_w_[i] = log_w_[i] + log_likelihoods[i] - m - log_sum;
    weights_[i] *= inv_sum;
    sum_w2 += weights_[i] * weights_[i];
  }
  stats.n_eff = 1.0 / sum_w2;
  if (config_.resample == ParticleFilterConfig::Resample::kAlways ||
      stats.n_eff < config_.resample_threshold * n) {
    Resample();
    stats.resampled = 1;
  }
  return stats;
}

void ParticleFilter::Resample() {
  const int n = NumParticles();
  ancestors_ = SystematicResample(weights_, NormalSampler::Uniform(rng_));
  x_tmp_.resize(n);
  y_tmp_.resize(n);
  for (int k = 0; k < n; ++k) {
    x_tmp_[k] = x_[ancestors_[k]];
    y_tmp_[k] = y_[ancestors_[k]];
  }
  x_.swap(x_tmp_);
  y_.swap(y_tmp_);
  log_w_.assign(n, -std::log(static_cast<double>(n)));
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
