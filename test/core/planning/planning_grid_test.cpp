#include "entropy_explorer/core/planning/planning_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "test_grids.h"

namespace entropy_explorer::planning {
namespace {

GridInfo Info(int w, int h, double resolution) {
  GridInfo info;
  info.width = w;
  info.height = h;
  info.resolution_m = resolution;
  info.origin = Vec2(-2.0, 1.0);
  return info;
}

TEST(PlanningGridTest, InflationIsTheExactDiscAroundEveryObstacle) {
  const GridInfo info = Info(40, 30, 0.1);
  std::mt19937_64 rng(DeriveSeed(3, "grid"));
  std::vector<float> p(info.NumCells(), 0.5f);
  std::vector<std::uint8_t> known(info.NumCells(), 1);
  for (float& v : p) {
    const double u = NormalSampler::Uniform(rng);
    v = u < 0.03 ? 0.9f : (u < 0.5 ? 0.1f : 0.5f);
  }
  InflationConfig config;  // 0.1 + 0.2 = 0.3 m = 3 cells
  const PlanningGrid grid = BuildPlanningGrid(info, p, known, config);
  ASSERT_TRUE(grid.Validate().empty());
  // Brute force: blocked iff some obstacle centre is within 3 cells (distance^2 <= 9).
  int blocked = 0;
  for (int y = 0; y < info.height; ++y) {
    for (int x = 0; x < info.width; ++x) {
      bool near = false;
      for (int oy = 0; oy < info.height && !near; ++oy) {
        for (int ox = 0; ox < info.width && !near; ++ox) {
          if (p[info.Index(Cell(ox, oy))] > 0.5f) {
            near = (ox - x) * (ox - x) + (oy - y) * (oy - y) <= 9;
          }
        }
      }
      EXPECT_EQ(grid.blocked[info.Index(Cell(x, y))] != 0, near) << x << "," << y;
      blocked += near ? 1 : 0;
    }
  }
  EXPECT_GT(blocked, 100);
  EXPECT_LT(blocked, info.NumCells());
  EXPECT_TRUE(grid.extra_cost.empty());
}

// The soft band is exactly the ring between the blocked disc and the outer disc, charged
// soft_cost_m on top of the unknown penalty; without a band nothing changes.
TEST(PlanningGridTest, SoftBandIsTheRingBeyondTheBlockedDisc) {
  const GridInfo info = Info(40, 30, 0.1);
  std::mt19937_64 rng(DeriveSeed(4, "grid"));
  std::vector<float> p(info.NumCells(), 0.5f);
  std::vector<std::uint8_t> known(info.NumCells(), 1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double u = NormalSampler::Uniform(rng);
    p[i] = u < 0.01 ? 0.9f : 0.1f;
    known[i] = NormalSampler::Uniform(rng) < 0.2 ? 0 : 1;
  }
  InflationConfig config;
  config.margin_m = 0.1;       // blocked within 0.2 m = 2 cells
  config.soft_margin_m = 0.2;  // soft to 0.4 m = 4 cells
  config.soft_cost_m = 0.5;
  config.unknown_penalty = 0.25;
  const PlanningGrid grid = BuildPlanningGrid(info, p, known, config);
  ASSERT_TRUE(grid.Validate().empty());
  ASSERT_EQ(grid.soft.size(), p.size());
  int soft = 0;
  for (int y = 0; y < info.height; ++y) {
    for (int x = 0; x < info.width; ++x) {
      int nearest2 = 1 << 30;
      for (int oy = 0; oy < info.height; ++oy) {
        for (int ox = 0; ox < info.width; ++ox) {
          if (p[info.Index(Cell(ox, oy))] > 0.5f) {
            nearest2 = std::min(nearest2, (ox - x) * (ox - x) + (oy - y) * (oy - y));
          }
        }
      }
      const std::size_t i = info.Index(Cell(x, y));
      const bool in_band = nearest2 > 4 && nearest2 <= 16;
      EXPECT_EQ(grid.blocked[i] != 0, nearest2 <= 4) << x << "," << y;
      EXPECT_EQ(grid.soft[i] != 0, in_band) << x << "," << y;
      const float expected = (known[i] == 0 ? 0.25f : 0.0f) + (in_band ? 0.5f : 0.0f);
      EXPECT_EQ(grid.extra_cost[i], expected) << x << "," << y;
      soft += in_band ? 1 : 0;
    }
  }
  EXPECT_GT(soft, 50);
  config.soft_margin_m = 0.0;
  config.unknown_penalty = 0.0;
  const PlanningGrid hard = BuildPlanningGrid(info, p, known, config);
  EXPECT_TRUE(hard.soft.empty());
  EXPECT_TRUE(hard.extra_cost.empty());
  EXPECT_EQ(hard.blocked, grid.blocked);
}

TEST(PlanningGridTest, UnknownCellsAreFreeWithOptionalPenalty) {
  const GridInfo info = Info(5, 1, 1.0);
  const std::vector<float> p = {0.5f, 0.2f, 0.5f, std::numeric_limits<float>::quiet_NaN(), 0.5f};
  const std::vector<std::uint8_t> known = {0, 1, 1, 1, 0};
  InflationConfig config;
  config.robot_radius_m = 0.0;
  config.margin_m = 0.0;
  PlanningGrid grid = BuildPlanningGrid(info, p, known, config);
  for (std::uint8_t b : grid.blocked) EXPECT_EQ(b, 0);  // P = 0.5 is not > 0.5
  EXPECT_TRUE(grid.extra_cost.empty());
  config.unknown_penalty = 2.5;
  grid = BuildPlanningGrid(info, p, known, config);
  ASSERT_EQ(grid.extra_cost.size(), 5u);
  EXPECT_EQ(grid.extra_cost, (std::vector<float>{2.5f, 0.0f, 0.0f, 2.5f, 2.5f}));
  // Without a known mask only NaN counts as unknown.
  grid = BuildPlanningGrid(info, p, {}, config);
  EXPECT_EQ(grid.extra_cost, (std::vector<float>{0.0f, 0.0f, 0.0f, 2.5f, 0.0f}));
}

TEST(PlanningGridTest, ThresholdAndZeroRadius) {
  const GridInfo info = Info(3, 1, 0.5);
  const std::vector<float> p = {0.6f, 0.7f, 0.95f};
  InflationConfig config;
  config.robot_radius_m = 0.0;
  config.margin_m = 0.0;
  config.occupied_threshold = 0.65;
  const PlanningGrid grid = BuildPlanningGrid(info, p, {}, config);
  EXPECT_EQ(grid.blocked, (std::vector<std::uint8_t>{0, 1, 1}));
  EXPECT_FALSE(grid.IsBlocked(Cell(0, 0)));
  EXPECT_TRUE(grid.IsBlocked(Cell(-1, 0)));  // outside is blocked
  EXPECT_TRUE(grid.IsBlocked(Cell(3, 0)));
}

TEST(PlanningGridTest, BadConfigListsEveryField) {
  InflationConfig config;
  config.robot_radius_m = -0.1;
  config.margin_m = std::numeric_limits<double>::infinity();
  config.occupied_threshold = 1.0;
  config.unknown_penalty = -1.0;
  config.soft_margin_m = -0.2;
  config.soft_cost_m = std::numeric_limits<double>::quiet_NaN();
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 6u);
  EXPECT_NE(errors[0].find("robot_radius_m = -0.1"), std::string::npos);
  EXPECT_NE(errors[1].find("margin_m"), std::string::npos);
  EXPECT_NE(errors[2].find("occupied_threshold = 1"), std::string::npos);
  EXPECT_NE(errors[3].find("unknown_penalty = -1"), std::string::npos);
  EXPECT_NE(errors[4].find("soft_margin_m = -0.2"), std::string::npos) << errors[4];
  EXPECT_NE(errors[5].find("soft_cost_m"), std::string::npos) << errors[5];
  EXPECT_TRUE(InflationConfig().Validate().empty());
  const GridInfo info = Info(2, 2, 0.1);
  EXPECT_THROW(BuildPlanningGrid(info, std::vector<float>(4, 0.1f), {}, config),
               std::invalid_argument);
}

TEST(PlanningGridTest, SizeMismatchesAreClearErrors) {
  const GridInfo info = Info(2, 2, 0.1);
  try {
    BuildPlanningGrid(info, std::vector<float>(3, 0.1f), {}, InflationConfig());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("probability has 3 cells, the grid 4"), std::string::npos);
  }
  EXPECT_THROW(BuildPlanningGrid(info, std::vector<float>(4, 0.1f), std::vector<std::uint8_t>(5, 1),
                                 InflationConfig()),
               std::invalid_argument);
  EXPECT_THROW(BuildPlanningGrid(Info(0, 2, 0.1), {}, {}, InflationConfig()),
               std::invalid_argument);
  PlanningGrid grid;
  grid.info = info;
  grid.blocked.assign(4, 0);
  grid.extra_cost.assign(2, 0.0f);
  const ValidationErrors errors = grid.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("extra_cost has 2 entries"), std::string::npos);
  grid.extra_cost.clear();
  grid.soft.assign(3, 0);
  const ValidationErrors soft_errors = grid.Validate();
  ASSERT_EQ(soft_errors.size(), 1u);
  EXPECT_NE(soft_errors[0].find("soft has 3 entries"), std::string::npos);
}

}  // namespace
}  // namespace entropy_explorer::planning
