#include "entropy_explorer/core/mapping/hit_counts.h"

#include <algorithm>
#include <cmath>

namespace entropy_explorer::mapping {

void HitCounts::Reset(const GridInfo& info) {
  info_ = info;
  counts_.assign(static_cast<std::size_t>(std::max(0, info.NumCells())), 0);
}

void HitCounts::Follow(const GridInfo& grown) {
  if (grown == info_) return;
  const double res = info_.resolution_m;
  const double fx = (info_.origin.x() - grown.origin.x()) / res;
  const double fy = (info_.origin.y() - grown.origin.y()) / res;
  const int dx = static_cast<int>(std::lround(fx)), dy = static_cast<int>(std::lround(fy));
  const bool aligned = res > 0.0 && grown.resolution_m == res && std::abs(fx - dx) < 1e-6 &&
                       std::abs(fy - dy) < 1e-6 && dx >= 0 && dy >= 0 &&
                       dx + info_.width <= grown.width && dy + info_.height <= grown.height;
  if (!aligned) {
    Reset(grown);
    return;
  }
  std::vector<std::uint16_t> moved(static_cast<std::size_t>(grown.NumCells()), 0);
  for (int y = 0; y < info_.height; ++y) {
    std::copy_n(counts_.begin() + static_cast<std::size_t>(y) * info_.width, info_.width,
                moved.begin() + static_cast<std::size_t>(y + dy) * grown.width + dx);
  }
  info_ = grown;
  counts_ = std::move(moved);
}

int HitCounts::AddEndpoints(const ScanView& scan, std::vector<int>* changed) {
  if (scan.ranges == nullptr || scan.count <= 0 || info_.NumCells() == 0) return 0;
  int counted = 0;
  ForEachReturn(scan, [&](int, const Vec2& end) {
    const Cell cell = info_.WorldToCell(end);
    if (!info_.Contains(cell)) return;
    const int index = info_.Index(cell);
    std::uint16_t& c = counts_[static_cast<std::size_t>(index)];
    if (c < kMaxCount) ++c;
    ++counted;
    if (changed != nullptr) changed->push_back(index);
  });
  return counted;
}

}  // namespace entropy_explorer::mapping
