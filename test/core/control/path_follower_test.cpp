#include "entropy_explorer/core/control/path_follower.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace entropy_explorer::control {
namespace {

TEST(PathFollowerTest, ControllerNamesRoundTripAndUnknownNamesAreRefused) {
  for (ControllerType t : {ControllerType::kPd, ControllerType::kOpenLoop}) {
    EXPECT_EQ(ParseControllerType(ToString(t)), t);
  }
  EXPECT_FALSE(ParseControllerType("pid"));
  EXPECT_FALSE(ParseControllerType(""));
}

TEST(PathFollowerTest, BadConfigOfTheSelectedControllerIsPrefixed) {
  PathFollowerConfig config;
  config.pd.kp = -1.0;
  ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("pd/kp", 0), 0u) << errors[0];
  EXPECT_THROW(PathFollower{config}, std::invalid_argument);

  config.controller = ControllerType::kOpenLoop;
  EXPECT_TRUE(config.Validate().empty()) << "the unused PD config is not checked";
  config.open_loop.nominal_speed_mps = 0.0;
  errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("open_loop/nominal_speed_mps", 0), 0u) << errors[0];
}

TEST(PathFollowerTest, TheSamePathDoesNotRestartTheController) {
  PathFollower follower(PathFollowerConfig{});
  const std::vector<Vec2> path = {Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(2.0, 0.0)};
  EXPECT_TRUE(follower.UpdatePath(path));
  Vec2 p(0.0, 0.0);
  for (int k = 0; k < 15; ++k) p += follower.Compute(p, 0.1) * 0.1;
  const Vec2 before = follower.Compute(p, 0.1);
  EXPECT_FALSE(follower.UpdatePath(path));
  // Still driving to the same waypoint: the command is unchanged by the re-sent path.
  EXPECT_NEAR((follower.Compute(p, 0.1) - before).norm(), 0.0, 0.2);
  EXPECT_GT(follower.Compute(p, 0.1).x(), 0.0);
}

TEST(PathFollowerTest, PdReachesTheEndAndStopsAnEmptyPathStopsAtOnce) {
  PathFollower follower(PathFollowerConfig{});
  follower.UpdatePath({Vec2(0.0, 0.0), Vec2(1.0, 1.0)});
  Vec2 p(0.0, 0.0);
  for (int k = 0; k < 100 && !follower.Done(); ++k) p += follower.Compute(p, 0.1) * 0.1;
  EXPECT_TRUE(follower.Done());
  EXPECT_LT((p - Vec2(1.0, 1.0)).norm(), 0.2);
  EXPECT_EQ(follower.Compute(p, 0.1), Vec2::Zero());

  follower.UpdatePath({Vec2(0.0, 0.0), Vec2(5.0, 0.0)});
  EXPECT_FALSE(follower.Done());
  EXPECT_TRUE(follower.UpdatePath({}));
  EXPECT_TRUE(follower.Done());
  EXPECT_EQ(follower.Compute(p, 0.1), Vec2::Zero());
}

TEST(PathFollowerTest, OpenLoopLandsOnTheEndOfTheSegments) {
  PathFollowerConfig config;
  config.controller = ControllerType::kOpenLoop;
  config.open_loop.nominal_speed_mps = 0.5;
  PathFollower follower(config);
  follower.UpdatePath({Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(1.0, 0.75)});
  Vec2 p(0.0, 0.0);
  for (int k = 0; k < 100; ++k) p += follower.Compute(p, 0.1) * 0.1;
  EXPECT_TRUE(follower.Done());
  EXPECT_NEAR((p - Vec2(1.0, 0.75)).norm(), 0.0, 1e-9);
}

TEST(PathFollowerTest, ANonFiniteWaypointKeepsTheOldPath) {
  PathFollower follower(PathFollowerConfig{});
  const std::vector<Vec2> path = {Vec2(0.0, 0.0), Vec2(1.0, 0.0)};
  follower.UpdatePath(path);
  EXPECT_FALSE(follower.UpdatePath({Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0)}));
  EXPECT_EQ(follower.path(), path);
}

}  // namespace
}  // namespace entropy_explorer::control
