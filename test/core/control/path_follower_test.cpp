#include "entropy_explorer/core/control/path_follower.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "entropy_explorer/core/planning/replanner.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "entropy_explorer/core/world/world.h"
#include "entropy_explorer/core/world/world_raster.h"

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

TEST(PathFollowerTest, BadSafetyConfigIsPrefixedAndOnlyCheckedForPd) {
  PathFollowerConfig config;
  config.safety.guard_horizon_steps = 0;
  config.safety.min_speed_mps = -1.0;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].rfind("safety/min_speed_mps = -1", 0), 0u) << errors[0];
  EXPECT_EQ(errors[1].rfind("safety/guard_horizon_steps = 0", 0), 0u) << errors[1];
  EXPECT_THROW(PathFollower{config}, std::invalid_argument);
  config.controller = ControllerType::kOpenLoop;
  EXPECT_TRUE(config.Validate().empty());
}

// An L of 1 m wide corridors: along y in [0, 1] from x = 0 to 6, then up x in [5, 6] to y = 6;
// the block [0, 5] x [1, 6] fills the inside of the L. Inner corner at (5, 1).
world::World LCorridor() {
  world::World w;
  w.name = "l_corridor";
  w.boundary_min = Vec2(0.0, 0.0);
  w.boundary_max = Vec2(6.0, 6.0);
  w.start = Vec2(0.5, 0.5);
  w.obstacles.push_back(
      world::Polygon{{Vec2(0.0, 1.0), Vec2(5.0, 1.0), Vec2(5.0, 6.0), Vec2(0.0, 6.0)}});
  return w;
}

// The true world as a fully known map, as the mapping stage would give it.
struct KnownMap {
  GridInfo info;
  std::vector<float> probability;
};

KnownMap MapOf(const world::World& w) {
  KnownMap m;
  m.info = world::WorldGridInfo(w, 0.1, 1.0);
  const std::vector<std::uint8_t> occupied = world::RasterizeOccupied(w, m.info);
  m.probability.assign(occupied.begin(), occupied.end());
  return m;
}

struct Drive {
  double min_wall_distance_m = std::numeric_limits<double>::infinity();
  int collisions = 0;
  bool reached = false;
  GuardStats guard;
};

// The step ring in miniature: the planner replans from the pose, the follower commands, the
// simulator moves the robot with control noise. The pose is the true position plus `offset`
// (zero: the follower is tested, not localization; else an estimate that is off, as when the
// filter has lost track). `fixed_path` replaces the planner when not empty. With `use_scan` the
// follower is handed each step's true LiDAR scan (base_link) for its scan guard.
Drive DriveL(const PathFollowerConfig& config, std::uint64_t seed,
             const std::vector<Vec2>& fixed_path = {}, const Vec2& offset = Vec2::Zero(),
             bool use_scan = false) {
  const world::World w = LCorridor();
  const KnownMap map = MapOf(w);
  sim::SimulatorConfig sc;
  sc.seed = seed;  // control noise 0.1 m/s per axis
  sim::Simulator sim(w, sc);
  planning::Replanner planner{planning::ReplannerConfig{}};
  planner.SetMap(map.info, map.probability, {});
  PathFollower follower(config);
  follower.SetMap(map.info, map.probability, {});
  const Vec2 goal(5.5, 5.5);
  std::vector<float> ranges;
  mapping::ScanView view;
  view.angle_min_rad = sim.lidar().angle_min_rad;
  view.angle_increment_rad = sim.lidar().EffectiveAngleIncrement();
  view.range_min_m = sim.lidar().min_range_m;
  view.range_max_m = sim.lidar().max_range_m;
  Drive d;
  for (int k = 0; k < 1200 && !d.reached; ++k) {
    const Vec2 p = sim.true_position() + offset;
    if (fixed_path.empty()) {
      planner.Step(p, goal);
      follower.UpdatePath(planner.path());
    } else {
      follower.UpdatePath(fixed_path);
    }
    if (use_scan) {
      sim.Scan(&ranges);
      view.ranges = ranges.data();
      view.count = static_cast<int>(ranges.size());
      EXPECT_TRUE(follower.SetScan(view));
    }
    sim.Step(follower.Compute(p, sc.dt_s));
    d.min_wall_distance_m = std::min(d.min_wall_distance_m, w.DistanceToWalls(sim.true_position()));
    d.reached = (sim.true_position() + offset - goal).norm() < 0.3;
  }
  d.collisions = sim.collisions();
  d.guard = follower.guard_stats();
  return d;
}

