#include "entropy_explorer/core/sim/segment_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace entropy_explorer::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Cells are padded by this much when segments are registered, so that a hit computed on a cell
// border (with rounding) always belongs to a cell the ray visits.
constexpr double kCellPadM = 1e-6;
constexpr long long kMaxCells = 1LL << 21;
constexpr double kSweepBackOffM = 1e-6;
constexpr double kBlockedTolM = 1e-9;

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Distance along the unit ray o + t d (t >= 0) to the segment a + s e (s in [0, 1]); +inf when
// missed. Shared by the index and the brute-force baseline so both give bit-identical answers.
// The hit test is written without short-circuit branches: whether a nearby segment is hit is
// unpredictable, and a mispredicted branch costs more than the division.
inline double RaySegment(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& e) {
  const double aox = a.x() - o.x();
  const double aoy = a.y() - o.y();
  const double denom = d.x() * e.y() - d.y() * e.x();
  if (denom != 0.0) {
    const double sign = denom < 0.0 ? -1.0 : 1.0;
    const double abs_denom = sign * denom;
    const double num_t = sign * (aox * e.y() - aoy * e.x());
    const double num_s = sign * (aox * d.y() - aoy * d.x());
    const bool hit = (num_t >= 0.0) & (num_s >= 0.0) & (num_s <= abs_denom);
    const double t = num_t / abs_denom;
    return hit ? t : kInf;
  }
  // Parallel: a hit only when collinear, at the nearest point of the overlap.
  if (aox * d.y() - aoy * d.x() != 0.0) return kInf;
  const double ta = aox * d.x() + aoy * d.y();
  const double tb = ta + e.dot(d);
  if (ta < 0.0 && tb < 0.0) return kInf;
  if (ta < 0.0 || tb < 0.0) return 0.0;  // origin lies on the segment
  return std::min(ta, tb);
}

// Earliest t in [0, 1] at which the disc of radius r centred at f + t D touches segment a + s e,
// or +inf. distance(f + t D, segment) is convex in t, so a disc already in contact that moves
// away from the segment never touches it again and is ignored.
double DiscSegmentContact(const Vec2& f, const Vec2& D, double r, const Vec2& a, const Vec2& e) {
  const double len2 = e.squaredNorm();
  const double r2 = r * r;
  double s0 = len2 > 0.0 ? (f - a).dot(e) / len2 : 0.0;
  s0 = std::clamp(s0, 0.0, 1.0);
  const Vec2 away = f - (a + s0 * e);
  if (away.squaredNorm() <= r2) return away.dot(D) > 0.0 ? kInf : 0.0;

  double best = kInf;
  const double dd = D.squaredNorm();
  for (const Vec2& p : {a, Vec2(a + e)}) {
    const Vec2 g = f - p;
    const double half_b = g.dot(D);
    const double c = g.squaredNorm() - r2;
    const double disc = half_b * half_b - dd * c;
    if (half_b >= 0.0 || disc < 0.0) continue;
    const double t = (-half_b - std::sqrt(disc)) / dd;
    if (t >= 0.0 && t <= 1.0) best = std::min(best, t);
  }
  if (len2 > 0.0) {
    const double len = std::sqrt(len2);
    const Vec2 n(-e.y() / len, e.x() / len);
    const double h0 = n.dot(f - a);
    const double hd = n.dot(D);
    const double side = h0 >= 0.0 ? 1.0 : -1.0;
    if (side * hd < 0.0) {
      const double t = (side * r - h0) / hd;
      if (t >= 0.0 && t <= 1.0) {
        const double s = (f + t * D - a).dot(e) / len2;
        if (s >= 0.0 && s <= 1.0) best = std::min(best, t);
      }
    }
  }
  return best;
}

bool SegmentTouchesBox(const Vec2& a, const Vec2& b, const Vec2& lo, const Vec2& hi) {
  if (std::max(a.x(), b.x()) < lo.x() || std::min(a.x(), b.x()) > hi.x() ||
      std::max(a.y(), b.y()) < lo.y() || std::min(a.y(), b.y()) > hi.y()) {
    return false;
  }
  const Vec2 e = b - a;
  const double c0 = Cross(e, Vec2(lo.x(), lo.y()) - a);
  const double c1 = Cross(e, Vec2(hi.x(), lo.y()) - a);
  const double c2 = Cross(e, Vec2(hi.x(), hi.y()) - a);
  const double c3 = Cross(e, Vec2(lo.x(), hi.y()) - a);
  const bool all_pos = c0 > 0.0 && c1 > 0.0 && c2 > 0.0 && c3 > 0.0;
  const bool all_neg = c0 < 0.0 && c1 < 0.0 && c2 < 0.0 && c3 < 0.0;
  return !all_pos && !all_neg;
}

}  // namespace

