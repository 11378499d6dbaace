#include "entropy_explorer/core/localization/recovery.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "entropy_explorer/core/localization/slam.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "../sim/test_worlds.h"
#include "lidar_view.h"

namespace entropy_explorer::localization {
namespace {

using sim::testing::BoxWorld;
using testing::LidarView;
using sim::testing::Rect;

TEST(RecoveryConfigTest, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_TRUE(RecoveryConfig().Validate().empty());
  RecoveryConfig c;
  c.alpha_slow = 0.0;
  c.alpha_fast = 2.0;
  c.recover_p = 0.1;  // below uncertain_p
  c.keep_candidates = 0;
  c.near_radius_m = -1.0;
  c.near_candidates = -1;
  c.far_gain = std::nan("");
  c.far_confirm_steps = -1;
  c.max_unjudged_steps = -1;
  c.see_through_margin_m = -0.1;
  c.expected_beacon_range_m = -1.0;
  c.expected_beacon_radius_m = 0.0;
  c.expected_beacon_misses = -1;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 13u);
  EXPECT_NE(e[0].find("alpha_slow"), std::string::npos);
  EXPECT_NE(e[1].find("alpha_fast"), std::string::npos);
  EXPECT_NE(e[2].find("recover_p"), std::string::npos);
  EXPECT_NE(e[3].find("keep_candidates"), std::string::npos);
  EXPECT_NE(e[4].find("near_radius_m"), std::string::npos);
  EXPECT_NE(e[5].find("near_candidates"), std::string::npos);
  EXPECT_NE(e[6].find("far_gain"), std::string::npos);
  EXPECT_NE(e[7].find("far_confirm_steps"), std::string::npos);
  EXPECT_NE(e[8].find("max_unjudged_steps"), std::string::npos);
  EXPECT_NE(e[9].find("see_through_margin_m"), std::string::npos);
  EXPECT_NE(e[10].find("expected_beacon_range_m"), std::string::npos);
  EXPECT_NE(e[11].find("expected_beacon_radius_m"), std::string::npos);
  EXPECT_NE(e[12].find("expected_beacon_misses"), std::string::npos);
  EXPECT_THROW(AugmentedMcl{c}, std::invalid_argument);
}

TEST(AugmentedMclTest, AlarmOnlyWhenTheShortAverageFallsWellBelowTheLongOne) {
  RecoveryConfig config;
  config.warmup_steps = 10;
  AugmentedMcl mcl(config);
  for (int k = 0; k < 200; ++k) mcl.Update(std::log(1.0 + 0.1 * (k % 3)));  // steady, noisy
  EXPECT_EQ(mcl.state(), TrackingState::kTracking);
  EXPECT_LT(mcl.InjectionProbability(), config.uncertain_p);
  mcl.Update(std::nan(""));  // nothing measured: no change
  EXPECT_EQ(mcl.state(), TrackingState::kTracking);
  int steps = 0;
  while (mcl.state() != TrackingState::kRecovering && steps < 100) {
    mcl.Update(std::log(0.2));  // the fit collapses
    ++steps;
  }
  EXPECT_EQ(mcl.state(), TrackingState::kRecovering);
  EXPECT_LE(steps, 15);  // alpha_fast = 0.1: w_fast halves in about 7 steps
  EXPECT_GT(mcl.InjectionProbability(), config.recover_p);
}

// One step's own probability, which Slam compares with uncertain_p before it maps the step: 0
// during warm-up and for NaN; a step that fits as well as the long average, about 0; one that
// fits five times worse, 0.8, while the averaged p has barely moved.
TEST(AugmentedMclTest, StepProbabilityJudgesOneStepAgainstTheLongAverage) {
  RecoveryConfig config;
  config.warmup_steps = 10;
  AugmentedMcl mcl(config);
  EXPECT_EQ(mcl.StepProbability(std::log(0.01)), 0.0);  // before any step
  for (int k = 0; k < 10; ++k) mcl.Update(std::log(1.0));
  EXPECT_EQ(mcl.StepProbability(std::log(0.01)), 0.0);  // still warming up
  for (int k = 0; k < 100; ++k) mcl.Update(std::log(1.0));
  EXPECT_NEAR(mcl.StepProbability(std::log(1.0)), 0.0, 1e-9);
  EXPECT_EQ(mcl.StepProbability(std::log(2.0)), 0.0);  // better than usual: 0, not negative
  EXPECT_NEAR(mcl.StepProbability(std::log(0.2)), 0.8, 1e-9);
  EXPECT_EQ(mcl.StepProbability(std::nan("")), 0.0);
  mcl.Update(std::log(0.2));
  EXPECT_LT(mcl.InjectionProbability(), config.uncertain_p);
}

// An alarm is a verdict on judged fits: steps that cannot be judged (new ground, where an
// uncertain filter does not extend its maps) end it after max_unjudged_steps in a row, and the
// averages, which only judged steps move, bring it back if the fit is still poor.
TEST(AugmentedMclTest, AnAlarmDoesNotOutliveTheEvidenceForIt) {
  RecoveryConfig config;
  config.warmup_steps = 10;
  for (int limit : {0, 1, 10}) {
    config.max_unjudged_steps = limit;
    AugmentedMcl mcl(config);
    for (int k = 0; k < 200; ++k) mcl.Update(std::log(1.0));
    for (int k = 0; k < 12; ++k) mcl.Update(std::log(0.5));  // clearly worse: uncertain
    ASSERT_EQ(mcl.state(), TrackingState::kUncertain) << "limit " << limit;
    const double p = mcl.InjectionProbability();
    for (int k = 1; k < std::max(limit, 1); ++k) {
      mcl.Unjudged();
      EXPECT_EQ(mcl.state(), TrackingState::kUncertain) << "limit " << limit << " step " << k;
    }
    mcl.Unjudged();
    EXPECT_EQ(mcl.state(), limit == 0 ? TrackingState::kUncertain : TrackingState::kTracking)
        << "limit " << limit;
    for (int k = 0; k < 500; ++k) mcl.Unjudged();
    if (limit == 0) {
      EXPECT_EQ(mcl.state(), TrackingState::kUncertain);  // waits for evidence
    }
    EXPECT_DOUBLE_EQ(mcl.InjectionProbability(), p) << "unjudged steps moved the averages";
    mcl.Update(std::log(0.5));  // judged again, still poor: the alarm is back at once
    EXPECT_NE(mcl.state(), TrackingState::kTracking) << "limit " << limit;
  }
  // A judged step between unjudged ones starts the count again.
  config.max_unjudged_steps = 3;
  AugmentedMcl mcl(config);
  for (int k = 0; k < 200; ++k) mcl.Update(std::log(1.0));
  for (int k = 0; k < 12; ++k) mcl.Update(std::log(0.5));
  mcl.Unjudged();
  mcl.Unjudged();
  mcl.Update(std::log(0.5));
  mcl.Unjudged();
  mcl.Unjudged();
  EXPECT_NE(mcl.state(), TrackingState::kTracking);
  mcl.Unjudged();
  EXPECT_EQ(mcl.state(), TrackingState::kTracking);
}

// Two identical 4 x 4 m rooms 10 m apart (walls, a cabinet in the same corner of each), mapped:
// a scan taken in one fits the other exactly as well.
struct TwinRooms {
  mapping::OccupancyGrid grid;
  LikelihoodField field{LikelihoodFieldConfig{}};
  /// first_cabinet = false: the first room's map lacks its cabinet (a worn patch of the map).
  explicit TwinRooms(bool first_cabinet = true) : grid(Info()) {
    const GridInfo& info = grid.info();
    for (int i = 0; i < info.NumCells(); ++i) {
      const Vec2 p = info.CellCenter(info.CellOfIndex(i));
      for (double x0 : {0.0, 10.0}) {
        const double x = p.x() - x0, y = p.y();
        if (x < -0.1 || x > 4.1 || y < -0.1 || y > 4.1) continue;
        const bool wall = x < 0.1 || x > 3.9 || y < 0.1 || y > 3.9;
        const bool cabinet =
            (x0 > 0.0 || first_cabinet) && x > 0.5 && x < 1.0 && y > 2.5 && y < 3.5;
        grid.SetLogOdds(info.CellOfIndex(i), wall || cabinet ? 3.0f : -2.0f);
      }
    }
    field.Update(grid, nullptr);
  }
  static GridInfo Info() {
    GridInfo info;
    info.width = 160;
    info.height = 60;
    info.resolution_m = 0.1;
    info.origin = Vec2(-1.0, -1.0);
    return info;
  }
  // Endpoints (relative to `from`) of 60 rays marched to the first obstacle cell.
  BeamEndpoints Scan(const Vec2& from) const {
    BeamEndpoints beams;
    for (int k = 0; k < 60; ++k) {
      const double a = 2.0 * M_PI * k / 60.0;
      const Vec2 dir(std::cos(a), std::sin(a));
      for (double r = 0.0; r < 5.0; r += 0.01) {
        const Cell c = grid.info().WorldToCell(from + r * dir);
        if (grid.info().Contains(c) && grid.log_odds()[grid.info().Index(c)] >= 2.0f) {
          beams.x.push_back(r * dir.x());
          beams.y.push_back(r * dir.y());
          break;
        }
      }
    }
    return beams;
  }
};

Candidate Best(const RecoveryConfig& config, const TwinRooms& rooms, const Vec2& truth,
               const Vec2& current, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  double current_ll = 0.0;
  const std::vector<Candidate> c =
      ProposePoses(config, rooms.field, rooms.Scan(truth), {}, BeaconSet{}, Mat2::Identity(),
                   9.21, current, &current_ll, rng);
  EXPECT_FALSE(c.empty());
  EXPECT_GT(c.front().log_likelihood, current_ll);  // the drifted estimate fits worse
  return c.empty() ? Candidate{current, current_ll} : c.front();
}

TEST(ProposePosesTest, ADriftedEstimateIsPulledBackNearbyNotIntoTheTwinRoom) {
  TwinRooms rooms;
  ASSERT_TRUE(rooms.field.Active());
  const Vec2 truth(2.6, 1.9), current(2.0, 2.3);  // 0.7 m of drift
  RecoveryConfig prefer_near;
  RecoveryConfig no_preference;
  no_preference.near_candidates = 0;
  no_preference.far_gain = 0.0;
  int twin_without = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Candidate near = Best(prefer_near, rooms, truth, current, seed);
    EXPECT_LT((near.position - truth).norm(), 0.3) << "seed " << seed;
    const Candidate any = Best(no_preference, rooms, truth, current, seed);
    if ((any.position - (truth + Vec2(10.0, 0.0))).norm() < 0.5) ++twin_without;
  }
  // Without the preference the twin room wins about as often as the right one.
  EXPECT_GE(twin_without, 3);
}

