#include "entropy_explorer/core/exploration/entropy_layers.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "entropy_explorer/core/common/validation.h"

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

namespace {

cv::Rect Grown(const cv::Rect& r, int by, int w, int h) {
  return cv::Rect(r.x - by, r.y - by, r.width + 2 * by, r.height + 2 * by) & cv::Rect(0, 0, w, h);
}

// Recomputes the entropy of the changed cells: rows with a new stamp, compared with the
// log-odds kept from the last call bit for bit, from their first to their last changed column
// (every cell when not incremental). Returns the first and last changed row (-1 when none).
std::pair<int, int> UpdateEntropy(const std::vector<float>& log_odds,
                                  const std::vector<uint64_t>& stamps, bool incremental,
                                  EntropyLayers* layers) {
  const int w = layers->info.width;
  const int h = layers->info.height;
  const float* table = EntropyTable().data();
  int first_row = h;
  int last_row = -1;
  for (int y = 0; y < h; ++y) {
    if (incremental &&
        layers->source_row_stamps[static_cast<size_t>(y)] == stamps[static_cast<size_t>(y)]) {
      continue;
    }
    const size_t row = static_cast<size_t>(y) * w;
    const float* l = log_odds.data() + row;
    float* kept = layers->source_log_odds.data() + row;
    int x0 = 0;
    int x1 = w - 1;
    if (incremental) {
      while (x0 < w && std::memcmp(l + x0, kept + x0, sizeof(float)) == 0) ++x0;
      if (x0 == w) continue;
      while (std::memcmp(l + x1, kept + x1, sizeof(float)) == 0) --x1;
    }
    float* hv = layers->entropy.ptr<float>(y);
    for (int x = x0; x <= x1; ++x) hv[x] = TableEntropy(table, l[x]);
    if (incremental) std::copy(l + x0, l + x1 + 1, kept + x0);  // a full pass copied them all
    first_row = std::min(first_row, y);
    last_row = y;
  }
  return {first_row, last_row};
}

// Recomputes Hs and the Sobel derivatives over the rows the `changed` entropy rows reach;
// returns that region (the changed rows grown by 2, clipped to the grid).
cv::Rect UpdateGradients(const cv::Rect& changed, EntropyLayers* layers) {
  const int w = layers->info.width;
  const int h = layers->info.height;
  // The 3x3 mean as a direct 3x3 correlation with 1/9 weights: the same filter as cv::blur,
  // 3x faster here than its running-sum box filter, and free of running-sum drift. On rows of
  // the full image OpenCV reads the real rows around them (the border rule applies only at
  // the image's edges), so their values are those of a full pass.
  // Whole rows: OpenCV's separable Sobel rounds differently on a narrower region (SIMD blocks
  // start elsewhere), while full-width rows give a full pass's values bit for bit.
  const cv::Rect rows(0, changed.y, w, changed.height);
  const cv::Rect smoothed_box = Grown(rows, 1, w, h);
  const cv::Rect gradient_box = Grown(rows, 2, w, h);
  static const cv::Mat kMean = cv::Mat::ones(3, 3, CV_32FC1) / 9.0;
  cv::Mat smoothed_roi = layers->smoothed(smoothed_box);
  cv::filter2D(layers->entropy(smoothed_box), smoothed_roi, CV_32F, kMean, cv::Point(-1, -1), 0.0,
               cv::BORDER_REFLECT_101);
  cv::Mat gx_roi = layers->gradient_x(gradient_box);
  cv::Mat gy_roi = layers->gradient_y(gradient_box);
  cv::Sobel(layers->smoothed(gradient_box), gx_roi, CV_32F, 1, 0, 3, 1.0, 0.0,
            cv::BORDER_REFLECT_101);
  cv::Sobel(layers->smoothed(gradient_box), gy_roi, CV_32F, 0, 1, 3, 1.0, 0.0,
            cv::BORDER_REFLECT_101);
  return gradient_box;
}

// The gradient magnitude over the rows of gradient_box, zero unless above floor_value, and its
// maximum per row into layers->row_max.
void FloorMagnitude(const cv::Rect& gradient_box, float floor_value, EntropyLayers* layers) {
  const int w = layers->info.width;
  // Magnitude and the floor (cv::THRESH_TOZERO's rule: kept only when above it), with the
  // maximum per row, in loops the compiler vectorises: the sum of squares, cv::sqrt (IEEE
  // square roots, so the values are std::sqrt's), then the floor and the maximum taken over
  // the bit patterns (the values are >= 0 and not NaN there, so they order as integers).
  for (int y = gradient_box.y; y < gradient_box.y + gradient_box.height; ++y) {
    const float* gx = layers->gradient_x.ptr<float>(y);
    const float* gy = layers->gradient_y.ptr<float>(y);
    float* m = layers->magnitude.ptr<float>(y);
    for (int x = 0; x < w; ++x) m[x] = gx[x] * gx[x] + gy[x] * gy[x];
  }
  cv::Mat magnitude_roi = layers->magnitude(gradient_box);
  cv::sqrt(magnitude_roi, magnitude_roi);
  for (int y = gradient_box.y; y < gradient_box.y + gradient_box.height; ++y) {
    float* m = layers->magnitude.ptr<float>(y);
    std::int32_t row_max = 0;
    for (int x = 0; x < w; ++x) {
      const float v = m[x] > floor_value ? m[x] : 0.0f;
      m[x] = v;
      std::int32_t bits;
      std::memcpy(&bits, &v, sizeof(bits));
      row_max = std::max(row_max, bits);
    }
    std::memcpy(&layers->row_max[static_cast<size_t>(y)], &row_max, sizeof(row_max));
  }
}

}  // namespace

