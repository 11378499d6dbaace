#include "entropy_explorer/core/control/clearance_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace entropy_explorer::control {

bool ClearanceMap::SetObstacles(const GridInfo& info, const std::vector<std::uint8_t>& obstacle) {
  if (info.width <= 0 || info.height <= 0 || !std::isfinite(info.resolution_m) ||
      info.resolution_m <= 0.0 || !info.origin.allFinite() ||
      obstacle.size() != static_cast<std::size_t>(info.NumCells())) {
    return false;
  }
  // distanceTransform measures to the nearest zero pixel: obstacles are 0, the rest 1.
  cv::Mat free_mask(info.height, info.width, CV_8U);
  int obstacles = 0;
  for (int y = 0; y < info.height; ++y) {
    std::uint8_t* row = free_mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < info.width; ++x) {
      const bool occupied = obstacle[static_cast<std::size_t>(y) * info.width + x] != 0;
      row[x] = occupied ? 0 : 1;
      obstacles += occupied ? 1 : 0;
    }
  }
  info_ = info;
  obstacle_cells_ = obstacles;
  has_map_ = true;
  clearance_m_.assign(static_cast<std::size_t>(info.NumCells()),
                      std::numeric_limits<float>::infinity());
  if (obstacles == 0) return true;
  cv::Mat dist;
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const double half_cell = 0.5 * info.resolution_m;
  for (int y = 0; y < info.height; ++y) {
    const float* row = dist.ptr<float>(y);
    for (int x = 0; x < info.width; ++x) {
      const double d = row[x] > 0.0f ? row[x] * info.resolution_m - half_cell : 0.0;
      clearance_m_[static_cast<std::size_t>(y) * info.width + x] = static_cast<float>(d);
    }
  }
  return true;
}

bool ClearanceMap::SetProbabilities(const GridInfo& info, const std::vector<float>& probability,
                                    const std::vector<std::uint8_t>& known,
                                    double occupied_threshold) {
  const std::size_t n = static_cast<std::size_t>(std::max(0, info.NumCells()));
  if (probability.size() != n || (!known.empty() && known.size() != n)) return false;
  std::vector<std::uint8_t> obstacle(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool is_known = known.empty() || known[i] != 0;
    obstacle[i] = is_known && probability[i] > occupied_threshold ? 1 : 0;  // NaN > t is false
  }
  return SetObstacles(info, obstacle);
}

double ClearanceMap::Clearance(const Vec2& p) const {
  if (!has_map_ || obstacle_cells_ == 0 || !p.allFinite()) {
    return std::numeric_limits<double>::infinity();
  }
  // Continuous cell coordinates with the centre of cell (0, 0) at (0, 0).
  const double res = info_.resolution_m;
  const double gx = (p.x() - info_.origin.x()) / res - 0.5;
  const double gy = (p.y() - info_.origin.y()) / res - 0.5;
  const double cx = std::clamp(gx, 0.0, static_cast<double>(info_.width - 1));
  const double cy = std::clamp(gy, 0.0, static_cast<double>(info_.height - 1));
  const double outside_m = std::hypot(gx - cx, gy - cy) * res;
  const int x0 = std::min(static_cast<int>(cx), std::max(0, info_.width - 2));
  const int y0 = std::min(static_cast<int>(cy), std::max(0, info_.height - 2));
  const int x1 = std::min(x0 + 1, info_.width - 1);
  const int y1 = std::min(y0 + 1, info_.height - 1);
  const double fx = cx - x0;
  const double fy = cy - y0;
  const double bottom = (1.0 - fx) * At(x0, y0) + fx * At(x1, y0);
  const double top = (1.0 - fx) * At(x0, y1) + fx * At(x1, y1);
  const double value = (1.0 - fy) * bottom + fy * top - outside_m;
  return std::max(0.0, value);
}

Vec2 ClearanceMap::Gradient(const Vec2& p) const {
  if (!has_map_ || obstacle_cells_ == 0 || !p.allFinite()) return Vec2::Zero();
  const double h = 0.5 * info_.resolution_m;
  const Vec2 g(Clearance(p + Vec2(h, 0.0)) - Clearance(p - Vec2(h, 0.0)),
               Clearance(p + Vec2(0.0, h)) - Clearance(p - Vec2(0.0, h)));
  const double norm = g.norm();
  if (!std::isfinite(norm) || norm < 1e-9) return Vec2::Zero();
  return g / norm;
}

}  // namespace entropy_explorer::control