TEST(PathFollowerTest, OnAnLCorridorWithControlNoiseTheTrueDiscNeverComesNearAWall) {
  // The robot's true disc (radius 0.1 m) must stay at least one robot radius clear of every
  // wall: the centre at least 0.2 m from it, for 20 noise seeds.
  const double radius = sim::SimulatorConfig().robot_radius_m;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Drive d = DriveL(PathFollowerConfig{}, seed);
    EXPECT_TRUE(d.reached) << "seed " << seed;
    EXPECT_EQ(d.collisions, 0) << "seed " << seed;
    EXPECT_GT(d.min_wall_distance_m, 2.0 * radius) << "seed " << seed;
  }
}

TEST(PathFollowerTest, AStalePathThroughTheCornerIsGuardedAlongTheWall) {
  // A straight path from the start to the goal runs through the block (as a plan made before
  // the block was mapped would): the guard slows, slides, stops and backs out the commands so
  // that the true disc never touches a wall, for 20 noise seeds, and still gets round the corner.
  const double radius = sim::SimulatorConfig().robot_radius_m;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Drive d = DriveL(PathFollowerConfig{}, seed, {Vec2(0.5, 0.5), Vec2(5.5, 5.5)});
    EXPECT_TRUE(d.reached) << "seed " << seed;
    EXPECT_EQ(d.collisions, 0) << "seed " << seed;
    EXPECT_GT(d.min_wall_distance_m, radius) << "seed " << seed;
    EXPECT_GT(d.guard.interventions, 0u) << "seed " << seed;
  }
  // Without the guard the same path drives into the block.
  PathFollowerConfig off;
  off.safety.enabled = false;
  EXPECT_GT(DriveL(off, 0, {Vec2(0.5, 0.5), Vec2(5.5, 5.5)}).collisions, 0);
}

TEST(PathFollowerTest, WithAWrongEstimateTheScanGuardKeepsTheTrueDiscOffTheWalls) {
  // Estimated 0.55 m above the truth: following the corridor's centre by the estimate puts the
  // true robot against the lower wall. The map guard, which works at the estimate, lets it (1-28
  // collisions on each of these seeds); the scan guard sees the wall where it is and keeps the
  // true disc at its margin (the robot then stands: it cannot follow a path it is not on).
  const Vec2 offset(0.0, 0.55);
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const Drive with = DriveL(PathFollowerConfig{}, seed, {}, offset, true);
    EXPECT_EQ(with.collisions, 0) << "seed " << seed;
    EXPECT_GT(with.min_wall_distance_m, sim::SimulatorConfig().robot_radius_m) << "seed " << seed;
    EXPECT_GT(with.guard.scan_interventions, 0u) << "seed " << seed;
    const Drive without = DriveL(PathFollowerConfig{}, seed, {}, offset, false);
    EXPECT_GT(without.collisions, 0) << "seed " << seed << ": the map guard alone sufficed";
  }
  // scan_guard.enabled false: as without a scan.
  PathFollowerConfig off;
  off.scan_guard.enabled = false;
  EXPECT_EQ(DriveL(off, 0, {}, offset, true).guard.scan_commands, 0u);
}

TEST(PathFollowerTest, BadScanGuardConfigIsNamedForPdOnly) {
  PathFollowerConfig config;
  config.scan_guard.radius_m = 0.0;
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("scan_guard/radius_m = 0", 0), 0u) << errors[0];
  config.controller = ControllerType::kOpenLoop;
  EXPECT_TRUE(config.Validate().empty());
}

TEST(PathFollowerTest, TheGuardCountsItsInterventionsAndNeedsAMap) {
  PathFollower follower(PathFollowerConfig{});
  follower.UpdatePath({Vec2(0.5, 0.8), Vec2(0.5, 3.0)});
  follower.Compute(Vec2(0.5, 0.5), 0.1);
  EXPECT_EQ(follower.guard_stats().commands, 0u) << "no map yet: nothing is guarded";
  const KnownMap map = MapOf(LCorridor());
  EXPECT_FALSE(follower.SetMap(map.info, std::vector<float>(3, 0.0f), {}));
  ASSERT_TRUE(follower.SetMap(map.info, map.probability, {}));
  // Heading up into the block's face at y = 1 from 0.2 m below it (clearance = radius + margin).
  const Vec2 u = follower.Compute(Vec2(0.5, 0.8), 0.1);
  EXPECT_EQ(u, Vec2::Zero());
  EXPECT_EQ(follower.last_safety().action, GuardAction::kStopped);
  EXPECT_EQ(follower.guard_stats().commands, 1u);
  EXPECT_EQ(follower.guard_stats().stopped, 1u);
  EXPECT_EQ(follower.guard_stats().interventions, 1u);
}

}  // namespace
}  // namespace entropy_explorer::control
