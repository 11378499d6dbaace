#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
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
  /// Uniform in [0, 1) with 53 random bits, identical on every platform. `Engine` is
  /// std::mt19937_64 or BlockMt19937_64 (the same sequence).
  template <class Engine>
  static double Uniform(Engine& rng) {
    return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  }

 private:
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// The 64-bit Mersenne Twister, bit-identical to std::mt19937_64 (same seeding, same sequence of
/// draws: a test compares them), but refilled a block of 312 draws at a time, the twist and the
/// tempering each in one loop over the block, so a draw costs a few instructions instead of
/// libstdc++'s per-draw tempering call. Satisfies UniformRandomBitGenerator. Not thread-safe.
class BlockMt19937_64 {
 public:
  using result_type = std::uint64_t;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  static constexpr result_type default_seed = 5489u;

  explicit BlockMt19937_64(result_type seed_value = default_seed) { seed(seed_value); }

  /// std::mt19937_64's seeding: x_0 = seed, x_i = f (x_{i-1} ^ (x_{i-1} >> 62)) + i.
  void seed(result_type seed_value) {
    state_[0] = seed_value;
    for (int i = 1; i < kN; ++i)
      state_[i] = 6364136223846793005ULL * (state_[i - 1] ^ (state_[i - 1] >> 62)) +
                  static_cast<result_type>(i);
    next_ = kN;
  }

  result_type operator()() {
    if (next_ == kN) Refill();
    return block_[next_++];
  }

  /// Advances by `count` draws.
  void discard(unsigned long long count) {
    for (; count > 0; --count) (*this)();
  }

 private:
  static constexpr int kN = 312;
  static constexpr int kM = 156;
  static constexpr result_type kUpper = ~result_type{0} << 31;
  static constexpr result_type kLower = ~kUpper;
  static constexpr result_type kMatrixA = 0xB5026F5AA96619E9ULL;

  static result_type Twisted(result_type x_i, result_type x_next, result_type x_m) {
    const result_type y = (x_i & kUpper) | (x_next & kLower);
    return x_m ^ (y >> 1) ^ ((0 - (y & 1)) & kMatrixA);
  }

  void Refill() {
    result_type* x = state_.data();
    for (int i = 0; i < kN - kM; ++i) x[i] = Twisted(x[i], x[i + 1], x[i + kM]);
    for (int i = kN - kM; i < kN - 1; ++i) x[i] = Twisted(x[i], x[i + 1], x[i + kM - kN]);
    x[kN - 1] = Twisted(x[kN - 1], x[0], x[kM - 1]);
    for (int i = 0; i < kN; ++i) {
      result_type y = x[i];
      y ^= (y >> 29) & 0x5555555555555555ULL;
      y ^= (y << 17) & 0x71D67FFFEDA60000ULL;
      y ^= (y << 37) & 0xFFF7EEE000000000ULL;
      y ^= y >> 43;
      block_[i] = y;
    }
    next_ = 0;
  }

  std::array<result_type, kN> state_;
  std::array<result_type, kN> block_;
  int next_ = kN;
};

/// Standard normal samples by the ziggurat method (Marsaglia and Tsang, "The Ziggurat Method for
/// Generating Random Variables", J. Stat. Softw. 5(8), 2000), 256 layers over exp(-x^2/2): one
/// std::mt19937_64 draw per sample in 98.8 % of the cases (8 bits pick the layer, 1 the sign, the
/// top 53 the position in the layer), a wedge test with exp() or Marsaglia's exponential tail
/// beyond R = 3.6541528853610088 otherwise. Several times faster than NormalSampler and, like it,
/// reproducible from the seed: the tables are built once from exp/log/sqrt of fixed constants and
/// the sampler holds no state, so a sample depends only on the generator's draws. Its streams
/// differ from NormalSampler's (both are exact N(0, 1) samplers). Thread-safe (the tables are
/// immutable after the first use).
class ZigguratNormalSampler {
 public:
  static constexpr int kLayers = 256;
  /// Right edge of the base layer; samples beyond it come from the tail algorithm.
  static constexpr double kTailStart = 3.6541528853610088;
  /// Area of every layer, R f(R) + integral of f beyond R for the base layer, f(x) = exp(-x^2/2).
  static constexpr double kLayerArea = 4.928673233974658e-3;

