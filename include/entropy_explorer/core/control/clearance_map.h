#pragma once

#include <cstdint>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::control {

/// Distance from any point to the nearest mapped obstacle, from a Euclidean distance transform
/// (cv::distanceTransform, exact L2) of the obstacle cells of an occupancy grid. The value at a
/// cell centre is the distance to the nearest obstacle cell centre minus half a cell (the
/// obstacle's face lies between the two centres; exact for walls along cell edges), 0 in an
/// obstacle cell. Between centres the values are interpolated bilinearly; outside the grid the
/// value of the nearest in-grid point minus the distance to it (the field is 1-Lipschitz). With
/// no obstacle in the map every clearance is +infinity. Not thread-safe.
class ClearanceMap {
 public:
  /// Replaces the map by an obstacle mask (1 = obstacle, info.NumCells() entries, row-major as
  /// GridInfo). Returns false and keeps the previous map when the size does not match `info`
  /// or the resolution is not finite and > 0.
  bool SetObstacles(const GridInfo& info, const std::vector<std::uint8_t>& obstacle);

  /// SetObstacles() with obstacle = known and P(occupied) > occupied_threshold (`known` empty =
  /// every cell known, NaN probabilities are never obstacles). Returns false and keeps the
  /// previous map when the sizes do not match `info`.
  bool SetProbabilities(const GridInfo& info, const std::vector<float>& probability,
                        const std::vector<std::uint8_t>& known, double occupied_threshold);

  bool has_map() const { return has_map_; }
  const GridInfo& info() const { return info_; }
  /// Obstacle cells of the current map.
  int obstacle_cells() const { return obstacle_cells_; }

  /// Clearance of point `p` (map frame), metres, >= 0; +infinity without a map or obstacles
  /// and for a non-finite `p`.
  double Clearance(const Vec2& p) const;

  /// Unit direction in which Clearance() grows at `p` (central differences over half a cell);
  /// zero without a map, where the field is flat or for a non-finite `p`.
  Vec2 Gradient(const Vec2& p) const;

 private:
  double At(int x, int y) const {
    return clearance_m_[static_cast<std::size_t>(y) * info_.width + x];
  }

  GridInfo info_;
  std::vector<float> clearance_m_;
  bool has_map_ = false;
  int obstacle_cells_ = 0;
};

}  // namespace entropy_explorer::control