TEST(ProposePosesTest, AFarCandidateIsKeptWhenNothingNearbyFits) {
  TwinRooms rooms;
  const Vec2 truth(2.6, 1.9), current(12.2, 2.4);  // lost into the twin room, 1 m off there
  RecoveryConfig config;
  config.near_radius_m = 0.5;  // the twin room's match (12.6, 1.9) is outside the near disc
  int far = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Candidate best = Best(config, rooms, truth, current, seed);
    if ((best.position - current).norm() > 0.5) ++far;
  }
  EXPECT_EQ(far, 10);
}

TEST(ProposePosesTest, ABeaconTheEstimateExplainsKeepsTheFilterOutOfTheTwinRoom) {
  // The first room's map lacks the cabinet the scan sees: the beams on it fit badly there and
  // well in the twin room, which then beats every near pose by more than far_gain. A beacon in
  // the first room, seen and explained at the estimate, rules the twin room out.
  const TwinRooms worn(false), truth_map;
  const Vec2 truth(2.6, 1.9), current(2.7, 1.9);
  const BeamEndpoints scan = truth_map.Scan(truth);
  BeaconEstimate beacon;
  // Mapped 0.3 m off (as a drifting filter maps), so the pose it proposes fits the scan badly.
  beacon.position = Vec2(3.5, 3.5);
  beacon.covariance = 0.1 * Mat2::Identity();
  const std::vector<Vec2> sees = {beacon.position - Vec2(0.3, 0.0) - truth};
  const Mat2 camera = 0.01 * Mat2::Identity();
  // A miss costs at most 0.5 * kGate = 0.5, less than the twin room's LiDAR gain over far_gain.
  const double kGate = 1.0;
  int twin_unanchored = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    for (bool anchored : {true, false}) {
      std::mt19937_64 rng(seed);
      double current_ll = 0.0;
      const std::vector<Candidate> out =
          ProposePoses(RecoveryConfig(), worn.field, scan, anchored ? sees : std::vector<Vec2>{},
                       BeaconSet{beacon}, camera, kGate, current, &current_ll, rng);
      ASSERT_FALSE(out.empty());
      if (anchored) {
        EXPECT_LT((out.front().position - truth).norm(), 0.5) << "seed " << seed;
      } else if ((out.front().position - (truth + Vec2(10.0, 0.0))).norm() < 0.5) {
        ++twin_unanchored;
      }
    }
  }
  EXPECT_GE(twin_unanchored, 5);  // without the observation the twin room wins
}