void ComputeEntropyLayers(const mapping::OccupancyGrid& map, EntropyLayers* layers,
                          const EntropyLayersConfig& config) {
  ThrowIfErrors(config.Validate(), "invalid EntropyLayersConfig:");
  const GridInfo& info = map.info();
  const int w = info.width;
  const int h = info.height;
  const std::vector<float>& log_odds = map.log_odds();
  const std::vector<uint64_t>& stamps = map.row_stamps();
  const bool incremental = layers->info == info && layers->source_floor == config.gradient_floor &&
                           layers->source_row_stamps.size() == stamps.size() &&
                           layers->source_log_odds.size() == log_odds.size() &&
                           layers->entropy.rows == h && layers->entropy.cols == w &&
                           static_cast<int>(layers->row_max.size()) == h;
  if (!incremental) {
    layers->info = info;
    layers->source_floor = config.gradient_floor;
    layers->entropy.create(h, w, CV_32FC1);
    layers->smoothed.create(h, w, CV_32FC1);
    layers->gradient_x.create(h, w, CV_32FC1);
    layers->gradient_y.create(h, w, CV_32FC1);
    layers->magnitude.create(h, w, CV_32FC1);
    layers->gradient.create(h, w, CV_32FC1);
    layers->row_max.assign(static_cast<size_t>(h), 0.0f);
    layers->source_log_odds = log_odds;
  }
  const auto [first_row, last_row] = UpdateEntropy(log_odds, stamps, incremental, layers);
  layers->source_row_stamps = stamps;
  if (last_row < 0) {
    layers->last_recomputed_cells = 0;
    return;
  }
  const cv::Rect changed(0, first_row, w, last_row - first_row + 1);
  const cv::Rect gradient_box = UpdateGradients(changed, layers);
  FloorMagnitude(gradient_box, static_cast<float>(config.gradient_floor), layers);
  float max_value = 0.0f;
  for (float v : layers->row_max) max_value = std::max(max_value, v);
  // G = magnitude / max: everywhere when the maximum changed, else in the region only.
  const cv::Rect scaled_box =
      incremental && max_value == static_cast<float>(layers->gradient_max) ? gradient_box
                                                                            : cv::Rect(0, 0, w, h);
  layers->gradient_max = max_value;
  const float scale = max_value > 0.0f ? static_cast<float>(1.0 / max_value) : 0.0f;
  for (int y = scaled_box.y; y < scaled_box.y + scaled_box.height; ++y) {
    const float* m = layers->magnitude.ptr<float>(y);
    float* g = layers->gradient.ptr<float>(y);
    for (int x = scaled_box.x; x < scaled_box.x + scaled_box.width; ++x) g[x] = m[x] * scale;
  }
  layers->last_recomputed_cells = gradient_box.area();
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
