#include "entropy_explorer/core/planning/planning_grid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::planning {

ValidationErrors PlanningGrid::Validate() const {
  ValidationErrors errors;
  if (info.width <= 0 || info.height <= 0) {
    errors.push_back("PlanningGrid.info: width " + std::to_string(info.width) + " x height " +
                     std::to_string(info.height) + " must both be > 0");
  }
  if (!std::isfinite(info.resolution_m) || info.resolution_m <= 0.0) {
    errors.push_back(
        Describe("PlanningGrid.info.resolution_m", info.resolution_m, "finite and > 0"));
  }
  const std::size_t cells = info.width > 0 && info.height > 0
                                ? static_cast<std::size_t>(info.width) * info.height
                                : 0;
  if (blocked.size() != cells) {
    errors.push_back("PlanningGrid.blocked has " + std::to_string(blocked.size()) +
                     " entries, expected width * height = " + std::to_string(cells));
  }
  if (!extra_cost.empty()) {
    if (extra_cost.size() != cells) {
      errors.push_back("PlanningGrid.extra_cost has " + std::to_string(extra_cost.size()) +
                       " entries, expected 0 or width * height = " + std::to_string(cells));
    }
    for (std::size_t i = 0; i < extra_cost.size(); ++i) {
      if (!std::isfinite(extra_cost[i]) || extra_cost[i] < 0.0f) {
        errors.push_back("PlanningGrid.extra_cost[" + std::to_string(i) +
                         "] = " + std::to_string(extra_cost[i]) + " must be finite and >= 0");
        break;
      }
    }
  }
  if (!soft.empty() && soft.size() != cells) {
    errors.push_back("PlanningGrid.soft has " + std::to_string(soft.size()) +
                     " entries, expected 0 or width * height = " + std::to_string(cells));
  }
  return errors;
}

ValidationErrors InflationConfig::Validate() const {
  ValidationErrors errors;
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0.0) {
    errors.push_back(
        Describe("InflationConfig.robot_radius_m", robot_radius_m, "finite and >= 0"));
  }
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    errors.push_back(Describe("InflationConfig.margin_m", margin_m, "finite and >= 0"));
  }
  if (!(occupied_threshold >= 0.0 && occupied_threshold < 1.0)) {
    errors.push_back(
        Describe("InflationConfig.occupied_threshold", occupied_threshold, "in [0, 1)"));
  }
  if (!std::isfinite(unknown_penalty) || unknown_penalty < 0.0) {
    errors.push_back(
        Describe("InflationConfig.unknown_penalty", unknown_penalty, "finite and >= 0"));
  }
  if (!std::isfinite(soft_margin_m) || soft_margin_m < 0.0) {
    errors.push_back(Describe("InflationConfig.soft_margin_m", soft_margin_m, "finite and >= 0"));
  }
  if (!std::isfinite(soft_cost_m) || soft_cost_m < 0.0) {
    errors.push_back(Describe("InflationConfig.soft_cost_m", soft_cost_m, "finite and >= 0"));
  }
  if (!(narrow_margin_m == -1.0 || (narrow_margin_m >= 0.0 && narrow_margin_m < margin_m))) {
    errors.push_back(Describe("InflationConfig.narrow_margin_m", narrow_margin_m,
                              "-1 (off) or in [0, margin_m)"));
  }
  if (!std::isfinite(narrow_soft_cost_m) || narrow_soft_cost_m < 0.0) {
    errors.push_back(
        Describe("InflationConfig.narrow_soft_cost_m", narrow_soft_cost_m, "finite and >= 0"));
  }
  return errors;
}

InflationConfig InflationConfig::Narrow() const {
  InflationConfig n = *this;
  n.margin_m = narrow_margin_m;
  n.soft_margin_m = OuterRadiusM() - robot_radius_m - narrow_margin_m;
  n.soft_cost_m = std::max(soft_cost_m, narrow_soft_cost_m);
  n.narrow_margin_m = -1.0;
  return n;
}