// A confirmed beacon in the first of the twin rooms, at (3.5, 3.5).
BeaconEstimate RoomBeacon(bool confirmed = true) {
  BeaconEstimate b;
  b.position = Vec2(3.5, 3.5);
  b.covariance = 0.01 * Mat2::Identity();
  b.confirmed = confirmed;
  return b;
}

TEST(UnseenBeaconsTest, ABeaconInClearViewThatNoObservationMatchesIsUnseen) {
  const TwinRooms rooms;
  const RecoveryConfig config;
  const Vec2 at(1.5, 1.5);
  const BeaconSet beacons = {RoomBeacon()};
  const std::vector<Vec2> other = {Vec2(-1.0, 0.0)};  // some other beacon, 1 m to the left
  EXPECT_EQ(UnseenBeacons(config, rooms.field, beacons, other, at), 1);
  // Seen: an observation within expected_beacon_radius_m of it (0.5 m off here).
  EXPECT_EQ(UnseenBeacons(config, rooms.field, beacons, {Vec2(1.5, 2.5)}, at), 0);
  EXPECT_EQ(UnseenBeacons(config, rooms.field, beacons, {other[0], Vec2(2.0, 2.0)}, at), 0);
  // No observation at all: the camera may be blind, nothing is judged.
  EXPECT_EQ(UnseenBeacons(config, rooms.field, beacons, {}, at), 0);
  // Tentative beacons, beacons out of range and the rule switched off count nothing.
  EXPECT_EQ(UnseenBeacons(config, rooms.field, {RoomBeacon(false)}, other, at), 0);
  RecoveryConfig near = config;
  near.expected_beacon_range_m = 2.5;  // the beacon is 2.83 m away
  EXPECT_EQ(UnseenBeacons(near, rooms.field, beacons, other, at), 0);
  RecoveryConfig no_misses = config, no_range = config;
  no_misses.expected_beacon_misses = 0;
  no_range.expected_beacon_range_m = 0.0;
  EXPECT_EQ(UnseenBeacons(no_misses, rooms.field, beacons, other, at), 0);
  EXPECT_EQ(UnseenBeacons(no_range, rooms.field, beacons, other, at), 0);
  // A beacon just behind a wall, within expected_beacon_radius_m of it, is not in view: the line
  // of sight is traced all the way (a building run's estimate, 0.03 m off, raised an alarm for a
  // beacon 0.5 m behind a wall when the trace stopped 1 m short of the beacon).
  BeaconSet behind = beacons;
  behind[0].position = Vec2(4.5, 2.0);
  EXPECT_EQ(UnseenBeacons(config, rooms.field, behind, other, Vec2(3.0, 2.0)), 0);
  // From the twin room the beacon lies behind two walls and unknown ground: not in view.
  RecoveryConfig far = config;
  far.expected_beacon_range_m = 20.0;
  EXPECT_EQ(UnseenBeacons(far, rooms.field, beacons, other, Vec2(11.5, 1.5)), 0);
  // Nor from the unknown ground between the rooms.
  EXPECT_EQ(UnseenBeacons(far, rooms.field, beacons, other, Vec2(6.0, 2.0)), 0);
}