SegmentIndex::SegmentIndex(std::vector<Segment> segments, double cell_size_m)
    : segments_(std::move(segments)) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m)) {
    throw std::invalid_argument("SegmentIndex: cell_size_m must be positive and finite, got " +
                                std::to_string(cell_size_m));
  }
  Vec2 lo(kInf, kInf), hi(-kInf, -kInf);
  data_.reserve(segments_.size());
  for (size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (!s.a.allFinite() || !s.b.allFinite()) {
      throw std::invalid_argument("SegmentIndex: segment " + std::to_string(i) +
                                  " has a non-finite coordinate");
    }
    lo = lo.cwiseMin(s.a).cwiseMin(s.b);
    hi = hi.cwiseMax(s.a).cwiseMax(s.b);
    data_.push_back({s.a, s.b - s.a});
  }
  stamp_.assign(segments_.size(), 0);
  if (segments_.empty()) {
    lo = hi = Vec2::Zero();
  }
  lo -= Vec2::Constant(2.0 * kCellPadM);
  hi += Vec2::Constant(2.0 * kCellPadM);
  const Vec2 extent = hi - lo;
  cell_size_m_ = cell_size_m;
  const auto cells_along = [&](double len) {
    return std::max<long long>(1, static_cast<long long>(std::ceil(len / cell_size_m_)));
  };
  while (cells_along(extent.x()) * cells_along(extent.y()) > kMaxCells) cell_size_m_ *= 1.5;
  inv_cell_size_ = 1.0 / cell_size_m_;
  nx_ = static_cast<int>(cells_along(extent.x()));
  ny_ = static_cast<int>(cells_along(extent.y()));
  grid_origin_ = lo;

  // Two passes (count, fill) into compressed rows.
  std::vector<std::uint32_t> counts(static_cast<size_t>(nx_) * ny_ + 1, 0);
  const auto for_each_cell = [&](const Segment& s, auto&& fn) {
    const Vec2 smin = s.a.cwiseMin(s.b) - Vec2::Constant(kCellPadM);
    const Vec2 smax = s.a.cwiseMax(s.b) + Vec2::Constant(kCellPadM);
    const int x0 =
        std::clamp(static_cast<int>(std::floor((smin.x() - lo.x()) * inv_cell_size_)), 0, nx_ - 1);
    const int x1 =
        std::clamp(static_cast<int>(std::floor((smax.x() - lo.x()) * inv_cell_size_)), 0, nx_ - 1);
    const int y0 =
        std::clamp(static_cast<int>(std::floor((smin.y() - lo.y()) * inv_cell_size_)), 0, ny_ - 1);
    const int y1 =
        std::clamp(static_cast<int>(std::floor((smax.y() - lo.y()) * inv_cell_size_)), 0, ny_ - 1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Vec2 clo = lo + Vec2(x, y) * cell_size_m_ - Vec2::Constant(kCellPadM);
        const Vec2 chi = lo + Vec2(x + 1, y + 1) * cell_size_m_ + Vec2::Constant(kCellPadM);
        if (SegmentTouchesBox(s.a, s.b, clo, chi)) fn(static_cast<size_t>(y) * nx_ + x);
      }
    }
  };
  for (const Segment& s : segments_) for_each_cell(s, [&](size_t c) { ++counts[c + 1]; });
  for (size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
  cell_begin_ = counts;
  cell_items_.resize(cell_begin_.back());
  for (size_t i = 0; i < segments_.size(); ++i) {
    for_each_cell(segments_[i],
                  [&](size_t c) { cell_items_[counts[c]++] = static_cast<std::uint32_t>(i); });
  }
  ComputeEmptyRadius();
}

// Chebyshev distance (in cells, capped at 255) from each cell to the nearest non-empty cell, by
// the classic two-pass chamfer sweep, which is exact for the 8-neighbour (Chebyshev) metric.
// Cells outside the grid count as empty: rays leave the grid there and no segment lies beyond.
void SegmentIndex::ComputeEmptyRadius() {
  const size_t n = static_cast<size_t>(nx_) * ny_;
  std::vector<int> dist(n);
  for (size_t c = 0; c < n; ++c) dist[c] = cell_begin_[c] == cell_begin_[c + 1] ? 255 : 0;
  const auto relax = [&](int x, int y, int nxx, int nyy) {
    if (nxx < 0 || nyy < 0 || nxx >= nx_ || nyy >= ny_) return;
    int& here = dist[static_cast<size_t>(y) * nx_ + x];
    here = std::min(here, dist[static_cast<size_t>(nyy) * nx_ + nxx] + 1);
  };
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      relax(x, y, x - 1, y);
      relax(x, y, x - 1, y - 1);
      relax(x, y, x, y - 1);
      relax(x, y, x + 1, y - 1);
    }
  }
  for (int y = ny_ - 1; y >= 0; --y) {
    for (int x = nx_ - 1; x >= 0; --x) {
      relax(x, y, x + 1, y);
      relax(x, y, x + 1, y + 1);
      relax(x, y, x, y + 1);
      relax(x, y, x - 1, y + 1);
    }
  }
  empty_radius_.resize(n);
  for (size_t c = 0; c < n; ++c)
    empty_radius_[c] = static_cast<std::uint8_t>(std::min(dist[c], 255));
}

