#include "entropy_explorer/core/exploration/entropy_layers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>

#include "entropy_explorer/core/common/random.h"
#include "test_maps.h"

namespace entropy_explorer::exploration {
namespace {

using testing::FillBox;
using testing::UnknownMap;

double ExactH(double l) {
  const double p = 1.0 - 1.0 / (1.0 + std::exp(l));
  double h = 0.0;
  if (p > 0.0) h -= p * std::log(p);
  if (p < 1.0) h -= (1.0 - p) * std::log(1.0 - p);
  return h;
}

int Reflect(int i, int n) {
  if (i < 0) return -i;
  if (i >= n) return 2 * n - 2 - i;
  return i;
}

// Independent oracle in double: the report's 3x3 mean and Sobel kernels written out, mirrored
// borders like OpenCV's BORDER_REFLECT_101.
std::vector<double> OracleGradient(const mapping::OccupancyGrid& map, double* max_raw) {
  const int w = map.info().width;
  const int h = map.info().height;
  std::vector<double> hv(w * h), hs(w * h), g(w * h);
  for (int i = 0; i < w * h; ++i) hv[i] = ExactH(map.log_odds()[i]);
  auto at = [&](const std::vector<double>& v, int x, int y) {
    return v[Reflect(y, h) * w + Reflect(x, w)];
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) s += at(hv, x + dx, y + dy);
      }
      hs[y * w + x] = s / 9.0;
    }
  }
  *max_raw = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double gx = -at(hs, x - 1, y - 1) + at(hs, x + 1, y - 1) - 2 * at(hs, x - 1, y) +
                        2 * at(hs, x + 1, y) - at(hs, x - 1, y + 1) + at(hs, x + 1, y + 1);
      const double gy = -at(hs, x - 1, y - 1) - 2 * at(hs, x, y - 1) - at(hs, x + 1, y - 1) +
                        at(hs, x - 1, y + 1) + 2 * at(hs, x, y + 1) + at(hs, x + 1, y + 1);
      g[y * w + x] = std::sqrt(gx * gx + gy * gy);
      *max_raw = std::max(*max_raw, g[y * w + x]);
    }
  }
  return g;
}

TEST(EntropyOfLogOddsTest, MatchesTheFormulaEverywhere) {
  EXPECT_NEAR(EntropyOfLogOdds(0.0f), std::log(2.0), 1e-7);
  double worst = 0.0;
  for (double l = -60.0; l <= 60.0; l += 0.0137) {
    const float lf = static_cast<float>(l);
    worst = std::max(worst,
                     std::abs(EntropyOfLogOdds(lf) - ExactH(std::min(50.0, std::abs(double{lf})))));
    EXPECT_EQ(EntropyOfLogOdds(lf), EntropyOfLogOdds(-lf));
  }
  // Linear interpolation error h^2/8 max|H''| with h = 1/256, |H''| <= 1/4, plus float rounding.
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(EntropyOfLogOdds(std::numeric_limits<float>::quiet_NaN()), std::log(2.0), 1e-7);
}

TEST(EntropyLayersTest, MatchesTheDirectConvolutionOnARandomMap) {
  mapping::OccupancyGrid map = UnknownMap(37, 23);
  std::mt19937_64 rng(DeriveSeed(3, "layers_test"));
  for (int y = 0; y < 23; ++y) {
    for (int x = 0; x < 37; ++x) {
      if (NormalSampler::Uniform(rng) < 0.3) continue;  // stays unknown
      map.SetLogOdds(Cell(x, y), static_cast<float>(NormalSampler::Uniform(rng) * 20.0 - 10.0));
    }
  }
  EntropyLayers layers;
  ComputeEntropyLayers(map, &layers);
  double max_raw = 0.0;
  const std::vector<double> g = OracleGradient(map, &max_raw);
  ASSERT_EQ(layers.gradient.rows, 23);
  ASSERT_EQ(layers.gradient.cols, 37);
  EXPECT_NEAR(layers.gradient_max, max_raw, 1e-5);
  float largest = 0.0f;
  for (int y = 0; y < 23; ++y) {
    for (int x = 0; x < 37; ++x) {
      const double expected_h = ExactH(map.LogOdds(Cell(x, y)));
      EXPECT_NEAR(layers.entropy.at<float>(y, x), expected_h, 2e-6);
      // Float arithmetic on values <= ln 2 through two 3x3 filters: errors ~1e-6.
      EXPECT_NEAR(layers.gradient.at<float>(y, x), g[y * 37 + x] / max_raw, 1e-5) << x << "," << y;
      EXPECT_GE(layers.gradient.at<float>(y, x), 0.0f);
      EXPECT_LE(layers.gradient.at<float>(y, x), 1.0f);
      largest = std::max(largest, layers.gradient.at<float>(y, x));
    }
  }
  EXPECT_FLOAT_EQ(largest, 1.0f);
}

