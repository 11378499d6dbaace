#include "entropy_explorer/core/localization/beacon_association.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace entropy_explorer::localization {

std::optional<Association> ParseAssociation(const std::string& name) {
  if (name == "radius") return Association::kRadius;
  if (name == "mahalanobis") return Association::kMahalanobis;
  return std::nullopt;
}

const char* ToString(Association association) {
  switch (association) {
    case Association::kRadius:
      return "radius";
    case Association::kMahalanobis:
      return "mahalanobis";
  }
  return "unknown";
}

double SquaredMahalanobis(const Vec2& d, const Mat2& s) {
  const double s01 = 0.5 * (s(0, 1) + s(1, 0));
  const double det = s(0, 0) * s(1, 1) - s01 * s01;
  if (!(det > 0.0) || !std::isfinite(det) || !(s(0, 0) > 0.0))
    return std::numeric_limits<double>::infinity();
  return (s(1, 1) * d.x() * d.x() - 2.0 * s01 * d.x() * d.y() + s(0, 0) * d.y() * d.y()) / det;
}

std::vector<int> AssignGreedy(std::vector<AssociationCandidate>* candidates, int num_observations) {
  std::sort(candidates->begin(), candidates->end(),
            [](const AssociationCandidate& a, const AssociationCandidate& b) {
              return std::tie(a.cost, a.observation, a.beacon) <
                     std::tie(b.cost, b.observation, b.beacon);
            });
  std::vector<int> assigned(num_observations, -1);
  std::vector<int> taken;
  for (const AssociationCandidate& c : *candidates) {
    if (assigned[c.observation] >= 0) continue;
    if (std::find(taken.begin(), taken.end(), c.beacon) != taken.end()) continue;
    assigned[c.observation] = c.beacon;
    taken.push_back(c.beacon);
  }
  return assigned;
}

std::vector<int> AssociateGated(const std::vector<Vec2>& positions, const Mat2& obs_cov,
                                const BeaconSet& beacons, double gate_chi2, double new_beacon_chi2,
                                bool confirmed_only) {
  const int num_obs = static_cast<int>(positions.size());
  std::vector<AssociationCandidate> gated;
  std::vector<AssociationCandidate> near;  // within new_beacon_chi2
  for (int o = 0; o < num_obs; ++o) {
    for (int j = 0; j < static_cast<int>(beacons.size()); ++j) {
      const BeaconEstimate& b = beacons[j];
      if (confirmed_only && !b.confirmed) continue;
      const double d2 = SquaredMahalanobis(positions[o] - b.position, obs_cov + b.covariance);
      if (d2 <= new_beacon_chi2) near.push_back({o, j, d2});
      if (d2 <= gate_chi2) gated.push_back({o, j, d2});
    }
  }
  std::vector<int> assigned = AssignGreedy(&gated, num_obs);
  std::vector<int> owner(beacons.size(), -1);
  for (int o = 0; o < num_obs; ++o) {
    if (assigned[o] >= 0) owner[assigned[o]] = o;
  }
  for (const AssociationCandidate& c : near) {
    if (assigned[c.observation] < 0 && owner[c.beacon] < 0) assigned[c.observation] = kAmbiguous;
  }
  return assigned;
}

std::vector<std::pair<int, int>> FindMerges(const BeaconSet& beacons,
                                            const std::vector<int>& updated, double merge_chi2) {
  std::vector<std::pair<int, int>> merges;
  if (!(merge_chi2 > 0.0)) return merges;
  const int m = static_cast<int>(beacons.size());
  std::vector<char> is_updated(m, 0);
  for (int j : updated) is_updated[j] = 1;
  std::vector<AssociationCandidate> close;  // observation = kept, beacon = absorbed
  for (int a : updated) {
    if (!beacons[a].confirmed) continue;
    for (int b = 0; b < m; ++b) {
      if (is_updated[b] || !beacons[b].confirmed) continue;
      const double d2 = SquaredMahalanobis(beacons[a].position - beacons[b].position,
                                           beacons[a].covariance + beacons[b].covariance);
      if (!(d2 <= merge_chi2)) continue;
      const bool a_kept = beacons[a].observation_count > beacons[b].observation_count ||
                          (beacons[a].observation_count == beacons[b].observation_count && a < b);
      close.push_back(a_kept ? AssociationCandidate{a, b, d2} : AssociationCandidate{b, a, d2});
    }
  }
  std::sort(close.begin(), close.end(),
            [](const AssociationCandidate& x, const AssociationCandidate& y) {
              return std::tie(x.cost, x.observation, x.beacon) <
                     std::tie(y.cost, y.observation, y.beacon);
            });
  std::vector<char> used(m, 0);
  for (const AssociationCandidate& c : close) {
    if (used[c.observation] || used[c.beacon]) continue;
    used[c.observation] = used[c.beacon] = 1;
    merges.emplace_back(c.observation, c.beacon);
  }
  return merges;
}

}  // namespace entropy_explorer::localization
