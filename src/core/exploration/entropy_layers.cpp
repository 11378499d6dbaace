#include "entropy_explorer/core/exploration/entropy_layers.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace entropy_explorer::exploration {
namespace {

constexpr float kBinsPerUnit = 256.0f;
constexpr float kMaxAbsLogOdds = 50.0f;

double ExactEntropy(double abs_l) {
  // With the smaller probability q written out, so that large |L| does not cancel to 0 - 0.
  const double q = 1.0 / (1.0 + std::exp(abs_l));
  const double p = 1.0 - q;
  return (q > 0.0 ? -q * std::log(q) : 0.0) - p * std::log(p);
}

const std::vector<float>& EntropyTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(static_cast<size_t>(kMaxAbsLogOdds * kBinsPerUnit) + 2);
    for (size_t i = 0; i < t.size(); ++i) {
      t[i] = static_cast<float>(ExactEntropy(static_cast<double>(i) / kBinsPerUnit));
    }
    return t;
  }();
  return table;
}

inline float TableEntropy(const float* table, float log_odds) {
  const float x = std::min(std::abs(log_odds), kMaxAbsLogOdds) * kBinsPerUnit;
  const int i = static_cast<int>(x);
  const float frac = x - static_cast<float>(i);
  return table[i] + frac * (table[i + 1] - table[i]);
}

}  // namespace

ValidationErrors EntropyLayersConfig::Validate() const {
  ValidationErrors errors;
  if (!std::isfinite(gradient_floor) || gradient_floor < 0.0) {
    std::ostringstream s;
    s << "gradient_floor = " << gradient_floor << " must be finite and >= 0";
    errors.push_back(s.str());
  }
  return errors;
}

float EntropyOfLogOdds(float log_odds) {
  if (std::isnan(log_odds)) return static_cast<float>(std::log(2.0));
  return TableEntropy(EntropyTable().data(), log_odds);
}

void ComputeEntropyLayers(const mapping::OccupancyGrid& map, EntropyLayers* layers,
                          const EntropyLayersConfig& config) {
  const ValidationErrors errors = config.Validate();
  if (!errors.empty()) {
    throw std::invalid_argument("EntropyLayersConfig: " + errors.front());
  }
  const GridInfo& info = map.info();
  layers->info = info;
  layers->entropy.create(info.height, info.width, CV_32FC1);
  const float* table = EntropyTable().data();
  const std::vector<float>& log_odds = map.log_odds();
  for (int y = 0; y < info.height; ++y) {
    const float* l = log_odds.data() + static_cast<size_t>(y) * info.width;
    float* h = layers->entropy.ptr<float>(y);
    for (int x = 0; x < info.width; ++x) h[x] = TableEntropy(table, l[x]);
  }

  // The 3x3 mean as a direct 3x3 correlation with 1/9 weights: the same filter as cv::blur,
  // 3x faster here than its running-sum box filter, and free of running-sum drift.
  static const cv::Mat kMean = cv::Mat::ones(3, 3, CV_32FC1) / 9.0;
  cv::filter2D(layers->entropy, layers->smoothed, CV_32F, kMean, cv::Point(-1, -1), 0.0,
               cv::BORDER_REFLECT_101);
  cv::Sobel(layers->smoothed, layers->gradient_x, CV_32F, 1, 0, 3, 1.0, 0.0,
            cv::BORDER_REFLECT_101);
  cv::Sobel(layers->smoothed, layers->gradient_y, CV_32F, 0, 1, 3, 1.0, 0.0,
            cv::BORDER_REFLECT_101);
  // Magnitude, the floor (cv::THRESH_TOZERO's rule: kept only when above it) and the maximum
  // in one pass over the two Sobel images, then the scaling.
  layers->gradient.create(info.height, info.width, CV_32FC1);
  const float floor_value = static_cast<float>(config.gradient_floor);
  float max_value = 0.0f;
  for (int y = 0; y < info.height; ++y) {
    const float* gx = layers->gradient_x.ptr<float>(y);
    const float* gy = layers->gradient_y.ptr<float>(y);
    float* g = layers->gradient.ptr<float>(y);
    for (int x = 0; x < info.width; ++x) {
      const float m = std::sqrt(gx[x] * gx[x] + gy[x] * gy[x]);
      g[x] = m > floor_value ? m : 0.0f;
      max_value = std::max(max_value, g[x]);
    }
  }
  layers->gradient_max = max_value;
  if (max_value > 0.0f) {
    const float scale = static_cast<float>(1.0 / max_value);
    for (int y = 0; y < info.height; ++y) {
      float* g = layers->gradient.ptr<float>(y);
      for (int x = 0; x < info.width; ++x) g[x] *= scale;
    }
  }
}

void LayerToPercent(const cv::Mat& layer, double full_scale, std::vector<int8_t>* data) {
  data->clear();
  if (layer.empty() || layer.type() != CV_32FC1 || !(full_scale > 0.0)) return;
  data->resize(static_cast<size_t>(layer.rows) * layer.cols);
  const double scale = 100.0 / full_scale;
  size_t i = 0;
  for (int y = 0; y < layer.rows; ++y) {
    const float* v = layer.ptr<float>(y);
    for (int x = 0; x < layer.cols; ++x, ++i) {
      if (std::isnan(v[x])) {
        (*data)[i] = -1;
      } else {
        (*data)[i] = static_cast<int8_t>(
            std::clamp(std::lround(static_cast<double>(v[x]) * scale), 0L, 100L));
      }
    }
  }
}

}  // namespace entropy_explorer::exploration