void SegmentIndex::NextStamp() const {
  if (++current_stamp_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    current_stamp_ = 1;
  }
}

// Visits the cells pierced by the ray o + t d, t in [0, max_range], in order (Amanatides & Woo),
// except that from an empty cell whose empty neighbourhood is a square of k >= 2 cells' radius
// it jumps straight to where the ray leaves that square (every cell skipped is empty, so no hit
// is missed). visit(cell, t_out) returns true to stop; t_out is the ray parameter where the ray
// leaves the cell. Cell-border parameters are accumulated (error ~1e-15 m per cell, far below
// the 1e-6 m cell padding that makes the visit order safe).
template <typename Visitor>
void SegmentIndex::Traverse(const Vec2& o, const Vec2& d, double max_range_m,
                            Visitor&& visit) const {
  const Vec2 glo = grid_origin_;
  const double inv_dx = 1.0 / d.x();  // +-inf for an axis-parallel ray: handled below
  const double inv_dy = 1.0 / d.y();
  double t0 = 0.0, t1 = max_range_m;
  const double gx1 = glo.x() + nx_ * cell_size_m_;
  const double gy1 = glo.y() + ny_ * cell_size_m_;
  if (!(o.x() >= glo.x() && o.x() < gx1 && o.y() >= glo.y() && o.y() < gy1)) {
    // Origin outside the grid: clip the ray to the grid's box (slab method).
    const double lo[2] = {glo.x(), glo.y()}, hi[2] = {gx1, gy1};
    const double inv[2] = {inv_dx, inv_dy};
    for (int k = 0; k < 2; ++k) {
      if (d[k] == 0.0) {
        if (o[k] < lo[k] || o[k] > hi[k]) return;
        continue;
      }
      double ta = (lo[k] - o[k]) * inv[k];
      double tb = (hi[k] - o[k]) * inv[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (!(t0 <= t1)) return;
  }
  // Positions here are >= -tiny, so truncation is floor (clamped for the rounding cases).
  const auto cell_x = [&](double t) {
    return std::clamp(static_cast<int>((o.x() + t * d.x() - glo.x()) * inv_cell_size_), 0, nx_ - 1);
  };
  const auto cell_y = [&](double t) {
    return std::clamp(static_cast<int>((o.y() + t * d.y() - glo.y()) * inv_cell_size_), 0, ny_ - 1);
  };
  const int step_x = d.x() > 0.0 ? 1 : (d.x() < 0.0 ? -1 : 0);
  const int step_y = d.y() > 0.0 ? 1 : (d.y() < 0.0 ? -1 : 0);
  const int end_x = step_x > 0 ? nx_ : -1;
  const int end_y = step_y > 0 ? ny_ : -1;
  const double dtx = step_x != 0 ? cell_size_m_ * std::abs(inv_dx) : 0.0;
  const double dty = step_y != 0 ? cell_size_m_ * std::abs(inv_dy) : 0.0;
  // Ray parameter of the far border of cell column ix / row iy.
  const auto border_x = [&](int ix) {
    return step_x == 0 ? kInf : (glo.x() + (ix + (step_x > 0)) * cell_size_m_ - o.x()) * inv_dx;
  };
  const auto border_y = [&](int iy) {
    return step_y == 0 ? kInf : (glo.y() + (iy + (step_y > 0)) * cell_size_m_ - o.y()) * inv_dy;
  };
  int ix = cell_x(t0);
  int iy = cell_y(t0);
  double tx = border_x(ix);
  double ty = border_y(iy);
  while (true) {
    const size_t cell = static_cast<size_t>(iy) * nx_ + ix;
    const double t_out = std::min(tx, ty);
    if (visit(cell, t_out) || t_out > t1) return;
    const int k = empty_radius_[cell];
    if (k >= 2) {
      const double jx = tx + (k - 1) * dtx;
      const double jy = ty + (k - 1) * dty;
      if (jx <= jy) {
        if (jx > t1) return;
        ix += k * step_x;
        if (ix < 0 || ix >= nx_) return;
        tx = jx + dtx;
        // The empty square may reach past the grid: a ray that left the grid can hit nothing.
        const double row = (o.y() + jx * d.y() - glo.y()) * inv_cell_size_;
        if (!(row >= 0.0 && row < ny_)) return;
        iy = static_cast<int>(row);
        ty = border_y(iy);
      } else {
        if (jy > t1) return;
        iy += k * step_y;
        if (iy < 0 || iy >= ny_) return;
        ty = jy + dty;
        const double column = (o.x() + jy * d.x() - glo.x()) * inv_cell_size_;
        if (!(column >= 0.0 && column < nx_)) return;
        ix = static_cast<int>(column);
        tx = border_x(ix);
      }
    } else if (tx <= ty) {
      ix += step_x;
      if (ix == end_x) return;
      tx += dtx;
    } else {
      iy += step_y;
      if (iy == end_y) return;
      ty += dty;
    }
  }
}

std::optional<double> SegmentIndex::CastRay(const Vec2& origin, const Vec2& dir,
                                            double max_range_m) const {
  if (segments_.empty() || !(max_range_m >= 0.0)) return std::nullopt;
  NextStamp();
  double best = kInf;
  Traverse(origin, dir, max_range_m, [&](size_t cell, double t_out) {
    for (std::uint32_t k = cell_begin_[cell]; k < cell_begin_[cell + 1]; ++k) {
      const std::uint32_t i = cell_items_[k];
      if (stamp_[i] == current_stamp_) continue;
      stamp_[i] = current_stamp_;
      const double t = RaySegment(origin, dir, data_[i].a, data_[i].e);
      if (t < best) best = t;
    }
    return best <= t_out;
  });
  if (best <= max_range_m) return best;
  return std::nullopt;
}

bool SegmentIndex::Blocked(const Vec2& a, const Vec2& b) const {
  const Vec2 ab = b - a;
  const double len = ab.norm();
  if (segments_.empty() || !(len > 2.0 * kBlockedTolM)) return false;
  const Vec2 dir = ab / len;
  NextStamp();
  bool blocked = false;
  Traverse(a, dir, len, [&](size_t cell, double) {
    for (std::uint32_t k = cell_begin_[cell]; k < cell_begin_[cell + 1]; ++k) {
      const std::uint32_t i = cell_items_[k];
      if (stamp_[i] == current_stamp_) continue;
      stamp_[i] = current_stamp_;
      const double t = RaySegment(a, dir, data_[i].a, data_[i].e);
      if (t > kBlockedTolM && t < len - kBlockedTolM) {
        blocked = true;
        return true;
      }
    }
    return false;
  });
  return blocked;
}

double SegmentIndex::SweepDisc(const Vec2& from, const Vec2& to, double radius_m) const {
  const Vec2 D = to - from;
  const double len = D.norm();
  if (segments_.empty() || len == 0.0) return 1.0;
  const double r = std::max(0.0, radius_m);
  const Vec2 lo = from.cwiseMin(to) - Vec2::Constant(r + kCellPadM);
  const Vec2 hi = from.cwiseMax(to) + Vec2::Constant(r + kCellPadM);
  const auto cell_of = [&](double v, double g, int n) {
    return std::clamp(static_cast<int>(std::floor((v - g) * inv_cell_size_)), 0, n - 1);
  };
  const int x0 = cell_of(lo.x(), grid_origin_.x(), nx_),
            x1 = cell_of(hi.x(), grid_origin_.x(), nx_);
  const int y0 = cell_of(lo.y(), grid_origin_.y(), ny_),
            y1 = cell_of(hi.y(), grid_origin_.y(), ny_);
  NextStamp();
  double first = kInf;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const size_t cell = static_cast<size_t>(y) * nx_ + x;
      for (std::uint32_t k = cell_begin_[cell]; k < cell_begin_[cell + 1]; ++k) {
        const std::uint32_t i = cell_items_[k];
        if (stamp_[i] == current_stamp_) continue;
        stamp_[i] = current_stamp_;
        first = std::min(first, DiscSegmentContact(from, D, r, data_[i].a, data_[i].e));
      }
    }
  }
  if (first > 1.0) return 1.0;
  return std::max(0.0, first - kSweepBackOffM / len);
}

double BruteForceCastRay(const std::vector<Segment>& segments, const Vec2& origin, const Vec2& dir,
                         double max_range_m) {
  double best = kInf;
  for (const Segment& s : segments) best = std::min(best, RaySegment(origin, dir, s.a, s.b - s.a));
  return best <= max_range_m ? best : kInf;
}

}  // namespace entropy_explorer::sim
