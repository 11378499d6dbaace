#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/localization/beacon.h"

namespace entropy_explorer::localization {

/// How an observed beacon is matched to a mapped one.
/// - kRadius: the report's rule, the nearest mapped beacon within a fixed radius (metres); each
///   observation on its own, so two observations of one step may take the same beacon.
/// - kMahalanobis: a chi-square gate on the squared Mahalanobis distance of the innovation,
///   d^T S^-1 d <= gate (2 dof: 9.21 = 99 %), S the sum of the observation's and the beacon's
///   covariances; the observations of one step are assigned one-to-one (AssignGreedy).
enum class Association { kRadius, kMahalanobis };

/// "radius" | "mahalanobis"; nullopt for anything else.
std::optional<Association> ParseAssociation(const std::string& name);
const char* ToString(Association association);

/// d^T S^-1 d for a 2x2 S; +inf when S is not positive definite (det <= 0 or not finite).
double SquaredMahalanobis(const Vec2& d, const Mat2& s);

/// One admissible pairing of observation `observation` with beacon `beacon`; lower `cost` is
/// better (a squared Mahalanobis distance, or a negative log-likelihood).
struct AssociationCandidate {
  int observation = 0;
  int beacon = 0;
  double cost = 0.0;
};

/// Global nearest neighbour by greedy assignment (the observations of one step are different
/// beacons, since the camera reports each beacon once): the candidates are taken in ascending
/// (cost, observation, beacon) order, each when neither its observation nor its beacon is taken
/// yet. Returns, per observation 0..num_observations-1, its beacon or -1. Candidates outside the
/// gate must be left out by the caller. Reorders `candidates`; allocates only the result.
std::vector<int> AssignGreedy(std::vector<AssociationCandidate>* candidates, int num_observations);

/// AssociateGated's verdict for an observation that takes no beacon.
constexpr int kNewBeacon = -1;
constexpr int kAmbiguous = -2;

/// Gated one-to-one association of one step's observations, at world positions `positions`
/// (metres) that share the covariance `obs_cov` (m^2; C + R_cam), with `beacons` (only the
/// confirmed ones when `confirmed_only`): AssignGreedy over the pairs whose squared Mahalanobis
/// distance with S = obs_cov + P_b is at most `gate_chi2`. Per observation the beacon index, or,
/// when it takes none, kAmbiguous if some beacon not assigned to another observation is within
/// `new_beacon_chi2` (>= gate_chi2) of it, else kNewBeacon.
std::vector<int> AssociateGated(const std::vector<Vec2>& positions, const Mat2& obs_cov,
                                const BeaconSet& beacons, double gate_chi2, double new_beacon_chi2,
                                bool confirmed_only);

/// Duplicates to merge after a step: pairs (kept, absorbed) of confirmed beacons, one of them in
/// `updated` (the beacons this step associated or created) and not both (beacons observed in
/// one step are different beacons), whose estimates agree: d^T (P_a + P_b)^-1 d <= merge_chi2
/// for d = p_a - p_b. The kept beacon is the one with more observations (the lower index on a
/// tie); every beacon is in at most one pair; pairs in ascending order of their distance.
/// merge_chi2 <= 0 gives none.
std::vector<std::pair<int, int>> FindMerges(const BeaconSet& beacons,
                                            const std::vector<int>& updated, double merge_chi2);

}  // namespace entropy_explorer::localization
