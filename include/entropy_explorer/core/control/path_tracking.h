#pragma once

#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::control {

/// Cross-track error: distance, metres, from `p` to the nearest segment of the polyline `path`
/// (to the point itself for a one-point path). Infinity for an empty path.
double CrossTrackError(const std::vector<Vec2>& path, const Vec2& p);

}  // namespace entropy_explorer::control
