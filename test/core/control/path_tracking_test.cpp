#include "entropy_explorer/core/control/path_tracking.h"

#include <gtest/gtest.h>

#include <cmath>

namespace entropy_explorer::control {
namespace {

TEST(CrossTrackErrorTest, DistanceToNearestSegment) {
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(4, 0), Vec2(4, 4)};
  EXPECT_NEAR(CrossTrackError(path, Vec2(2, 1)), 1.0, 1e-12);     // beside segment 0
  EXPECT_NEAR(CrossTrackError(path, Vec2(3, 2)), 1.0, 1e-12);     // beside segment 1
  EXPECT_NEAR(CrossTrackError(path, Vec2(-3, 4)), 5.0, 1e-12);    // beyond the first end
  EXPECT_NEAR(CrossTrackError(path, Vec2(5, -1)), std::sqrt(2.0), 1e-12);  // at the corner
  EXPECT_NEAR(CrossTrackError(path, Vec2(4, 2)), 0.0, 1e-12);
}

TEST(CrossTrackErrorTest, DegeneratePaths) {
  EXPECT_TRUE(std::isinf(CrossTrackError({}, Vec2(0, 0))));
  EXPECT_NEAR(CrossTrackError({Vec2(1, 1)}, Vec2(4, 5)), 5.0, 1e-12);
  EXPECT_NEAR(CrossTrackError({Vec2(1, 1), Vec2(1, 1)}, Vec2(4, 5)), 5.0, 1e-12);
}

}  // namespace
}  // namespace entropy_explorer::control
