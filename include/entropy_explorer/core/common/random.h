#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace entropy_explorer {

/// Derives an independent, reproducible seed for one named random stream ("sim_motion",
/// "particle_filter", "rrt", ...) from the run's master seed (SplitMix64 over the master seed
/// mixed with an FNV-1a hash of the name). Same inputs give the same seed on every platform.
inline std::uint64_t DeriveSeed(std::uint64_t master_seed, const std::string& stream_name) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : stream_name) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  std::uint64_t z = master_seed + 0x9E3779B97F4A7C15ULL * (h | 1ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Standard normal samples that are identical on every standard library: std::normal_distribution
/// is implementation-defined, so reproducibility "to the bit" across machines needs our own
/// (Marsaglia polar method on top of the fully specified std::mt19937_64).
class NormalSampler {
 public:
  double operator()(std::mt19937_64& rng) {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = Uniform(rng) * 2.0 - 1.0;
      v = Uniform(rng) * 2.0 - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }
  /// Uniform in [0, 1) with 53 random bits, identical on every platform.
  static double Uniform(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  }

 private:
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace entropy_explorer