  /// `Engine` is std::mt19937_64 or BlockMt19937_64 (the same samples from the same seed).
  template <class Engine>
  double operator()(Engine& rng) const {
    return Sample(rng, T());
  }

  /// Writes `count` samples to out[0..count-1]; same values as `count` calls of operator().
  template <class Engine>
  void Fill(Engine& rng, double* out, int count) const {
    const Tables& t = T();
    for (int k = 0; k < count; ++k) out[k] = Sample(rng, t);
  }

  /// Layer edges x_0 > x_1 = R > ... > x_256 = 0 (x_0 = area / f(R), the base layer's width).
  static double Edge(int i) { return T().edge[i]; }

 private:
  struct Tables {
    std::array<double, kLayers + 1> edge;
    std::array<double, kLayers + 1> f;
    /// x_i 2^-53: the sample for 53-bit integer u is u * width[i].
    std::array<double, kLayers> width;
    /// Accept without further test when u < accept[i] (x < x_{i+1}: inside the curve).
    std::array<std::uint64_t, kLayers> accept;
  };

  static const Tables& T() {
    static const Tables tables = MakeTables();
    return tables;
  }

  template <class Engine>
  static double Sample(Engine& rng, const Tables& t) {
    for (;;) {
      const std::uint64_t bits = rng();
      const int layer = static_cast<int>(bits & 0xFF);
      const std::uint64_t u = bits >> 11;
      const double x = static_cast<double>(u) * t.width[layer];
      // Bit 8 becomes the sign bit (bit 63) without a branch: the sign is a coin flip, which a
      // branch would mispredict half of the time.
      const std::uint64_t sign = (bits & 0x100) << 55;
      if (u < t.accept[layer]) return WithSign(x, sign);
      const double y = Slow(rng, t, layer, x);
      if (y >= 0.0) return WithSign(y, sign);
    }
  }

  static double WithSign(double magnitude, std::uint64_t sign_bit) {
    std::uint64_t b;
    std::memcpy(&b, &magnitude, sizeof b);
    b ^= sign_bit;
    std::memcpy(&magnitude, &b, sizeof b);
    return magnitude;
  }

  static double Density(double x) { return std::exp(-0.5 * x * x); }

  static Tables MakeTables() {
    Tables t{};
    t.edge[0] = kLayerArea / Density(kTailStart);
    t.edge[1] = kTailStart;
    for (int i = 1; i < kLayers - 1; ++i)
      t.edge[i + 1] = std::sqrt(-2.0 * std::log(Density(t.edge[i]) + kLayerArea / t.edge[i]));
    t.edge[kLayers] = 0.0;
    for (int i = 0; i <= kLayers; ++i) t.f[i] = Density(t.edge[i]);
    constexpr double kTwo53 = 9007199254740992.0;
    for (int i = 0; i < kLayers; ++i) {
      t.width[i] = t.edge[i] / kTwo53;
      t.accept[i] = static_cast<std::uint64_t>(t.edge[i + 1] / t.edge[i] * kTwo53);
    }
    return t;
  }

  // The rare cases: the tail beyond R (base layer) or the wedge between the layer's rectangle and
  // the curve. Returns the magnitude, or -1 to start over with a new draw.
  template <class Engine>
  static double Slow(Engine& rng, const Tables& t, int layer, double x) {
    if (layer == 0) {
      // Marsaglia (1964): x = -ln(u1) / R, y = -ln(u2), accept when 2y > x^2; return R + x.
      for (;;) {
        const double a = -std::log(1.0 - NormalSampler::Uniform(rng)) / kTailStart;
        const double b = -std::log(1.0 - NormalSampler::Uniform(rng));
        if (2.0 * b > a * a) return kTailStart + a;
      }
    }
    const double y = t.f[layer] + NormalSampler::Uniform(rng) * (t.f[layer + 1] - t.f[layer]);
    return y < Density(x) ? x : -1.0;
  }
};

}  // namespace entropy_explorer
