#include "entropy_explorer/core/exploration/goal_blacklist.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "entropy_explorer/core/exploration/cell_search.h"

namespace entropy_explorer::exploration {

void GoalBlacklist::Add(const Vec2& position, int current_cycle, int duration_cycles) {
  if (!position.allFinite()) return;
  Entry entry;
  entry.position = position;
  entry.expires_at_cycle = current_cycle + duration_cycles;
  entries_.push_back(std::move(entry));
}

void GoalBlacklist::Add(const Vec2& position, int current_cycle, int duration_cycles,
                        const mapping::OccupancyGrid& map, double change_radius_m) {
  const int before = size();
  Add(position, current_cycle, duration_cycles);
  if (size() > before) Record(map, change_radius_m, &entries_.back());
}

namespace {

// 0 unknown (never observed, or outside the grid), 1 free, 2 occupied.
std::uint8_t CellState(const mapping::OccupancyGrid& map, const Cell& c) {
  if (!map.info().Contains(c)) return 0;
  const float l = map.LogOdds(c);
  return l == 0.0f ? 0 : (l < 0.0f ? 1 : 2);
}

}  // namespace

void GoalBlacklist::Record(const mapping::OccupancyGrid& map, double radius_m, Entry* entry) {
  const GridInfo& info = map.info();
  entry->resolution_m = info.resolution_m;
  entry->half = static_cast<int>(std::ceil(radius_m / info.resolution_m));
  const int side = 2 * entry->half + 1;
  entry->states.assign(static_cast<size_t>(side) * side, 0);
  const Cell centre = info.WorldToCell(entry->position);
  for (int dy = -entry->half; dy <= entry->half; ++dy) {
    for (int dx = -entry->half; dx <= entry->half; ++dx) {
      entry->states[static_cast<size_t>(dy + entry->half) * side + (dx + entry->half)] =
          CellState(map, Cell(centre.x() + dx, centre.y() + dy));
    }
  }
}

int GoalBlacklist::ChangedCells(const mapping::OccupancyGrid& map, double radius_m,
                                const Entry& entry) {
  const GridInfo& info = map.info();
  const double r_cells = radius_m / info.resolution_m;
  const double r2 = r_cells * r_cells;
  const int half = std::min(entry.half, static_cast<int>(std::ceil(r_cells)));
  const int side = 2 * entry.half + 1;
  const Cell centre = info.WorldToCell(entry.position);
  int changed = 0;
  for (int dy = -half; dy <= half; ++dy) {
    for (int dx = -half; dx <= half; ++dx) {
      if (static_cast<double>(dx * dx + dy * dy) > r2) continue;
      const std::uint8_t was =
          entry.states[static_cast<size_t>(dy + entry.half) * side + (dx + entry.half)];
      if (CellState(map, Cell(centre.x() + dx, centre.y() + dy)) != was) ++changed;
    }
  }
  return changed;
}

int GoalBlacklist::ExpireChanged(const mapping::OccupancyGrid& map, double radius_m,
                                 int min_changed_cells) {
  const size_t before = entries_.size();
  const double resolution = map.info().resolution_m;
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [&](Entry& e) {
                                  if (e.states.empty() || e.resolution_m != resolution) {
                                    Record(map, radius_m, &e);
                                    return false;
                                  }
                                  return ChangedCells(map, radius_m, e) >= min_changed_cells;
                                }),
                 entries_.end());
  return static_cast<int>(before - entries_.size());
}

void GoalBlacklist::Expire(int current_cycle) {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [current_cycle](const Entry& e) {
                                  return e.expires_at_cycle <= current_cycle;
                                }),
                 entries_.end());
}

bool GoalBlacklist::Contains(const Vec2& p, double radius_m) const {
  const double r2 = radius_m * radius_m;
  for (const Entry& e : entries_) {
    if ((e.position - p).squaredNorm() <= r2) return true;
  }
  return false;
}

void GoalBlacklist::Rasterize(const GridInfo& info, double radius_m,
                              std::vector<std::uint8_t>* mask) const {
  const double r2 = radius_m * radius_m;
  for (const Entry& e : entries_) {
    const CellRange range = CellsAround(info, e.position, radius_m);
    for (int y = range.y0; y <= range.y1; ++y) {
      for (int x = range.x0; x <= range.x1; ++x) {
        if ((info.CellCenter(Cell(x, y)) - e.position).squaredNorm() <= r2) {
          (*mask)[static_cast<size_t>(y) * info.width + x] = 1;
        }
      }
    }
  }
}

}  // namespace entropy_explorer::exploration
