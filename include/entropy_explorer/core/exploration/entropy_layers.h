#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "entropy_explorer/core/common/grid_info.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::exploration {

struct EntropyLayersConfig {
  /// Raw Sobel magnitudes at or below this (nats per cell) are set to 0 before scaling, so
  /// that float rounding noise (~1e-7) in a nearly uniform map is not scaled up to 1; a
  /// known/unknown edge gives ~0.9. >= 0.
  double gradient_floor = 1e-4;

  ValidationErrors Validate() const;
};

/// The per-cell layers of the report's entropy goal selection (SPEC section 6, steps 1-3), as
/// single-channel CV_32F images of the map's size: row = cell y, column = cell x, so the
/// element order is GridInfo's row-major index. Borders are mirrored (OpenCV's
/// BORDER_REFLECT_101): the grid edge itself creates no gradient.
struct EntropyLayers {
  GridInfo info;
  cv::Mat entropy;            ///< H = -P ln P - (1-P) ln(1-P), nats, in [0, ln 2]
  cv::Mat smoothed;           ///< Hs = 3x3 mean of H (cv::filter2D with 1/9 weights)
  cv::Mat gradient;           ///< G = sqrt(Gx^2 + Gy^2) / max, in [0, 1], Gx, Gy = 3x3 Sobel of Hs;
                              ///< all 0 when every raw magnitude is below the floor
  double gradient_max = 0.0;  ///< max raw magnitude (nats per cell) that G was divided by
  cv::Mat gradient_x;         ///< Gx (raw), kept so that repeated calls reuse the buffers
  cv::Mat gradient_y;         ///< Gy (raw)
  cv::Mat magnitude;          ///< sqrt(Gx^2 + Gy^2), 0 at or below the floor (before scaling)
  std::vector<float> row_max; ///< the largest magnitude per row
  /// The row stamps (OccupancyGrid::row_stamps) and log-odds of the map the layers were
  /// computed from and the config's floor: the next call recomputes only what changed since
  /// (see ComputeEntropyLayers). Clearing source_row_stamps forces a full pass.
  std::vector<uint64_t> source_row_stamps;
  std::vector<float> source_log_odds;
  double source_floor = -1.0;
  /// Cells recomputed by the last call: the rows holding changed cells, grown by the filters'
  /// reach (2 rows); the whole grid on a first call or a new GridInfo, none when unchanged.
  int last_recomputed_cells = 0;
};

/// H of a log-odds value, nats, from a lookup table over |L| (bins of 1/256, linear
/// interpolation: |error| < 1e-6 against the exact formula). |L| beyond 50 reads as 50.
float EntropyOfLogOdds(float log_odds);

/// Computes all layers of `map` into `layers`. When `layers` already holds the layers of a map
/// with the same GridInfo (and floor), only the rows from the first to the last holding cells
/// whose log-odds changed since (found through the row stamps, then compared bit for bit) are
/// recomputed (the entropy only over each row's changed columns), grown by 2 rows (the
/// reach of the 3x3 mean followed by the 3x3 Sobel): the OpenCV filters run on those rows of
/// the full images, reading the real rows around them, so every layer equals a full
/// recomputation's bit for bit (G is rescaled everywhere when the maximum changed; tested).
/// A full pass costs about 1 ms for 400 x 400 on one core (bench/goal_selector_bench.cpp).
/// Throws std::invalid_argument on an invalid config.
void ComputeEntropyLayers(const mapping::OccupancyGrid& map, EntropyLayers* layers,
                          const EntropyLayersConfig& config = EntropyLayersConfig());

/// A layer as nav_msgs/OccupancyGrid data: round(100 v / full_scale) clamped to [0, 100]
/// (NaN -> -1), row-major. For publishing the layers (full_scale ln 2 for H, 1 for G and V).
/// An empty or non-CV_32FC1 layer gives empty data.
void LayerToPercent(const cv::Mat& layer, double full_scale, std::vector<int8_t>* data);

}  // namespace entropy_explorer::exploration
