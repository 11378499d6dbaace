#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "entropy_explorer/core/localization/beacon_mapper.h"

namespace entropy_explorer::localization {

/// The report's particle-cluster beacon mapper. For each observation z the cluster is
/// {p_i + z} over all particles; every point votes for its nearest known beacon within r_b; the
/// beacon with the most votes takes the cluster when its votes reach vote_fraction (1/2) of the
/// cluster, otherwise the cluster becomes a new beacon. A beacon's estimate is the mean and
/// (1/n) covariance of its points, which are a uniform reservoir sample (Vitter's algorithm R,
/// seeded) of every point it has taken, at most reservoir_size of them.
///
/// With kMahalanobis association the cluster is summarised as the Gaussian (p̂ + z, C + R_cam) and
/// AssociateGated assigns it instead of the vote. The life cycle is KalmanBeaconMapper's:
/// tentative until confirm_observations, dropped after tentative_timeout_steps unseen, duplicates
/// merged (the absorbed beacon's points join the kept one's reservoir; a Kalman-fused beacon on
/// either side fuses the two Gaussians instead).
///
/// With `kalman_after_observations` > 0 (the hybrid mapper) a beacon that has taken that many
/// observations freezes its cluster's mean/covariance and continues with the Kalman fusion of
/// KalmanBeaconMapper (p_o = p̂ + z, P_o = C + R_cam), dropping its points.
class ParticleBeaconMapper : public BeaconMapper {
 public:
  /// Throws std::invalid_argument when `config` does not validate.
  explicit ParticleBeaconMapper(const BeaconMapperConfig& config)
      : ParticleBeaconMapper(config, 0) {}

  void Update(const std::vector<Vec2>& relative_observations, const ParticleFilter& pf,
              const Mat2& camera_cov) override;
  BeaconSet Beacons() const override;

  /// Points currently stored for beacon `index` (0 once it switched to Kalman fusion).
  int StoredPoints(int index) const { return static_cast<int>(beacons_[index].points.size()); }

 protected:
  ParticleBeaconMapper(const BeaconMapperConfig& config, int kalman_after_observations);

 private:
  struct Beacon {
    BeaconEstimate estimate;
    bool kalman = false;
    std::vector<Vec2> points;
    std::uint64_t points_seen = 0;
    // Running sums of the stored points relative to `anchor` (keeps the sums small).
    Vec2 anchor = Vec2::Zero();
    Vec2 sum = Vec2::Zero();
    Mat2 sum_outer = Mat2::Zero();
    int last_seen_step = 0;
  };

  void AddPoint(Beacon* beacon, const Vec2& p);
  static void RefreshEstimate(Beacon* beacon);
  // Fills cluster_ with {p_i + z}.
  void MakeCluster(const ParticleFilter& pf, const Vec2& z);
  // The beacon index each observation's cluster votes for (kRadius), or -1 for a new beacon.
  int Vote(const ParticleFilter& pf, const Vec2& lo, const Vec2& hi, const Vec2& z);
  // Adds the cluster_ of one observation to beacon `index` (-1: a new beacon); returns its index.
  int TakeCluster(int index, const Vec2& position, const Mat2& obs_cov, const Mat2& camera_cov);
  void Maintain(const std::vector<int>& updated, const Mat2& camera_cov);
  BeaconSet Estimates() const { return Beacons(); }

  BeaconMapperConfig config_;
  int kalman_after_observations_;
  std::mt19937_64 rng_;
  std::vector<Beacon> beacons_;
  std::vector<Vec2> cluster_;
  int step_ = 0;
  int next_id_ = 0;
};

}  // namespace entropy_explorer::localization