// Kidnapped from the first of the twin rooms into the second: the scan fits both, and the near
// candidates (around the estimate, in the first room) win. The camera sees a beacon the filter
// has not mapped, and neither of the two it mapped in the first room, which a pose there would
// see: with the rule the twin room wins; without it the first room does, at every seed. (Each
// unseen beacon costs one capped miss, as the unexplained observation does everywhere: one
// unseen beacon, 4.6, is less than far_gain.)
TEST(ProposePosesTest, ABeaconThatShouldBeSeenButIsNotMovesTheFilterToTheTwinRoom) {
  const TwinRooms rooms;
  const Vec2 truth(12.6, 1.9), current(2.6, 1.9);
  const BeamEndpoints scan = rooms.Scan(truth);
  const std::vector<Vec2> sees = {Vec2(13.5, 0.5) - truth};
  BeaconSet mapped = {RoomBeacon(), RoomBeacon()};
  mapped[1].position = Vec2(0.5, 0.5);
  for (bool rule : {true, false}) {
    RecoveryConfig config;
    if (!rule) config.expected_beacon_misses = 0;
    int twin = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      std::mt19937_64 rng(seed);
      double current_ll = 0.0;
      const std::vector<Candidate> out =
          ProposePoses(config, rooms.field, scan, sees, mapped, 0.01 * Mat2::Identity(), 9.21,
                       current, &current_ll, rng);
      ASSERT_FALSE(out.empty());
      if ((out.front().position - truth).norm() < 0.5) {
        ++twin;
        EXPECT_GT(out.front().log_likelihood, current_ll + config.min_gain) << "seed " << seed;
      }
    }
    // The twin room's candidates are random cells near the truth, not on it: where none fell
    // close enough, its fit falls short of far_gain (3 of the 10 seeds here).
    if (rule) {
      EXPECT_GE(twin, 7);
    } else {
      EXPECT_EQ(twin, 0);
    }
  }
}