namespace {

// Throws std::invalid_argument with every problem of the config and of the input sizes.
void CheckInputs(const char* caller, const GridInfo& info, const char* mask_name,
                 std::size_t mask_size, const std::vector<std::uint8_t>& known,
                 const InflationConfig& config) {
  ValidationErrors errors = config.Validate();
  if (info.width <= 0 || info.height <= 0 || !std::isfinite(info.resolution_m) ||
      info.resolution_m <= 0.0) {
    errors.push_back(std::string(caller) + ": grid " + std::to_string(info.width) + " x " +
                     std::to_string(info.height) + " at resolution " +
                     std::to_string(info.resolution_m) + " m is empty or invalid");
  }
  const std::size_t cells = errors.empty() ? static_cast<std::size_t>(info.NumCells()) : 0;
  if (errors.empty() && mask_size != cells) {
    errors.push_back(std::string(caller) + ": " + mask_name + " has " +
                     std::to_string(mask_size) + " cells, the grid " + std::to_string(cells));
  }
  if (errors.empty() && !known.empty() && known.size() != cells) {
    errors.push_back(std::string(caller) + ": known has " + std::to_string(known.size()) +
                     " cells, the grid " + std::to_string(cells) + " (or pass it empty)");
  }
  ThrowIfErrors(errors, std::string(caller) + ": invalid input:");
}

// Sets every cell of `blocked` whose centre lies within the disc radius of an obstacle centre.
// The discs of a horizontal run of obstacle cells x0..x1 cover, in the row dy away, exactly
// x0 - hw(dy) .. x1 + hw(dy): one memset per run and row offset instead of one per cell. Rows
// are scanned a machine word at a time, since most of a map is free of obstacles.
// Only rows band_y0..band_y1 of `blocked` are written (cleared first): the runs of obstacle rows
// within the disc's reach of the band stamp into it.
void Inflate(const GridInfo& info, const std::vector<std::uint8_t>& obstacle,
             double radius_cells, int band_y0, int band_y1, std::vector<std::uint8_t>* blocked) {
  const int w = info.width;
  const int h = info.height;
  band_y0 = std::max(0, band_y0);
  band_y1 = std::min(h - 1, band_y1);
  if (band_y1 < band_y0) return;
  // A small slack so that a centre exactly on the disc's rim counts as inside despite the
  // rounding of radius / resolution.
  const double r = radius_cells + 1e-4;
  const int reach = static_cast<int>(std::floor(r));
  const double r2 = r * r;
  std::vector<int> half_width(static_cast<std::size_t>(2 * reach + 1));
  for (int dy = -reach; dy <= reach; ++dy) {
    int hw = 0;  // the largest hw with hw^2 + dy^2 <= r^2, in exact integers
    while (static_cast<double>((hw + 1) * (hw + 1) + dy * dy) <= r2) ++hw;
    half_width[dy + reach] = hw;
  }
  std::uint8_t* out = blocked->data();
  std::memset(out + static_cast<std::size_t>(band_y0) * w, 0,
              static_cast<std::size_t>(band_y1 - band_y0 + 1) * w);
  for (int y = std::max(0, band_y0 - reach); y <= std::min(h - 1, band_y1 + reach); ++y) {
    const std::uint8_t* row = obstacle.data() + static_cast<std::size_t>(y) * w;
    const int y0 = std::max(band_y0, y - reach);
    const int y1 = std::min(band_y1, y + reach);
    int x = 0;
    while (x < w) {
      if (x + 8 <= w) {
        std::uint64_t word;
        std::memcpy(&word, row + x, sizeof(word));
        if (word == 0) {
          x += 8;
          continue;
        }
      }
      if (row[x] == 0) {
        ++x;
        continue;
      }
      const int run_start = x;
      while (x < w && row[x] != 0) ++x;
      const int run_end = x - 1;
      for (int yy = y0; yy <= y1; ++yy) {
        const int hw = half_width[yy - y + reach];
        const int x0 = std::max(0, run_start - hw);
        const int x1 = std::min(w - 1, run_end + hw);
        std::memset(out + static_cast<std::size_t>(yy) * w + x0, 1,
                    static_cast<std::size_t>(x1 - x0 + 1));
      }
    }
  }
}

// Rows y0..y1 (clipped) of grid->blocked, grid->soft and grid->extra_cost from the masks; the
// vectors have their sizes already.
void FillRows(const std::vector<std::uint8_t>& obstacle, const std::vector<std::uint8_t>& unknown,
              const InflationConfig& config, int y0, int y1, PlanningGrid* grid) {
  const GridInfo& info = grid->info;
  Inflate(info, obstacle, (config.robot_radius_m + config.margin_m) / info.resolution_m, y0, y1,
          &grid->blocked);
  const std::size_t begin = static_cast<std::size_t>(std::max(0, y0)) * info.width;
  const std::size_t end = static_cast<std::size_t>(std::min(info.height - 1, y1) + 1) * info.width;
  if (!grid->soft.empty()) {
    // The outer disc, then the band is what it covers beyond the blocked disc.
    Inflate(info, obstacle, config.OuterRadiusM() / info.resolution_m, y0, y1, &grid->soft);
    for (std::size_t i = begin; i < end; ++i) grid->soft[i] &= grid->blocked[i] ^ 1;
  }
  if (grid->extra_cost.empty()) return;
  const float penalty = static_cast<float>(config.unknown_penalty);
  const float soft_cost = static_cast<float>(config.soft_cost_m);
  for (std::size_t i = begin; i < end; ++i) {
    float cost = !unknown.empty() && unknown[i] != 0 ? penalty : 0.0f;
    if (!grid->soft.empty() && grid->soft[i] != 0) cost += soft_cost;
    grid->extra_cost[i] = cost;
  }
}

}  // namespace

