#include "entropy_explorer/core/exploration/entropy_goal_selector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/exploration/cell_search.h"
#include "entropy_explorer/core/planning/reachability.h"

namespace entropy_explorer::exploration {
namespace {

/// Orders candidates best first: higher key, then lower cell index.
template <typename Key>
bool Better(Key a, int ia, Key b, int ib) {
  return a > b || (a == b && ia < ib);
}

}  // namespace

ValidationErrors EntropyGoalSelectorConfig::Validate() const {
  ValidationErrors errors;
  for (const std::string& e : layers.Validate()) errors.push_back("layers." + e);
  if (!(visit_decay > 0.0 && visit_decay <= 1.0)) {
    errors.push_back(Describe("visit_decay", visit_decay, "in (0, 1]"));
  }
  if (!FiniteAtLeast(visit_radius_m, 0.0)) {
    errors.push_back(Describe("visit_radius_m", visit_radius_m, "finite and >= 0"));
  }
  if (top_k < 0) errors.push_back(Describe("top_k", top_k, ">= 0 (0 = no limit)"));
  if (!(g_min >= 0.0 && g_min <= 1.0)) errors.push_back(Describe("g_min", g_min, "in [0, 1]"));
  if (!(max_occupancy >= 0.0 && max_occupancy <= 1.0)) {
    errors.push_back(Describe("max_occupancy", max_occupancy, "in [0, 1]"));
  }
  if (!FiniteAtLeast(min_distance_m, 0.0)) {
    errors.push_back(Describe("min_distance_m", min_distance_m, "finite and >= 0"));
  }
  if (!std::isfinite(max_distance_m) || !(max_distance_m > min_distance_m)) {
    std::ostringstream s;
    s << "max_distance_m = " << max_distance_m
      << " must be finite and > min_distance_m = " << min_distance_m;
    errors.push_back(s.str());
  }
  if (wider_max_distance_m != 0.0 &&
      !(std::isfinite(wider_max_distance_m) && wider_max_distance_m > max_distance_m)) {
    std::ostringstream s;
    s << "wider_max_distance_m = " << wider_max_distance_m
      << " must be 0 (off) or finite and > max_distance_m = " << max_distance_m;
    errors.push_back(s.str());
  }
  if (!FiniteAtLeast(w_info, 0.0)) errors.push_back(Describe("w_info", w_info, "finite and >= 0"));
  if (!(w_visit >= 0.0 && w_visit <= 1.0)) {
    errors.push_back(Describe("w_visit", w_visit, "in [0, 1]"));
  }
  if (!FiniteAtLeast(w_beacon, 0.0)) {
    errors.push_back(Describe("w_beacon", w_beacon, "finite and >= 0"));
  }
  if (!std::isfinite(beacon_distance_floor_m) || beacon_distance_floor_m <= 0.0) {
    errors.push_back(
        Describe("beacon_distance_floor_m", beacon_distance_floor_m, "finite and > 0"));
  }
  for (const std::string& e : search.Validate("search.")) errors.push_back(e);
  return errors;
}

EntropyGoalSelector::EntropyGoalSelector(const EntropyGoalSelectorConfig& config)
    : SearchingGoalSelector(Validated(config, "EntropyGoalSelectorConfig").search),
      config_(config) {}

GoalScore EntropyGoalSelector::Score(double gradient, double visit, const Vec2& cell_center,
                                     const Vec2& robot, const std::vector<Vec2>& beacons) const {
  GoalScore t;
  t.gradient = gradient;
  t.visit = visit;
  t.distance_m = (cell_center - robot).norm();
  for (const Vec2& b : beacons) {
    t.beacon_term += 1.0 / std::max((b - cell_center).norm(), config_.beacon_distance_floor_m);
  }
  t.score = config_.w_info * (gradient / t.distance_m) * (1.0 - config_.w_visit * visit) +
            config_.w_beacon * t.beacon_term;
  return t;
}

void EntropyGoalSelector::UpdateVisits(const GridInfo& info, const Vec2& robot) {
  if (!(visit_info_ == info)) {
    cv::Mat aligned = cv::Mat::zeros(info.height, info.width, CV_32FC1);
    if (!visits_.empty() && visit_info_.resolution_m == info.resolution_m) {
      // Grids of one resolution share cell boundaries (OccupancyGrid::GrowToContain), so the
      // old grid sits at a whole-cell offset in the new one.
      const int ox = static_cast<int>(
          std::lround((visit_info_.origin.x() - info.origin.x()) / info.resolution_m));
      const int oy = static_cast<int>(
          std::lround((visit_info_.origin.y() - info.origin.y()) / info.resolution_m));
      const cv::Rect old_in_new(ox, oy, visit_info_.width, visit_info_.height);
      const cv::Rect overlap = old_in_new & cv::Rect(0, 0, info.width, info.height);
      if (overlap.area() > 0) {
        visits_(cv::Rect(overlap.x - ox, overlap.y - oy, overlap.width, overlap.height))
            .copyTo(aligned(overlap));
      }
    }
    visits_ = aligned;
    visit_info_ = info;
  }
  if (config_.visit_decay != 1.0) visits_ *= config_.visit_decay;
  if (!robot.allFinite()) return;
  const double r2 = config_.visit_radius_m * config_.visit_radius_m;
  const CellRange box = CellsAround(info, robot, config_.visit_radius_m);
  for (int y = box.y0; y <= box.y1; ++y) {
    float* v = visits_.ptr<float>(y);
    for (int x = box.x0; x <= box.x1; ++x) {
      if ((info.CellCenter(Cell(x, y)) - robot).squaredNorm() <= r2) v[x] = 1.0f;
    }
  }
}

EntropyRanking EntropyGoalSelector::Rank(const mapping::OccupancyGrid& map,
                                         const planning::PlanningGrid& planning_grid,
                                         const Vec2& robot, const std::vector<Vec2>& beacons,
                                         std::optional<double> max_distance_m) {
  RequireMatchingGrids(map, planning_grid, name());
  const double max_distance = max_distance_m.value_or(config_.max_distance_m);
  const GridInfo& info = map.info();
  ComputeEntropyLayers(map, &layers_, config_.layers);
  ClearScores(info);

  EntropyRanking ranking;
  ranking.status =
      ResolveStart(planning_grid, robot, config_.search.start_search_radius_m, &ranking.start);
  if (ranking.status != SelectionStatus::kOk) return ranking;
  if (config_.search.reachability_prefilter) {
    reachable_ = &cache().Reachable(planning_grid, ranking.start);
  }
  blacklisted_.assign(static_cast<size_t>(info.NumCells()), 0);
  blacklist().Rasterize(info, config_.search.blacklist_radius_m, &blacklisted_);
  const bool have_visits = visit_info_ == info;

  // The distance filter bounds the scan to a box around the robot.
  const CellRange box = CellsAround(info, robot, max_distance);
  // The guess of the top_k-th G: 0.8 x last cycle's (in goal_selector_bench it moves by up to
  // 12 % between cycles; 0.9 missed one cycle in five there).
  const float guess = config_.top_k > 0 && kth_gradient_ > 0.0f
                          ? 0.8f * kth_gradient_
                          : std::numeric_limits<float>::infinity();
  MarkPassingCells(map, robot, max_distance, box, guess);
  const size_t count = KeepTopK(ListEligible(info, box, guess));
  ScoreListed(info, robot, beacons, have_visits, count, &ranking);
  ranking.status =
      ranking.candidates.empty() ? SelectionStatus::kNoCandidates : SelectionStatus::kOk;
  return ranking;
}

void EntropyGoalSelector::ClearScores(const GridInfo& info) {
  if (scores_.rows != info.height || scores_.cols != info.width) {
    scores_.create(info.height, info.width, CV_32FC1);
    scores_.setTo(std::numeric_limits<float>::quiet_NaN());
  } else {
    float* s = scores_.ptr<float>(0);
    for (const EntropyCandidate& c : scored_candidates_) {
      s[c.index] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  scored_candidates_.clear();
  max_score_ = 0.0;
}

void EntropyGoalSelector::MarkPassingCells(const mapping::OccupancyGrid& map, const Vec2& robot,
                                           double max_distance, const CellRange& box, float guess) {
  const GridInfo& info = map.info();
  const bool prefilter = config_.search.reachability_prefilter;
  const float g_min = static_cast<float>(config_.g_min);
  const double min_d2 = config_.min_distance_m * config_.min_distance_m;
  const double max_d2 = max_distance * max_distance;
  const std::vector<float>& log_odds = map.log_odds();
  // P > max_occupancy  <=>  L > logit(max_occupancy): no exp per cell. For a float L and a
  // double t, L > t exactly when L > the largest float <= t, so the scan compares floats.
  const double t = config_.max_occupancy;
  const double max_log_odds = t >= 1.0   ? std::numeric_limits<double>::infinity()
                              : t <= 0.0 ? -std::numeric_limits<double>::infinity()
                                         : std::log(t / (1.0 - t));
  float max_log_odds_f = static_cast<float>(max_log_odds);
  if (double{max_log_odds_f} > max_log_odds) {
    max_log_odds_f = std::nextafter(max_log_odds_f, -std::numeric_limits<float>::infinity());
  }

  const double res = info.resolution_m;
  const int box_width = std::max(0, box.x1 - box.x0 + 1);
  dx2_.resize(static_cast<size_t>(box_width));
  for (int x = box.x0; x <= box.x1; ++x) {
    const double dx = info.origin.x() + (x + 0.5) * res - robot.x();
    dx2_[x - box.x0] = dx * dx;
  }
  if (!prefilter) all_reachable_.assign(static_cast<size_t>(info.width), 1);
  // Per row: the distance filter as a column range (the cells within max_distance_m, minus
  // those closer than min_distance_m), the other filters as a byte mask in a loop the compiler
  // vectorises. eligible_ only grows (a shrink and regrow would value-initialise a box's worth
  // of entries each cycle); the first `count` entries are this cycle's.
  const int box_height = std::max(0, box.y1 - box.y0 + 1);
  const size_t box_cells = static_cast<size_t>(box_width) * box_height;
  if (eligible_.size() < box_cells) eligible_.resize(box_cells);
  pass_.resize(box_cells);
  row_range_.assign(static_cast<size_t>(box_height), {0, -1});
  // A gradient passes when > 0 and >= g_min: the smallest passing value.
  const float g_floor = std::max(g_min, std::numeric_limits<float>::denorm_min());
  // dx2_ falls to its minimum at column x_min and rises after it (IEEE rounding is monotone,
  // so also in doubles): each end of a row's range is a binary search with the same
  // comparison a scan would make.
  const int x_min = static_cast<int>(std::min_element(dx2_.begin(), dx2_.end()) - dx2_.begin());
  for (int y = box.y0; y <= box.y1; ++y) {
    const double dy = info.origin.y() + (y + 0.5) * res - robot.y();
    const double dy2 = dy * dy;
    if (dy2 > max_d2 || box_width == 0 || dx2_[x_min] + dy2 > max_d2) continue;
    const auto inside = [&](double dx2) { return !(dx2 + dy2 > max_d2); };
    const auto begin = dx2_.begin();
    const auto first_inside =
        std::partition_point(begin, begin + x_min, [&](double dx2) { return !inside(dx2); });
    const auto first_outside_after = std::partition_point(begin + x_min, dx2_.end(), inside);
    const int xa = static_cast<int>(first_inside - begin);
    const int xb = static_cast<int>(first_outside_after - begin) - 1;
    row_range_[static_cast<size_t>(y - box.y0)] = {xa, xb};
    const size_t row = static_cast<size_t>(y) * info.width + box.x0;
    const float* g = layers_.gradient.ptr<float>(y) + box.x0;
    const float* l = log_odds.data() + row;
    const std::uint8_t* out = blacklisted_.data() + row;
    const std::uint8_t* in = prefilter ? reachable_->data() + row : all_reachable_.data() + box.x0;
    std::uint8_t* pass = pass_.data() + static_cast<size_t>(y - box.y0) * box_width;
    for (int x = xa; x <= xb; ++x) {
      const int passes =
          (g[x] >= g_floor) & (out[x] == 0) & (in[x] != 0) & !(l[x] > max_log_odds_f);
      pass[x] = static_cast<std::uint8_t>(passes | ((passes & (g[x] >= guess)) << 1));
    }
    if (dy2 < min_d2) {
      for (int x = xa; x <= xb; ++x) {
        if (dx2_[x] + dy2 < min_d2) pass[x] = 0;
      }
    }
  }
}

size_t EntropyGoalSelector::ListEligible(const GridInfo& info, const CellRange& box, float guess) {
  const int box_width = std::max(0, box.x1 - box.x0 + 1);
  // Histogram of the passing cells' G (G in [0, 1]; scaling by a power of two is exact), so
  // that only cells in the bins that hold the top_k are listed for nth_element.
  constexpr int kBins = 1024;
  auto bin = [](float gradient) {
    return std::min(static_cast<int>(gradient * static_cast<float>(kBins)), kBins - 1);
  };
  const bool limited = config_.top_k > 0;
  // The cells to rank: with top_k, first those that reach the guess: when they are at least
  // top_k, the top_k are among them. Otherwise a histogram of the passing cells' G gives the
  // lowest bin such that the bins from it up hold at least top_k cells, and the cells of
  // those bins are listed (all passing cells without top_k). Either way nth_element then picks
  // exactly the top_k, so the guess changes only the cost. The pass bytes are read eight at
  // a time: most of the disc passes no filter, and few cells reach the guess.
  size_t count = 0;
  Eligible* e = eligible_.data();
  // Calls visit(G, cell index) for every cell in row y's range whose pass byte has a bit of
  // `bits` set.
  auto for_each_with = [&](int y, std::uint8_t bits, auto&& visit) {
    const auto [xa, xb] = row_range_[static_cast<size_t>(y - box.y0)];
    const std::uint8_t* pass = pass_.data() + static_cast<size_t>(y - box.y0) * box_width;
    const float* g = layers_.gradient.ptr<float>(y) + box.x0;
    const int index0 = y * info.width + box.x0;
    const std::uint64_t mask = 0x0101010101010101ULL * bits;
    for (int x = xa; x <= xb; x += 8) {
      const int end = std::min(x + 8, xb + 1);
      std::uint64_t word = 0;
      if (end - x == 8) {
        std::memcpy(&word, pass + x, 8);  // a fixed size: one load
      } else {
        std::memcpy(&word, pass + x, static_cast<size_t>(end - x));
      }
      if ((word & mask) == 0) continue;
      for (int i = x; i < end; ++i) {
        if (pass[i] & bits) visit(g[i], index0 + i);
      }
    }
  };
  bool listed = false;
  if (guess < std::numeric_limits<float>::infinity()) {
    for (int y = box.y0; y <= box.y1; ++y) {
      for_each_with(y, 2, [&](float g, int index) { e[count++] = {g, index}; });
    }
    listed = count >= static_cast<size_t>(config_.top_k);
    if (!listed) count = 0;
  }
  if (!listed) {
    int lowest_bin = 0;
    if (limited) {
      std::array<int, kBins> histogram{};
      for (int y = box.y0; y <= box.y1; ++y) {
        for_each_with(y, 1, [&](float g, int) { ++histogram[static_cast<size_t>(bin(g))]; });
      }
      int above = 0;
      for (int b = kBins - 1; b >= 0; --b) {
        above += histogram[static_cast<size_t>(b)];
        if (above >= config_.top_k) {
          lowest_bin = b;
          break;
        }
      }
    }
    for (int y = box.y0; y <= box.y1; ++y) {
      for_each_with(y, 1, [&](float g, int index) {
        e[count] = {g, index};
        count += bin(g) >= lowest_bin ? 1 : 0;
      });
    }
  }
  return count;
}

size_t EntropyGoalSelector::KeepTopK(size_t count) {
  const bool limited = config_.top_k > 0;
  auto by_gradient = [](const Eligible& a, const Eligible& b) {
    return Better(a.gradient, a.index, b.gradient, b.index);
  };
  const auto first = eligible_.begin();
  if (limited && count > static_cast<size_t>(config_.top_k)) {
    std::nth_element(first, first + config_.top_k, first + static_cast<std::ptrdiff_t>(count),
                     by_gradient);
    count = static_cast<size_t>(config_.top_k);
  }
  if (limited && count == static_cast<size_t>(config_.top_k)) {
    float kth = std::numeric_limits<float>::infinity();
    for (auto it = first; it != first + static_cast<std::ptrdiff_t>(count); ++it) {
      kth = std::min(kth, it->gradient);
    }
    kth_gradient_ = kth;
  } else {
    kth_gradient_ = 0.0f;  // fewer than top_k eligible
  }
  return count;
}

void EntropyGoalSelector::ScoreListed(const GridInfo& info, const Vec2& robot,
                                      const std::vector<Vec2>& beacons, bool have_visits,
                                      size_t count, EntropyRanking* ranking) {
  // Scored in the listing's order, then sorted as small keys (score, index, position) and
  // gathered: cheaper than sorting the candidates themselves.
  const auto first = eligible_.begin();
  sort_keys_.clear();
  for (auto it = first; it != first + static_cast<std::ptrdiff_t>(count); ++it) {
    const Eligible& entry = *it;
    EntropyCandidate c;
    c.index = entry.index;
    c.cell = info.CellOfIndex(entry.index);
    const double visit = have_visits ? visits_.at<float>(c.cell.y(), c.cell.x()) : 0.0;
    c.terms = Score(entry.gradient, visit, info.CellCenter(c.cell), robot, beacons);
    scores_.at<float>(c.cell.y(), c.cell.x()) = static_cast<float>(c.terms.score);
    max_score_ = std::max(max_score_, c.terms.score);
    sort_keys_.push_back({c.terms.score, c.index, static_cast<int>(scored_candidates_.size())});
    scored_candidates_.push_back(c);
  }
  std::sort(sort_keys_.begin(), sort_keys_.end(), [](const SortKey& a, const SortKey& b) {
    return Better(a.score, a.index, b.score, b.index);
  });
  ranking->candidates.reserve(sort_keys_.size());
  for (const SortKey& key : sort_keys_) {
    ranking->candidates.push_back(scored_candidates_[static_cast<size_t>(key.position)]);
  }
}

SelectionResult EntropyGoalSelector::Select(const mapping::OccupancyGrid& map,
                                            const planning::PlanningGrid& planning_grid,
                                            const Vec2& robot, const std::vector<Vec2>& beacons) {
  BeginCycle(map, planning_grid);
  UpdateVisits(map.info(), robot);
  EntropyRanking ranking = Rank(map, planning_grid, robot, beacons);
  SelectionResult result;
  if (ranking.status == SelectionStatus::kNoCandidates && config_.wider_max_distance_m > 0.0) {
    ranking = Rank(map, planning_grid, robot, beacons, config_.wider_max_distance_m);
    result.source = SelectionSource::kWiderWindow;
  }

  result.status = ranking.status;
  result.candidates = static_cast<int>(ranking.candidates.size());
  if (ranking.status == SelectionStatus::kNoCandidates) {
    result.stop_reason = StopReason::kNoCandidates;
    return result;
  }
  if (ranking.status != SelectionStatus::kOk) return result;

  const GridInfo& info = map.info();
  result.status = SelectionStatus::kNoReachableCandidate;
  for (const EntropyCandidate& c : ranking.candidates) {
    if (result.plans_tried >= config_.search.max_plans_per_cycle) break;
    std::optional<planning::PlanResult> plan =
        TryCandidate(map, planning_grid, ranking.start, c.cell, &result);
    if (!plan) continue;
    result.status = SelectionStatus::kOk;
    result.goal_cell = c.cell;
    result.goal = info.CellCenter(c.cell);
    result.terms = c.terms;
    result.plan = std::move(*plan);
    break;
  }
  return result;
}

}  // namespace entropy_explorer::exploration