// A 20 x 14 m room with furniture and four beacons.
world::World Room() {
  world::World w = BoxWorld(20.0, 14.0);
  w.start = Vec2(3.0, 3.0);
  w.obstacles.push_back(Rect(6.0, 5.0, 7.0, 9.0));
  w.obstacles.push_back(Rect(12.0, 1.0, 14.0, 2.2));
  w.obstacles.push_back(Rect(13.0, 6.5, 13.5, 9.5));
  w.beacons = {Vec2(1.0, 1.0), Vec2(19.0, 1.0), Vec2(10.0, 13.0), Vec2(4.0, 11.0)};
  return w;
}

// Drives a loop (3,3) -> (17,3) -> (17,11) -> (3,11) -> (3,3) at 1 m/s. At step `kidnap_step`
// the odometry is told of a jump `jump` that did not happen (to the filter, the same as a
// kidnap by -jump). Returns the error after each step and the state log.
struct RunLog {
  std::vector<double> error;
  std::vector<TrackingState> state;
  SlamStats stats;
};

RunLog Drive(Sensors sensors, int steps, int kidnap_step, const Vec2& jump, std::uint64_t seed,
             const RecoveryConfig& recovery = RecoveryConfig(),
             BeaconMapperType mapper = BeaconMapperType::kKalman) {
  sim::SimulatorConfig sc;
  sc.seed = seed;
  sim::Simulator simulator(Room(), sc);
  SlamConfig config;
  config.recovery = recovery;
  config.sensors = sensors;
  config.pf.seed = seed;
  config.mapper.seed = seed;
  config.mapper.type = mapper;
  Slam slam(config, simulator.true_position());
  const std::vector<Vec2> corners = {Vec2(17, 3), Vec2(17, 11), Vec2(3, 11), Vec2(3, 3)};
  int target = 0;
  std::vector<float> ranges;
  std::vector<Vec2> observations;
  Vec2 last_odom = simulator.odom_position();
  RunLog log;
  for (int k = 0; k < steps; ++k) {
    const Vec2 to = corners[target] - simulator.true_position();
    if (to.norm() < 0.3) target = (target + 1) % corners.size();
    const Vec2 u = to.norm() > 1.0 ? Vec2(to.normalized()) : to;
    simulator.Step(u);
    Vec2 odom = simulator.odom_position();
    Vec2 displacement = odom - last_odom;
    last_odom = odom;
    if (k == kidnap_step) displacement += jump;
    simulator.Scan(&ranges);
    simulator.ObserveBeacons(&observations);
    const mapping::ScanView scan = LidarView(ranges, simulator.lidar());
    EXPECT_EQ(slam.Step(displacement, observations, simulator.camera_covariance(), &scan),
              StepStatus::kOk);
    log.error.push_back((slam.Mean() - simulator.true_position()).norm());
    log.state.push_back(slam.tracking_state());
  }
  log.stats = slam.stats();
  return log;
}

// The particle filter with its Kalman mapper, and FastSLAM (whose particles carry their own
// landmarks) share the LiDAR, the alarm and the injection.
const BeaconMapperType kRecoveringMappers[] = {BeaconMapperType::kKalman,
                                               BeaconMapperType::kFastSlam};

TEST(SlamRecoveryTest, NormalTrackingNeverInjects) {
  for (BeaconMapperType mapper : kRecoveringMappers) {
    for (std::uint64_t seed : {1u, 2u}) {
      SCOPED_TRACE(ToString(mapper));
      const RunLog log =
          Drive(Sensors::kBoth, 1200, -1, Vec2::Zero(), seed, RecoveryConfig(), mapper);
      EXPECT_GT(log.stats.lidar_steps, 1000);
      EXPECT_EQ(log.stats.recovering_steps, 0) << "seed " << seed;
      EXPECT_EQ(log.stats.injected_particles, 0) << "seed " << seed;
      double max_error = 0.0;
      for (double e : log.error) max_error = std::max(max_error, e);
      EXPECT_LT(max_error, 0.3) << "seed " << seed;
    }
  }
}

