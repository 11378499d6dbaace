#include "entropy_explorer/core/planning/planning_grid.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

namespace entropy_explorer::planning {

namespace {

template <typename T>
std::string Describe(const char* what, const T& value, const char* requirement) {
  std::ostringstream out;
  out << what << " = " << value << " must be " << requirement;
  return out.str();
}

}  // namespace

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
  return errors;
}

PlanningGrid BuildPlanningGrid(const GridInfo& info, const std::vector<float>& probability,
                               const std::vector<std::uint8_t>& known,
                               const InflationConfig& config) {
  ValidationErrors errors = config.Validate();
  if (info.width <= 0 || info.height <= 0 || !std::isfinite(info.resolution_m) ||
      info.resolution_m <= 0.0) {
    errors.push_back("BuildPlanningGrid: grid " + std::to_string(info.width) + " x " +
                     std::to_string(info.height) + " at resolution " +
                     std::to_string(info.resolution_m) + " m is empty or invalid");
  }
  const std::size_t cells = errors.empty() ? static_cast<std::size_t>(info.NumCells()) : 0;
  if (errors.empty() && probability.size() != cells) {
    errors.push_back("BuildPlanningGrid: probability has " + std::to_string(probability.size()) +
                     " cells, the grid " + std::to_string(cells));
  }
  if (errors.empty() && !known.empty() && known.size() != cells) {
    errors.push_back("BuildPlanningGrid: known has " + std::to_string(known.size()) +
                     " cells, the grid " + std::to_string(cells) + " (or pass it empty)");
  }
  if (!errors.empty()) {
    std::string message = "BuildPlanningGrid: invalid input:";
    for (const std::string& e : errors) message += "\n  " + e;
    throw std::invalid_argument(message);
  }

  PlanningGrid grid;
  grid.info = info;
  grid.blocked.assign(cells, 0);
  // distanceTransform measures the distance to the nearest zero pixel: obstacles are 0.
  cv::Mat free_mask(info.height, info.width, CV_8UC1);
  bool any_obstacle = false;
  for (int y = 0; y < info.height; ++y) {
    std::uint8_t* row = free_mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < info.width; ++x) {
      const float p = probability[static_cast<std::size_t>(y) * info.width + x];
      const bool obstacle = p > config.occupied_threshold;
      row[x] = obstacle ? 0 : 1;
      any_obstacle = any_obstacle || obstacle;
    }
  }
  if (any_obstacle) {
    cv::Mat distance_cells;
    cv::distanceTransform(free_mask, distance_cells, cv::DIST_L2, cv::DIST_MASK_PRECISE,
                          CV_32F);
    // A small slack so that a centre exactly on the disc's rim counts as inside despite float
    // rounding in the transform.
    const double radius_cells =
        (config.robot_radius_m + config.margin_m) / info.resolution_m + 1e-4;
    for (int y = 0; y < info.height; ++y) {
      const float* row = distance_cells.ptr<float>(y);
      for (int x = 0; x < info.width; ++x) {
        if (row[x] <= radius_cells) {
          grid.blocked[static_cast<std::size_t>(y) * info.width + x] = 1;
        }
      }
    }
  }
  if (config.unknown_penalty > 0.0) {
    grid.extra_cost.assign(cells, 0.0f);
    for (std::size_t i = 0; i < cells; ++i) {
      const bool unknown = (!known.empty() && known[i] == 0) || std::isnan(probability[i]);
      if (unknown) grid.extra_cost[i] = static_cast<float>(config.unknown_penalty);
    }
  }
  return grid;
}

}  // namespace entropy_explorer::planning
