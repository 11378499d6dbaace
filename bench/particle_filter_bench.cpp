#include <benchmark/benchmark.h>

#include <Eigen/LU>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/localization/fast_slam.h"
#include "entropy_explorer/core/localization/likelihood_field.h"
#include "entropy_explorer/core/localization/particle_filter.h"
#include "entropy_explorer/core/localization/recovery.h"
#include "entropy_explorer/core/localization/slam.h"

namespace entropy_explorer::localization {
namespace {

constexpr int kParticles = 1000;
constexpr int kFrames = 64;
const Mat2 kCameraCov = 0.01 * Mat2::Identity();

/// Beacons on a ring of radius 3 m around the robot at the origin; `frames` of noisy relative
/// observations of the first `visible` of them (camera sigma 0.1 m), cycled by the benchmarks.
struct Scene {
  BeaconSet beacons;
  std::vector<std::vector<Vec2>> frames;
};

Scene MakeScene(int mapped, int visible) {
  Scene s;
  std::mt19937_64 rng(42);
  NormalSampler normal;
  for (int j = 0; j < mapped; ++j) {
    const double a = 2.0 * M_PI * j / mapped;
    BeaconEstimate b;
    b.id = j;
    b.position = Vec2(3.0 * std::cos(a), 3.0 * std::sin(a)) * (1.0 + 0.5 * (j % 3));
    b.covariance = 0.004 * Mat2::Identity();
    b.observation_count = 10;
    s.beacons.push_back(b);
  }
  for (int f = 0; f < kFrames; ++f) {
    std::vector<Vec2> obs;
    for (int j = 0; j < visible; ++j) {
      const int b = (j * mapped / visible + f) % mapped;
      obs.push_back(s.beacons[b].position + 0.1 * Vec2(normal(rng), normal(rng)));
    }
    s.frames.push_back(obs);
  }
  return s;
}

ParticleFilterConfig BenchConfig() {
  ParticleFilterConfig c;
  c.num_particles = kParticles;
  c.resample = ParticleFilterConfig::Resample::kAlways;  // every update pays for resampling
  c.seed = 1;
  return c;
}

void BM_ParticleFilter_Update(benchmark::State& state) {
  const Scene scene = MakeScene(10, 10);
  ParticleFilter pf(BenchConfig());
  pf.Initialize(Vec2::Zero());
  int f = 0;
  for (auto _ : state) {
    pf.Predict(Vec2::Zero());
    const CorrectionStats s = pf.Correct(scene.frames[f], scene.beacons, kCameraCov);
    benchmark::DoNotOptimize(s);
    f = (f + 1) % kFrames;
  }
  state.counters["particle_updates_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kParticles, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParticleFilter_Update)->Unit(benchmark::kMicrosecond);

/// The straightforward array-of-structs filter the SoA one is measured against: same model, same
/// noise generator, same systematic resampling; per particle and observation it scans every
/// beacon and inverts S, normalises with exp, copies the particle structs on resampling.
class NaiveParticleFilter {
 public:
  struct Particle {
    Vec2 p;
    double log_w;
  };

  explicit NaiveParticleFilter(const ParticleFilterConfig& c) : config_(c), rng_(c.seed) {
    particles_.resize(c.num_particles);
    for (Particle& q : particles_) {
      q.p = c.init_std_m * Vec2(normal_(rng_), normal_(rng_));
      q.log_w = -std::log(static_cast<double>(c.num_particles));
    }
  }

  void Predict(const Vec2& u) {
    for (Particle& q : particles_) {
      q.p += u + config_.process_noise_std_m * Vec2(normal_(rng_), normal_(rng_));
    }
  }

  void Correct(const std::vector<Vec2>& obs, const BeaconSet& beacons, const Mat2& r) {
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<int> associated(obs.size(), 0);
    std::vector<std::vector<double>> ll(obs.size(), std::vector<double>(particles_.size()));
    for (size_t i = 0; i < particles_.size(); ++i) {
      for (size_t o = 0; o < obs.size(); ++o) {
        const Vec2 q = particles_[i].p + obs[o];
        int best = -1;
        double best_d = config_.association_radius_m;
        for (size_t j = 0; j < beacons.size(); ++j) {
          const double d = (q - beacons[j].position).norm();
          if (d <= best_d) {
            best_d = d;
            best = static_cast<int>(j);
          }
        }
        if (best < 0) {
          ll[o][i] = -inf;
          continue;
        }
        const Vec2 d = q - beacons[best].position;
        ll[o][i] = -0.5 * d.dot((beacons[best].covariance + r).inverse() * d);
        ++associated[o];
      }
    }
    std::vector<double> log_w(particles_.size());
    for (size_t i = 0; i < particles_.size(); ++i) {
      log_w[i] = particles_[i].log_w;
      for (size_t o = 0; o < obs.size(); ++o) {
        if (associated[o] > 0) log_w[i] += ll[o][i];
      }
    }
    const double lse = LogSumExp(log_w);
    if (!std::isfinite(lse)) return;
    std::vector<double> w(particles_.size());
    for (size_t i = 0; i < w.size(); ++i) w[i] = std::exp(log_w[i] - lse);
    const std::vector<int> idx = SystematicResample(w, NormalSampler::Uniform(rng_));
    std::vector<Particle> next;
    for (int k : idx) next.push_back({particles_[k].p, -std::log(static_cast<double>(w.size()))});
    particles_ = next;
  }

  const std::vector<Particle>& particles() const { return particles_; }

 private:
  ParticleFilterConfig config_;
  std::mt19937_64 rng_;
  NormalSampler normal_;
  std::vector<Particle> particles_;
};

void BM_ParticleFilter_UpdateNaiveAoS(benchmark::State& state) {
  const Scene scene = MakeScene(10, 10);
  NaiveParticleFilter pf(BenchConfig());
  int f = 0;
  for (auto _ : state) {
    pf.Predict(Vec2::Zero());
    pf.Correct(scene.frames[f], scene.beacons, kCameraCov);
    benchmark::DoNotOptimize(pf.particles().data());
    f = (f + 1) % kFrames;
  }
  state.counters["particle_updates_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kParticles, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParticleFilter_UpdateNaiveAoS)->Unit(benchmark::kMicrosecond);

/// FastSLAM 1.0 full filter: predict + per-particle association/EKF over 30 mapped landmarks
/// with 10 of them in view + weights + resampling.
void BM_FastSlam_Update(benchmark::State& state) {
  const Scene scene = MakeScene(30, 10);
  BeaconMapperConfig mc;
  mc.type = BeaconMapperType::kFastSlam;
  FastSlam fs(BenchConfig(), mc);
  fs.Initialize(Vec2::Zero());
  std::vector<Vec2> all;
  for (const BeaconEstimate& b : scene.beacons) all.push_back(b.position);
  for (int k = 0; k < 5; ++k) fs.Correct(all, kCameraCov);  // every particle maps all 30
  if (fs.Beacons().size() != 30u) state.SkipWithError("warm-up did not map 30 landmarks");
  int f = 0;
  for (auto _ : state) {
    fs.Predict(Vec2::Zero());
    const CorrectionStats s = fs.Correct(scene.frames[f], kCameraCov);
    benchmark::DoNotOptimize(s);
    f = (f + 1) % kFrames;
  }
  state.counters["particle_updates_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kParticles, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FastSlam_Update)->Unit(benchmark::kMicrosecond);

/// One full Slam::Step (predict, correct, mapper update) per mapper, 10 beacons in view, after
/// the map has been built: the per-step cost the localization nodelet pays.
void BM_Slam_Step(benchmark::State& state, BeaconMapperType type) {
  const Scene scene = MakeScene(10, 10);
  SlamConfig c;
  c.mapper.type = type;
  Slam slam(c, Vec2::Zero());
  for (int k = 0; k < 30; ++k) slam.Step(Vec2::Zero(), scene.frames[k % kFrames], kCameraCov);
  int f = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(slam.Step(Vec2::Zero(), scene.frames[f], kCameraCov));
    f = (f + 1) % kFrames;
  }
}
BENCHMARK_CAPTURE(BM_Slam_Step, kalman, BeaconMapperType::kKalman)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Slam_Step, particle, BeaconMapperType::kParticle)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Slam_Step, hybrid, BeaconMapperType::kHybrid)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Slam_Step, fastslam, BeaconMapperType::kFastSlam)
    ->Unit(benchmark::kMicrosecond);

/// A 20 x 14 m room (walls and three boxes, every cell certain) in a 0.1 m log-odds grid, its
/// likelihood field, and 30 beams of a scan from (10, 7) ray-marched through it (up to 15 m, so
/// that all 30 return).
struct LidarScene {
  LidarScene() : grid(Info()), field(LikelihoodFieldConfig()) {
    auto wall = [this](double x0, double y0, double x1, double y1) {
      for (double x = x0; x <= x1 + 1e-9; x += 0.05) {
        for (double y = y0; y <= y1 + 1e-9; y += 0.05) {
          grid.SetLogOdds(grid.info().WorldToCell(Vec2(x, y)), 8.0f);
        }
      }
    };
    for (int i = 0; i < grid.info().NumCells(); ++i) {
      grid.SetLogOdds(grid.info().CellOfIndex(i), -5.0f);
    }
    wall(0.0, 0.0, 20.0, 0.0);
    wall(0.0, 14.0, 20.0, 14.0);
    wall(0.0, 0.0, 0.0, 14.0);
    wall(20.0, 0.0, 20.0, 14.0);
    wall(6.0, 5.0, 7.0, 9.0);
    wall(12.0, 2.0, 14.0, 3.0);
    wall(13.0, 8.0, 13.5, 12.0);
    field.Update(grid, nullptr);
    const Vec2 origin(10.0, 7.0);
    for (int j = 0; j < 30; ++j) {
      const double a = -M_PI + j * 2.0 * M_PI / 30.0;
      const Vec2 dir(std::cos(a), std::sin(a));
      for (double r = 0.1; r < 15.0; r += 0.01) {
        const Cell c = grid.info().WorldToCell(origin + r * dir);
        if (grid.LogOdds(c) >= 2.0f) {
          beams.x.push_back(r * dir.x());
          beams.y.push_back(r * dir.y());
          break;
        }
      }
    }
  }
  static GridInfo Info() {
    GridInfo info;
    info.width = 210;
    info.height = 150;
    info.resolution_m = 0.1;
    info.origin = Vec2(-0.5, -0.5);
    return info;
  }
  mapping::OccupancyGrid grid;
  LikelihoodField field;
  BeamEndpoints beams;
};

/// One step of the filter with both sensors: predict, the LiDAR term of 30 beams for 1000
/// particles from the likelihood field's table, and the correction against 10 beacons with it.
template <bool kNaive>
void ParticleFilterUpdateLidar(benchmark::State& state) {
  const Scene scene = MakeScene(10, 10);
  static const LidarScene lidar;
  ParticleFilter pf(BenchConfig());
  pf.Initialize(Vec2(10.0, 7.0));
  std::vector<double> ll(kParticles);
  int f = 0;
  for (auto _ : state) {
    pf.Predict(Vec2::Zero());
    if (kNaive) {
      lidar.field.LogLikelihoodsBruteForce(pf.x().data(), pf.y().data(), kParticles, 0.0,
                                           lidar.beams, ll.data());
    } else {
      lidar.field.LogLikelihoods(pf.x().data(), pf.y().data(), kParticles, 0.0, nullptr,
                                 lidar.beams, ll.data());
    }
    const CorrectionStats s = pf.Correct(scene.frames[f], scene.beacons, kCameraCov, &ll);
    benchmark::DoNotOptimize(s);
    f = (f + 1) % kFrames;
  }
  state.counters["beams"] = lidar.beams.size();
  state.counters["particle_updates_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kParticles, benchmark::Counter::kIsRate);
}

void BM_ParticleFilter_UpdateLidar(benchmark::State& state) {
  ParticleFilterUpdateLidar<false>(state);
}
BENCHMARK(BM_ParticleFilter_UpdateLidar)->Unit(benchmark::kMicrosecond);

/// The same step with each endpoint's nearest obstacle found by a brute-force search over every
/// obstacle cell (per beam, per particle): the baseline of the table.
void BM_ParticleFilter_UpdateLidarNaive(benchmark::State& state) {
  ParticleFilterUpdateLidar<true>(state);
}
BENCHMARK(BM_ParticleFilter_UpdateLidarNaive)->Unit(benchmark::kMicrosecond);

/// One recovering step's candidate scoring (ProposePoses, the default 2000 random + 200 near
/// cells and every beacon - observation pair) in the 20 x 14 m room with 10 confirmed beacons,
/// 3 of them observed from (10, 7); expected_beacons:1 adds the unseen-beacon check (a line of
/// sight traced for every candidate and every unmatched beacon in range), :0 is the rule off,
/// the baseline.
void BM_ProposePoses(benchmark::State& state) {
  static const LidarScene lidar;
  RecoveryConfig config;
  if (state.range(0) == 0) config.expected_beacon_misses = 0;
  BeaconSet beacons;
  for (int k = 0; k < 10; ++k) {
    BeaconEstimate b;
    b.position = Vec2(1.5 + 1.9 * k, k % 2 == 0 ? 1.5 : 12.5);
    b.covariance = 0.01 * Mat2::Identity();
    b.confirmed = true;
    beacons.push_back(b);
  }
  const Vec2 at(10.0, 7.0);
  const std::vector<Vec2> seen = {beacons[0].position - at, beacons[3].position - at,
                                  beacons[6].position - at};
  std::mt19937_64 rng(7);
  std::size_t candidates = 0;
  for (auto _ : state) {
    double current = 0.0;
    const std::vector<Candidate> out = ProposePoses(config, lidar.field, lidar.beams, seen, beacons,
                                                    kCameraCov, 9.21, at, &current, rng);
    candidates = out.size();
    benchmark::DoNotOptimize(current);
  }
  state.counters["candidates_kept"] = static_cast<double>(candidates);
}
BENCHMARK(BM_ProposePoses)->Arg(1)->Arg(0)->ArgNames({"expected_beacons"})
    ->Unit(benchmark::kMicrosecond);

/// One incremental likelihood field update after a scan-sized burst of obstacle edits, against
/// the full rebuild it replaces (same grid).
void BM_LikelihoodField_Update(benchmark::State& state) {
  const bool incremental = state.range(0) != 0;
  LidarScene scene;
  std::vector<int> touched;
  int k = 0;
  for (auto _ : state) {
    touched.clear();
    for (int i = 0; i < 20; ++i) {
      // 20 cells in a 4 x 3 m patch, each flipped between obstacle and free.
      const Cell c(60 + (k * 13 + i * 3) % 40, 40 + (k * 7 + i) % 30);
      scene.grid.SetLogOdds(c, scene.grid.LogOdds(c) >= 2.0f ? -5.0f : 8.0f);
      touched.push_back(scene.grid.info().Index(c));
    }
    scene.field.Update(scene.grid, incremental ? &touched : nullptr);
    ++k;
  }
  state.counters["obstacle_cells"] = scene.field.obstacle_cells();
}
BENCHMARK(BM_LikelihoodField_Update)->Arg(1)->Arg(0)->ArgNames({"incremental"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace entropy_explorer::localization

BENCHMARK_MAIN();