TEST(EntropyLayersTest, KnownUnknownEdgeKnownAnswer) {
  // Columns 0..9 known free (H = H(10) ~ 5e-4), 10..19 unknown (ln 2). Away from the top and
  // bottom borders the picture is 1D: Hs is the 3-column mean, Gx = 4 (Hs[x+1] - Hs[x-1]) and
  // Gy = 0. The peak is between columns 9 and 10: Hs[8] = h0, Hs[9] = (2 h0 + u) / 3,
  // Hs[10] = (h0 + 2u) / 3, Hs[11] = u, so Gx[9] = Gx[10] = 4 (h0 + 2u - 3 h0) / 3.
  mapping::OccupancyGrid map = UnknownMap(20, 9);
  FillBox(&map, 0, 0, 9, 8, testing::kFree);
  EntropyLayers layers;
  ComputeEntropyLayers(map, &layers);
  const double h0 = ExactH(testing::kFree);
  const double u = std::log(2.0);
  EXPECT_NEAR(layers.gradient_max, 4.0 * (2.0 * u - 2.0 * h0) / 3.0, 1e-5);
  EXPECT_NEAR(layers.smoothed.at<float>(4, 9), (2 * h0 + u) / 3.0, 1e-6);
  EXPECT_FLOAT_EQ(layers.gradient.at<float>(4, 9), 1.0f);
  EXPECT_FLOAT_EQ(layers.gradient.at<float>(4, 10), 1.0f);
  // Gx[8] = 4 (Hs[9] - Hs[7]) = 4 (u - h0) / 3: half of the peak.
  EXPECT_NEAR(layers.gradient.at<float>(4, 8), 0.5, 1e-5);
  EXPECT_NEAR(layers.gradient.at<float>(4, 11), 0.5, 1e-5);
  EXPECT_EQ(layers.gradient.at<float>(4, 2), 0.0f);
  EXPECT_EQ(layers.gradient.at<float>(4, 17), 0.0f);
}

TEST(EntropyLayersTest, UniformMapsHaveNoGradient) {
  for (float l : {0.0f, testing::kFree, -2.5f}) {
    mapping::OccupancyGrid map = UnknownMap(41, 29);
    FillBox(&map, 0, 0, 40, 28, l);
    EntropyLayers layers;
    ComputeEntropyLayers(map, &layers);
    EXPECT_EQ(layers.gradient_max, 0.0) << l;
    EXPECT_EQ(cv::countNonZero(layers.gradient), 0) << l;
  }
}