TEST(SlamRecoveryTest, AKidnapIsDetectedAndRecoveredFrom) {
  for (BeaconMapperType mapper : kRecoveringMappers) {
    for (std::uint64_t seed : {1u, 2u}) {
      SCOPED_TRACE(ToString(mapper));
      const int kidnap = 700;  // on the way back along y = 11, the room mapped
      const RunLog log =
          Drive(Sensors::kBoth, 1100, kidnap, Vec2(3.0, -4.0), seed, RecoveryConfig(), mapper);
      EXPECT_GT(log.error[kidnap], 2.0);
      int first_alarm = -1, recovered = -1;
      for (int k = kidnap; k < static_cast<int>(log.error.size()); ++k) {
        if (first_alarm < 0 && log.state[k] == TrackingState::kRecovering) first_alarm = k;
        if (recovered < 0 && log.error[k] < 0.2) recovered = k;
      }
      ASSERT_GE(first_alarm, 0) << "seed " << seed;
      EXPECT_LE(first_alarm - kidnap, 30) << "seed " << seed;
      ASSERT_GE(recovered, 0) << "seed " << seed;
      EXPECT_LE(recovered - kidnap, 150) << "seed " << seed;  // 15 s
      EXPECT_GT(log.stats.injected_particles, 0);
      double after = 0.0;
      for (int k = recovered + 50; k < static_cast<int>(log.error.size()); ++k) {
        after = std::max(after, log.error[k]);
      }
      EXPECT_LT(after, 0.3) << "seed " << seed;
    }
  }
}

// Steps from the first recovering step after `from` until the error is under 1 m (-1: never).
int StepsToRecover(const RunLog& log, int from) {
  int alarm = -1;
  for (int k = from; k < static_cast<int>(log.error.size()); ++k) {
    if (alarm < 0 && log.state[k] == TrackingState::kRecovering) alarm = k;
    if (alarm >= 0 && log.error[k] < 1.0) return k - alarm;
  }
  return -1;
}

TEST(SlamRecoveryTest, AFarJumpWaitsUntilTheFarPlaceHasKeptWinning) {
  // The kidnap moves the robot 5 m, beyond near_radius_m: particles go there only once the far
  // place has beaten every near one for far_confirm_steps; at once without the rule.
  for (std::uint64_t seed : {1u, 2u}) {
    const int kidnap = 700;
    RecoveryConfig at_once;
    at_once.far_confirm_steps = 0;
    const int confirmed = StepsToRecover(Drive(Sensors::kBoth, 900, kidnap, Vec2(3.0, -4.0), seed), kidnap);
    const int immediate =
        StepsToRecover(Drive(Sensors::kBoth, 900, kidnap, Vec2(3.0, -4.0), seed, at_once), kidnap);
    ASSERT_GE(immediate, 0) << "seed " << seed;
    ASSERT_GE(confirmed, 0) << "seed " << seed;
    EXPECT_GE(confirmed, RecoveryConfig().far_confirm_steps) << "seed " << seed;
    EXPECT_LT(immediate, confirmed) << "seed " << seed;
  }
}

TEST(SlamRecoveryTest, BeaconsOnlyModeIgnoresTheScan) {
  const RunLog log = Drive(Sensors::kBeacons, 200, -1, Vec2::Zero(), 1);
  EXPECT_EQ(log.stats.lidar_steps, 0);
  EXPECT_EQ(log.stats.recovering_steps, 0);
}

// Ranges of the simulated LiDAR's scan from the centre of a 4 x 4 m box, each scaled by `scale`.
std::vector<float> BoxScan(const sim::LidarConfig& lidar, double scale) {
  const int beams = static_cast<int>(std::lround(2.0 * M_PI / lidar.angle_increment_rad));
  std::vector<float> r(beams);
  for (int i = 0; i < beams; ++i) {
    const double a = lidar.angle_min_rad + i * lidar.angle_increment_rad;
    r[i] = static_cast<float>(scale * std::min(2.0 / std::max(std::abs(std::cos(a)), 1e-9),
                                               2.0 / std::max(std::abs(std::sin(a)), 1e-9)));
  }
  return r;
}