PlanningGrid BuildPlanningGrid(const GridInfo& info, const std::vector<float>& probability,
                               const std::vector<std::uint8_t>& known,
                               const InflationConfig& config) {
  CheckInputs("BuildPlanningGrid", info, "probability", probability.size(), known, config);
  const std::size_t cells = static_cast<std::size_t>(info.NumCells());
  std::vector<std::uint8_t> obstacle(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    obstacle[i] = probability[i] > config.occupied_threshold ? 1 : 0;
  }
  std::vector<std::uint8_t> unknown;
  if (config.unknown_penalty > 0.0) {
    unknown.assign(cells, 0);
    for (std::size_t i = 0; i < cells; ++i) {
      unknown[i] = (!known.empty() && known[i] == 0) || std::isnan(probability[i]) ? 1 : 0;
    }
  }
  return BuildPlanningGridFromMasks(info, obstacle, unknown, config);
}

PlanningGrid BuildPlanningGridFromMasks(const GridInfo& info,
                                        const std::vector<std::uint8_t>& obstacle,
                                        const std::vector<std::uint8_t>& unknown,
                                        const InflationConfig& config) {
  CheckInputs("BuildPlanningGridFromMasks", info, "obstacle", obstacle.size(), unknown, config);
  const std::size_t cells = static_cast<std::size_t>(info.NumCells());
  PlanningGrid grid;
  grid.info = info;
  grid.blocked.assign(cells, 0);
  if (config.HasSoftBand()) grid.soft.assign(cells, 0);
  if (config.HasExtraCost()) grid.extra_cost.assign(cells, 0.0f);
  FillRows(obstacle, unknown, config, 0, info.height - 1, &grid);
  return grid;
}

void RebuildPlanningGridRows(const std::vector<std::uint8_t>& obstacle,
                             const std::vector<std::uint8_t>& unknown,
                             const InflationConfig& config, int y0, int y1, PlanningGrid* grid) {
  CheckInputs("RebuildPlanningGridRows", grid->info, "obstacle", obstacle.size(), unknown, config);
  const std::size_t cells = static_cast<std::size_t>(grid->info.NumCells());
  const std::size_t extra_cells = config.HasExtraCost() ? cells : 0;
  const std::size_t soft_cells = config.HasSoftBand() ? cells : 0;
  if (grid->blocked.size() != cells || grid->extra_cost.size() != extra_cells ||
      grid->soft.size() != soft_cells) {
    throw std::invalid_argument(
        "RebuildPlanningGridRows: the grid's blocked / soft / extra_cost vectors do not match its "
        "GridInfo and config (build it with BuildPlanningGridFromMasks first)");
  }
  FillRows(obstacle, unknown, config, y0, y1, grid);
}

}  // namespace entropy_explorer::planning