// Layers updated in place after local changes equal a fresh full computation bit for bit,
// including changes at the grid's edges and corners, a change that lowers the maximum (every
// G rescaled), a new GridInfo (full pass) and no change (nothing recomputed).
TEST(EntropyLayersTest, IncrementalUpdatesEqualAFullRecomputation) {
  auto expect_same = [](const EntropyLayers& a, const EntropyLayers& b, const std::string& what) {
    for (const auto& [name, ma, mb] :
         {std::make_tuple("entropy", a.entropy, b.entropy),
          std::make_tuple("smoothed", a.smoothed, b.smoothed),
          std::make_tuple("gradient_x", a.gradient_x, b.gradient_x),
          std::make_tuple("gradient_y", a.gradient_y, b.gradient_y),
          std::make_tuple("magnitude", a.magnitude, b.magnitude),
          std::make_tuple("gradient", a.gradient, b.gradient)}) {
      ASSERT_EQ(ma.size(), mb.size()) << what << " " << name;
      EXPECT_EQ(cv::norm(ma, mb, cv::NORM_INF), 0.0) << what << " " << name;
    }
    EXPECT_EQ(a.gradient_max, b.gradient_max) << what;
  };
  mapping::OccupancyGrid map = UnknownMap(61, 47);
  std::mt19937_64 rng(DeriveSeed(5, "layers_incremental_test"));
  FillBox(&map, 5, 5, 40, 30, testing::kFree);
  FillBox(&map, 20, 10, 20, 25, testing::kOccupied);
  EntropyLayers layers;
  ComputeEntropyLayers(map, &layers);
  EXPECT_EQ(layers.last_recomputed_cells, 61 * 47);
  ComputeEntropyLayers(map, &layers);
  EXPECT_EQ(layers.last_recomputed_cells, 0);
  // Boxes x0, y0, x1, y1: interior, the four edges, a corner, one cell.
  const int boxes[][4] = {{30, 20, 45, 35}, {0, 10, 3, 20}, {57, 0, 60, 46}, {10, 0, 50, 1},
                          {0, 44, 60, 46},  {58, 44, 60, 46}, {33, 33, 33, 33}};
  for (const auto& b : boxes) {
    for (int y = b[1]; y <= b[3]; ++y) {
      for (int x = b[0]; x <= b[2]; ++x) {
        map.SetLogOdds(Cell(x, y), static_cast<float>(NormalSampler::Uniform(rng) * 20.0 - 10.0));
      }
    }
    ComputeEntropyLayers(map, &layers);
    const int grown = 61 * (std::min(46, b[3] + 2) - std::max(0, b[1] - 2) + 1);
    EXPECT_EQ(layers.last_recomputed_cells, grown) << b[0] << "," << b[1];
    EntropyLayers fresh;
    ComputeEntropyLayers(map, &fresh);
    expect_same(layers, fresh, "box " + std::to_string(b[0]) + "," + std::to_string(b[1]));
  }
  // Flatten everything but one small patch: the maximum drops and every G is rescaled.
  const double before = layers.gradient_max;
  FillBox(&map, 0, 0, 60, 46, testing::kFree);
  FillBox(&map, 10, 10, 11, 11, -9.0f);
  ComputeEntropyLayers(map, &layers);
  EXPECT_LT(layers.gradient_max, before);
  EntropyLayers fresh;
  ComputeEntropyLayers(map, &fresh);
  expect_same(layers, fresh, "flattened");
  // Two copies that diverge, in turns (the exploration benchmarks alternate two maps): the
  // row stamps tell the shared rows from the changed ones in both directions.
  mapping::OccupancyGrid twin = map;
  FillBox(&twin, 30, 5, 35, 8, testing::kOccupied);
  FillBox(&map, 2, 40, 6, 42, testing::kOccupied);
  for (int turn = 0; turn < 4; ++turn) {
    const mapping::OccupancyGrid& current = turn % 2 ? map : twin;
    ComputeEntropyLayers(current, &layers);
    EXPECT_LT(layers.last_recomputed_cells, 61 * 47) << turn;  // not a full pass
    EntropyLayers fresh_turn;
    ComputeEntropyLayers(current, &fresh_turn);
    expect_same(layers, fresh_turn, "turn " + std::to_string(turn));
  }
  // Another GridInfo: a full pass.
  const mapping::OccupancyGrid other = UnknownMap(20, 10);
  ComputeEntropyLayers(other, &layers);
  EXPECT_EQ(layers.last_recomputed_cells, 200);
  EntropyLayers fresh_other;
  ComputeEntropyLayers(other, &fresh_other);
  expect_same(layers, fresh_other, "other grid");
}

TEST(EntropyLayersTest, BadConfigIsNamed) {
  EntropyLayersConfig config;
  config.gradient_floor = -1.0;
  ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("gradient_floor"), std::string::npos);
  config.gradient_floor = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(config.Validate().size(), 1u);
  EntropyLayers layers;
  EXPECT_THROW(ComputeEntropyLayers(UnknownMap(3, 3), &layers, config), std::invalid_argument);
}

TEST(LayerToPercentTest, ScalesRoundsClampsAndMarksNan) {
  cv::Mat layer(1, 5, CV_32FC1);
  layer.at<float>(0, 0) = 0.0f;
  layer.at<float>(0, 1) = 0.347f;
  layer.at<float>(0, 2) = 0.5f;
  layer.at<float>(0, 3) = 7.0f;
  layer.at<float>(0, 4) = std::numeric_limits<float>::quiet_NaN();
  std::vector<int8_t> data;
  LayerToPercent(layer, 0.5, &data);
  ASSERT_EQ(data.size(), 5u);
  EXPECT_EQ(data[0], 0);
  EXPECT_EQ(data[1], 69);
  EXPECT_EQ(data[2], 100);
  EXPECT_EQ(data[3], 100);
  EXPECT_EQ(data[4], -1);
  LayerToPercent(layer, 0.0, &data);
  EXPECT_TRUE(data.empty());
  LayerToPercent(cv::Mat(), 1.0, &data);
  EXPECT_TRUE(data.empty());
}

}  // namespace
}  // namespace entropy_explorer::exploration