// A LiDAR-only Slam at the origin that never moves, fed whole scans with the simulated LiDAR's
// geometry (the stationary room tests below).
struct StationarySlam {
  explicit StationarySlam(int max_unjudged_steps = RecoveryConfig().max_unjudged_steps,
                          double see_through_margin_m = RecoveryConfig().see_through_margin_m,
                          Sensors sensors = Sensors::kLidar,
                          int expected_beacon_misses = RecoveryConfig().expected_beacon_misses)
      : slam(Config(max_unjudged_steps, see_through_margin_m, sensors, expected_beacon_misses),
             Vec2::Zero()) {}
  static SlamConfig Config(int max_unjudged_steps, double see_through_margin_m, Sensors sensors,
                           int expected_beacon_misses) {
    SlamConfig config;
    config.sensors = sensors;
    config.recovery.warmup_steps = 20;
    config.recovery.max_unjudged_steps = max_unjudged_steps;
    config.recovery.see_through_margin_m = see_through_margin_m;
    config.recovery.expected_beacon_misses = expected_beacon_misses;
    return config;
  }
  void Step(const std::vector<float>& ranges, const std::vector<Vec2>& observations = {}) {
    const mapping::ScanView scan = LidarView(ranges, lidar);
    ASSERT_EQ(slam.Step(Vec2::Zero(), observations, 0.01 * Mat2::Identity(), &scan),
              StepStatus::kOk);
  }
  Slam slam;
  const sim::LidarConfig lidar;
};

// The wiring in Slam: a stationary filter that mapped a 4 x 4 m room is fed the scan of a room
// 0.7 times as large. Its own map must not take in the misfit scans (their endpoints lie on
// cells the rays have crossed only a few times at 0.05 m, so two hits would make them walls):
// the obstacle cells stay as they were until the alarm, and the alarm comes.
TEST(SlamRecoveryTest, AScanThatFitsAsBadlyAsAnAlarmIsNotMapped) {
  StationarySlam s;
  const Slam& slam = s.slam;
  const std::vector<float> room = BoxScan(s.lidar, 1.0), wrong = BoxScan(s.lidar, 0.7);
  for (int k = 0; k < 200; ++k) s.Step(room);
  ASSERT_EQ(slam.tracking_state(), TrackingState::kTracking);
  const int walls = slam.likelihood_field().obstacle_cells();
  int steps = 0;
  for (; steps < 50 && slam.tracking_state() == TrackingState::kTracking; ++steps) {
    s.Step(wrong);
    if (slam.tracking_state() == TrackingState::kTracking) {
      EXPECT_EQ(slam.likelihood_field().obstacle_cells(), walls) << "step " << steps;
    }
  }
  EXPECT_NE(slam.tracking_state(), TrackingState::kTracking);
  EXPECT_LE(steps, 15);
}

// The wiring in Slam: a filter alarmed by poorly fitting scans, whose next scans all end on
// unmapped cells (new ground), is back to tracking after max_unjudged_steps; with the rule off
// it stays alarmed however long the new ground lasts. (The new ground here lies beyond the
// mapped walls, so the see-through rule, tested below, is off.)
TEST(SlamRecoveryTest, AnAlarmEndsOnNewGroundWhereNothingCanBeJudged) {
  for (int limit : {0, 10}) {
    StationarySlam s(limit, 0.0);
    const Slam& slam = s.slam;
    const sim::LidarConfig& lidar = s.lidar;
    auto step = [&s](const std::vector<float>& ranges) { s.Step(ranges); };
    const std::vector<float> room = BoxScan(lidar, 1.0), wrong = BoxScan(lidar, 0.8);
    for (int k = 0; k < 200; ++k) step(room);  // the room is mapped and fits
    ASSERT_TRUE(slam.likelihood_field().Active());
    ASSERT_EQ(slam.tracking_state(), TrackingState::kTracking);
    for (int k = 0; k < 50 && slam.tracking_state() == TrackingState::kTracking; ++k) step(wrong);
    ASSERT_NE(slam.tracking_state(), TrackingState::kTracking) << "limit " << limit;
    // New ground: every return ends 4.5 m out, beyond the mapped walls.
    const std::vector<float> far(room.size(), 4.5f);
    for (int j = 0; j < 30; ++j) step(far);
    if (limit == 0) {
      EXPECT_NE(slam.tracking_state(), TrackingState::kTracking);
    } else {
      EXPECT_EQ(slam.tracking_state(), TrackingState::kTracking);
    }
  }
}

// The wiring in Slam: a filter that mapped a 4 x 4 m room is fed scans whose returns all end
// 4.5 m out, on unmapped cells beyond the room's walls. The likelihood field cannot judge such
// endpoints; but every ray passes through a mapped wall to get there, so with the see-through
// rule each beam is a miss and the alarm comes. With the rule off the steps are unjudged and the
// filter keeps tracking (a kidnapped filter whose beams ran out of its map through the boundary
// wall tracked 7 m off for good).
TEST(SlamRecoveryTest, BeamsThatWouldSeeThroughAMappedWallRaiseTheAlarm) {
  for (double margin : {0.0, 0.3}) {
    StationarySlam s(RecoveryConfig().max_unjudged_steps, margin);
    const Slam& slam = s.slam;
    const std::vector<float> room = BoxScan(s.lidar, 1.0);
    for (int k = 0; k < 200; ++k) s.Step(room);
    ASSERT_TRUE(slam.likelihood_field().Active());
    ASSERT_EQ(slam.tracking_state(), TrackingState::kTracking);
    EXPECT_EQ(slam.stats().see_through_beams, 0) << "the room's own scans end at its walls";
    const std::vector<float> through(room.size(), 4.5f);
    int steps = 0;
    for (; steps < 40 && slam.tracking_state() == TrackingState::kTracking; ++steps) {
      s.Step(through);
    }
    if (margin == 0.0) {
      EXPECT_EQ(slam.tracking_state(), TrackingState::kTracking);
      EXPECT_EQ(slam.stats().see_through_beams, 0);
    } else {
      EXPECT_NE(slam.tracking_state(), TrackingState::kTracking);
      EXPECT_LE(steps, 10);
      EXPECT_GT(slam.stats().see_through_beams, 0);
    }
  }
}

// A beam that ends just behind the wall it hit (noise, the wall's thickness) is no see-through:
// scans 0.2 m longer than the room's (the margin is 0.3 m) raise no alarm of that kind.
TEST(SlamRecoveryTest, AnEndpointWithinTheMarginBehindAWallIsNoSeeThrough) {
  StationarySlam s;
  const Slam& slam = s.slam;
  const std::vector<float> room = BoxScan(s.lidar, 1.0);
  for (int k = 0; k < 200; ++k) s.Step(room);
  ASSERT_TRUE(slam.likelihood_field().Active());
  std::vector<float> behind = room;
  for (float& r : behind) r += 0.2f;
  for (int k = 0; k < 20; ++k) s.Step(behind);
  EXPECT_EQ(slam.stats().see_through_beams, 0);
}

// The wiring in Slam: a stationary filter in a 4 x 4 m room has mapped and confirmed two beacons.
// When the camera then sees only a third one, the two, in clear view, are unseen at every step
// and the alarm comes, although every scan still fits; with the rule off the filter keeps
// tracking. A camera that sees nothing raises no such alarm. (One unseen beacon, 5 misses
// against 60 beams that fit this box exactly, leaves the filter tracking.)
TEST(SlamRecoveryTest, BeaconsInClearViewThatAreNotSeenRaiseTheAlarm) {
  const std::vector<Vec2> mapped = {Vec2(1.5, 1.5), Vec2(-1.5, 1.5)};
  const Vec2 other(0.0, -1.5);
  for (int misses : {0, RecoveryConfig().expected_beacon_misses}) {
    for (bool blind : {false, true}) {
      StationarySlam s(RecoveryConfig().max_unjudged_steps, RecoveryConfig().see_through_margin_m,
                       Sensors::kBoth, misses);
      const Slam& slam = s.slam;
      const std::vector<float> room = BoxScan(s.lidar, 1.0);
      for (int k = 0; k < 200; ++k) s.Step(room, mapped);
      ASSERT_EQ(slam.tracking_state(), TrackingState::kTracking);
      ASSERT_EQ(slam.Beacons().size(), 2u);
      ASSERT_TRUE(slam.Beacons()[0].confirmed && slam.Beacons()[1].confirmed);
      EXPECT_EQ(slam.stats().unseen_beacons, 0) << "the beacons were seen at every step";
      int steps = 0;
      for (; steps < 40 && slam.tracking_state() == TrackingState::kTracking; ++steps) {
        s.Step(room, blind ? std::vector<Vec2>{} : std::vector<Vec2>{other});
      }
      const std::string what = "misses " + std::to_string(misses) + (blind ? ", blind" : "");
      if (misses == 0 || blind) {
        EXPECT_EQ(slam.tracking_state(), TrackingState::kTracking) << what;
        EXPECT_EQ(slam.stats().unseen_beacons, 0) << what;
      } else {
        EXPECT_NE(slam.tracking_state(), TrackingState::kTracking) << what;
        EXPECT_LE(steps, 15) << what;
        EXPECT_GE(slam.stats().unseen_beacons, 2 * steps - 2) << what;
      }
    }
  }
}

TEST(SensorsTest, NamesRoundTripAndUnknownNamesAreRefused) {
  for (Sensors s : {Sensors::kBeacons, Sensors::kLidar, Sensors::kBoth}) {
    EXPECT_EQ(ParseSensors(ToString(s)), s);
  }
  EXPECT_FALSE(ParseSensors("camera").has_value());
}

}  // namespace
}  // namespace entropy_explorer::localization
