// The scan matcher on a synthetic room: correlative search plus refinement recovers a known
// pose, branch and bound equals an exhaustive search on the same quantised scores, the window
// penalty resolves a corridor's aperture problem, incremental score grids equal fresh ones.
#include "entropy_explorer/core/slam2d/scan_matcher.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "entropy_explorer/core/slam2d/se2.h"
#include "entropy_explorer/core/slam2d/slam_2d.h"
#include "test_world.h"

namespace entropy_explorer::slam2d {
namespace {

using testing::kDeg;
using testing::kResolution;

class RoomMatch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    walls_ = new sim::SegmentIndex(testing::RoomWalls());
    grid_ = new mapping::OccupancyGrid(testing::MapFrom(
        *walls_, testing::RoomMappingPoses(), testing::ScanGeometry{}, Vec2(-5, -4), Vec2(5, 4.5)));
    score_ = new ScoreGrid(testing::ScoreOf(*grid_));
  }
  static void TearDownTestSuite() {
    delete score_;
    delete grid_;
    delete walls_;
  }
  static PointCloud2 ScanAt(const Pose2& pose, int beams = 360) {
    testing::ScanGeometry g;
    g.beams = beams;
    return testing::CastPoints(*walls_, pose, g);
  }

  static sim::SegmentIndex* walls_;
  static mapping::OccupancyGrid* grid_;
  static ScoreGrid* score_;
};

sim::SegmentIndex* RoomMatch::walls_ = nullptr;
mapping::OccupancyGrid* RoomMatch::grid_ = nullptr;
ScoreGrid* RoomMatch::score_ = nullptr;

TEST_F(RoomMatch, ScoreGridPeaksOnTheWalls) {
  // Known answers of the field: 1 on a wall cell, the unknown value far from any return, and
  // the mean score of a noise-free scan at its true pose close to 1.
  const GridInfo& info = score_->info;
  const Cell on_wall = info.WorldToCell(Vec2(testing::OnCentre(0.0), testing::OnCentre(-4.0)));
  EXPECT_FLOAT_EQ(score_->At(on_wall.x(), on_wall.y()), 1.0f);
  EXPECT_LT(score_->outside, 0.01f);
  EXPECT_EQ(score_->At(-1, 0), score_->outside);
  const Pose2 truth{0.7, 0.4, 0.3};
  EXPECT_GT(MeanScore(*score_, ScanAt(truth), truth), 0.95);
  EXPECT_LT(MeanScore(*score_, ScanAt(truth), Pose2{truth.x + 0.1, truth.y + 0.1, truth.yaw}), 0.3);
}

// The requirement: from a guess 0.12 m, -0.08 m, 3 deg off, the correlative search and
// the refinement recover the true pose within 1 cm and 0.2 deg. The refinement here is the
// scan's own fit (no prior): the prior is a regulariser towards another pose, see below.
TEST_F(RoomMatch, CorrelativeThenRefineRecoversTheTruePose) {
  const Slam2dConfig defaults;
  RefineConfig fit_only = defaults.refine;
  fit_only.translation_weight = 0.0;
  fit_only.rotation_weight = 0.0;
  std::mt19937_64 rng(7);
  for (const Pose2& truth : {Pose2{0.7, 0.4, 0.3}, Pose2{-2.2, -1.9, 3.12}, Pose2{3.1, 1.2, 1.4}}) {
    // 1 cm range noise, as a good laser.
    const PointCloud2 points =
        testing::CastPoints(*walls_, truth, testing::ScanGeometry{}, 0.01, &rng);
    // 3 deg is about six heading steps of the window; 3.25 deg falls between two.
    for (const double yaw_offset : {3.0 * kDeg, -3.25 * kDeg}) {
      SCOPED_TRACE(::testing::Message() << "truth " << truth.x << " " << truth.y << " " << truth.yaw
                                        << ", yaw offset " << yaw_offset);
      const Pose2 guess{truth.x + 0.12, truth.y - 0.08, NormalizeAngle(truth.yaw + yaw_offset)};
      const MatchResult coarse = CorrelativeMatch(*score_, points, guess, defaults.local_window);
      // Cell-aligned (offsets from the guess are whole cells): the noise and the window's
      // penalty may pick a neighbour of the lattice pose nearest the truth, so within a cell
      // per axis and a heading step.
      EXPECT_LE(std::abs(coarse.pose.x - truth.x), kResolution + 1e-9);
      EXPECT_LE(std::abs(coarse.pose.y - truth.y), kResolution + 1e-9);
      EXPECT_LE(std::abs(NormalizeAngle(coarse.pose.yaw - truth.yaw)),
                defaults.local_window.angular_step_rad + 1e-9);
      const MatchResult fine = RefineMatch(*score_, points, coarse.pose, coarse.pose, fit_only);
      EXPECT_LT((fine.pose.position() - truth.position()).norm(), 0.01);
      EXPECT_LT(std::abs(NormalizeAngle(fine.pose.yaw - truth.yaw)), 0.2 * kDeg);
      EXPECT_GE(fine.score, coarse.score);
      EXPECT_NEAR(fine.score, MeanScore(*score_, points, fine.pose), 1e-12);
    }
  }
}

// The same requirement through Slam2d's local matching as configured: refinement from the
// correlative pose, pulled towards the odometry's position and the correlative heading with
// Slam2dConfig::refine's weights. Near its optimum the scan's cost mean (1 - s)^2 is quartic in
// the offset (s = exp(-d^2 / 2 sigma^2), sigma 0.05 m), so a strong prior dominates within
// centimetres: with Cartographer's weights 10 / 40 this failed (0.11-0.13 m left of a 0.144 m
// guess error, 0.4 deg); the defaults 1 / 8 pass.
TEST_F(RoomMatch, SlamLocalMatchRecoversTheTruePose) {
  const Slam2dConfig defaults;
  std::mt19937_64 rng(7);
  for (const Pose2& truth : {Pose2{0.7, 0.4, 0.3}, Pose2{-2.2, -1.9, 3.12}, Pose2{3.1, 1.2, 1.4}}) {
    const PointCloud2 points =
        testing::CastPoints(*walls_, truth, testing::ScanGeometry{}, 0.01, &rng);
    const Pose2 guess{truth.x + 0.12, truth.y - 0.08, NormalizeAngle(truth.yaw + 3 * kDeg)};
    const MatchResult coarse = CorrelativeMatch(*score_, points, guess, defaults.local_window);
    const MatchResult fine = RefineMatch(*score_, points, coarse.pose,
                                         Pose2{guess.x, guess.y, coarse.pose.yaw}, defaults.refine);
    EXPECT_LT((fine.pose.position() - truth.position()).norm(), 0.01);
    EXPECT_LT(std::abs(NormalizeAngle(fine.pose.yaw - truth.yaw)), 0.2 * kDeg);
  }
}

TEST_F(RoomMatch, RefinePriorPullsTowardsThePrior) {
  // With a dominant prior the result is the prior (the pull has the right sign, also across
  // +-pi); with none it is the scan's fit; in between it lies between the two.
  const Pose2 truth{-2.2, -1.9, 3.13};
  const PointCloud2 points = ScanAt(truth);
  const Pose2 prior{truth.x + 0.03, truth.y - 0.02, NormalizeAngle(truth.yaw + 0.02)};
  ASSERT_LT(prior.yaw, 0.0);  // wrapped past pi
  RefineConfig stiff;
  stiff.translation_weight = 1e4;
  stiff.rotation_weight = 1e4;
  const MatchResult held = RefineMatch(*score_, points, truth, prior, stiff);
  EXPECT_NEAR(held.pose.x, prior.x, 1e-4);
  EXPECT_NEAR(held.pose.y, prior.y, 1e-4);
  EXPECT_NEAR(NormalizeAngle(held.pose.yaw - prior.yaw), 0.0, 1e-4);
  RefineConfig none;
  none.translation_weight = none.rotation_weight = 0.0;
  const MatchResult fit = RefineMatch(*score_, points, prior, prior, none);
  EXPECT_LT((fit.pose.position() - truth.position()).norm(), 0.01);
  const MatchResult mid = RefineMatch(*score_, points, prior, prior, RefineConfig{});
  const double to_prior = (mid.pose.position() - prior.position()).norm();
  const double to_fit = (mid.pose.position() - fit.pose.position()).norm();
  EXPECT_LT(to_prior, (prior.position() - fit.pose.position()).norm());
  EXPECT_LT(to_fit, (prior.position() - fit.pose.position()).norm());
}

// ---- Branch and bound against an exhaustive reference ---------------------------------------

/// Best pose of the exhaustive search B&B promises to equal: every heading and cell offset of
/// the window, each point scoring its cell's score quantised to 1/255 (0 outside the grid),
/// summed as integers. All poses reaching the best sum are kept (ties).
struct Exhaustive {
  int best_sum = -1;
  std::vector<Pose2> best_poses;
};

Exhaustive ExhaustiveSearch(const ScoreGrid& grid, const PointCloud2& points, const Pose2& guess,
                            const SearchWindow& window, double max_linear_m) {
  const GridInfo& info = grid.info;
  const double step = AngularStep(info, points, window);
  const int k_max = static_cast<int>(std::ceil(window.angular_rad / step - 1e-9));
  const int l_max = static_cast<int>(
      std::ceil(std::min(window.linear_m, max_linear_m) / info.resolution_m - 1e-9));
  const auto quantised = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= info.width || y >= info.height) return 0;
    const double v = grid.score[static_cast<std::size_t>(y) * info.width + x];
    return static_cast<int>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
  };
  Exhaustive out;
  for (int k = -k_max; k <= k_max; ++k) {
    const double yaw = guess.yaw + k * step;
    const double c = std::cos(yaw), s = std::sin(yaw);
    std::vector<Cell> cells;
    for (const Vec2& p : points) {
      // The cell of the rotated point as the matcher computes it (multiplying by 1 / res).
      const double px = guess.x + c * p.x() - s * p.y(), py = guess.y + s * p.x() + c * p.y();
      cells.emplace_back(
          static_cast<int>(std::floor((px - info.origin.x()) * (1.0 / info.resolution_m))),
          static_cast<int>(std::floor((py - info.origin.y()) * (1.0 / info.resolution_m))));
    }
    for (int dy = -l_max; dy <= l_max; ++dy) {
      for (int dx = -l_max; dx <= l_max; ++dx) {
        int sum = 0;
        for (const Cell& cell : cells) sum += quantised(cell.x() + dx, cell.y() + dy);
        if (sum < out.best_sum) continue;
        if (sum > out.best_sum) out.best_poses.clear();
        out.best_sum = sum;
        out.best_poses.push_back(Pose2{guess.x + dx * info.resolution_m,
                                       guess.y + dy * info.resolution_m, NormalizeAngle(yaw)});
      }
    }
  }
  return out;
}

bool SamePose(const Pose2& a, const Pose2& b) {
  return std::abs(a.x - b.x) < 1e-12 && std::abs(a.y - b.y) < 1e-12 &&
         std::abs(NormalizeAngle(a.yaw - b.yaw)) < 1e-12;
}

TEST_F(RoomMatch, BranchAndBoundEqualsTheExhaustiveSearch) {
  constexpr double kMaxLinear = 0.5;
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int unique_maxima = 0;
  for (int depth : {1, 3, 6}) {
    const BranchAndBoundMatcher matcher(*score_, depth, kMaxLinear);
    for (int trial = 0; trial < 6; ++trial) {
      // A true pose in the free middle of the room, a guess up to 0.3 m and 0.1 rad off, a
      // window of 0.2-0.7 m (cut to kMaxLinear) and 0.05-0.2 rad; some windows need no step.
      const Pose2 truth{-1.0 + 2.0 * unit(rng), -2.5 + 2.0 * unit(rng), M_PI * (2 * unit(rng) - 1)};
      const Pose2 guess{truth.x + 0.3 * (2 * unit(rng) - 1), truth.y + 0.3 * (2 * unit(rng) - 1),
                        truth.yaw + 0.1 * (2 * unit(rng) - 1)};
      SearchWindow window;
      window.linear_m = 0.2 + 0.5 * unit(rng);
      window.angular_rad = 0.05 + 0.15 * unit(rng);
      window.angular_step_rad = trial % 2 ? 0.0 : 0.01;
      const PointCloud2 points = ScanAt(truth, 90 + 30 * trial);
      SCOPED_TRACE(::testing::Message() << "depth " << depth << " trial " << trial);

      const Exhaustive reference = ExhaustiveSearch(*score_, points, guess, window, kMaxLinear);
      const auto found = matcher.Match(points, guess, window, 0.0);
      ASSERT_TRUE(found.has_value());
      const double n = static_cast<double>(points.size());
      EXPECT_DOUBLE_EQ(found->score, reference.best_sum / (255.0 * n));
      // B&B's pose is one of the best; the only one when the best is unique.
      EXPECT_TRUE(std::any_of(reference.best_poses.begin(), reference.best_poses.end(),
                              [&](const Pose2& p) { return SamePose(p, found->pose); }))
          << found->pose.x << " " << found->pose.y << " " << found->pose.yaw;
      unique_maxima += reference.best_poses.size() == 1;
      // Near the truth (the room is unambiguous) when the truth lies in the window.
      EXPECT_LT((found->pose.position() - truth.position()).norm(), 0.1);

      // min_score: exactly the best is still found, one quantum above it is not.
      const auto at_best = matcher.Match(points, guess, window, reference.best_sum / (255.0 * n));
      ASSERT_TRUE(at_best.has_value());
      EXPECT_DOUBLE_EQ(at_best->score, found->score);
      EXPECT_FALSE(
          matcher.Match(points, guess, window, (reference.best_sum + 1) / (255.0 * n)).has_value());
    }
  }
  EXPECT_GE(unique_maxima, 12) << "too few trials compare the pose itself";
}

TEST_F(RoomMatch, BranchAndBoundNearTheGridEdgeAndOutsideIt) {
  // A cropped score grid (the west 3 m of the room): many points fall outside it and must
  // score 0 in the matcher's padding, as in the reference; a guess far outside finds nothing.
  ScoreGrid crop;
  crop.info = score_->info;
  crop.info.width = static_cast<int>(3.0 / kResolution);
  crop.outside = score_->outside;
  for (int y = 0; y < crop.info.height; ++y) {
    for (int x = 0; x < crop.info.width; ++x) {
      crop.score.push_back(score_->At(x, y));
    }
  }
  const BranchAndBoundMatcher matcher(crop, 4, 0.4);
  const Pose2 truth{-3.6, -2.0, 0.4};
  const PointCloud2 points = ScanAt(truth, 180);
  const SearchWindow window{0.4, 0.1, 0.0};
  const Pose2 guess{truth.x + 0.15, truth.y - 0.1, truth.yaw + 0.05};
  const Exhaustive reference = ExhaustiveSearch(crop, points, guess, window, 0.4);
  const auto found = matcher.Match(points, guess, window, 0.0);
  ASSERT_TRUE(found.has_value());
  EXPECT_DOUBLE_EQ(found->score, reference.best_sum / (255.0 * points.size()));
  EXPECT_TRUE(std::any_of(reference.best_poses.begin(), reference.best_poses.end(),
                          [&](const Pose2& p) { return SamePose(p, found->pose); }));
  EXPECT_FALSE(matcher.Match(points, Pose2{40.0, 40.0, 0.0}, window, 0.01).has_value());
  EXPECT_FALSE(matcher.Match({}, guess, window, 0.0).has_value());
}

// ---- The window penalty in a corridor -------------------------------------------------------

TEST(CorridorMatch, WindowPenaltyPrefersTheGuessAlongTheCorridor) {
  // A corridor drawn into the grid: wall rows at y = -0.975 and 1.025 along 60 m, free between,
  // so that every position along x scores exactly alike (the aperture problem).
  const sim::SegmentIndex walls(testing::CorridorWalls());
  mapping::OccupancyGrid grid(
      mapping::OccupancyGrid::GridForBounds(Vec2(-30, -1.5), Vec2(30, 1.5), 0.5, kResolution));
  const GridInfo& info = grid.info();
  for (int x = 0; x < info.width; ++x) {
    for (int y = 0; y < info.height; ++y) {
      const double cy = info.CellCenter(Cell(x, y)).y();
      const bool wall =
          std::abs(cy - testing::OnCentre(-1)) < 1e-6 || std::abs(cy - testing::OnCentre(1)) < 1e-6;
      const bool inside = cy > testing::OnCentre(-1) && cy < testing::OnCentre(1);
      if (wall || inside) grid.SetLogOdds(Cell(x, y), wall ? 5.0f : -5.0f);
    }
  }
  const ScoreGrid score = testing::ScoreOf(grid);
  testing::ScanGeometry g;
  g.max_range_m = 8.0;  // the corridor's ends (30 m away) are never seen
  const Pose2 truth{0.0, 0.1, 0.05};
  const PointCloud2 points = testing::CastPoints(walls, truth, g);
  // The guess is 0.1 m ahead of the truth along the corridor, where nothing tells, and 0.05 m,
  // 2 deg off across it, where the walls do.
  const Pose2 guess{truth.x + 0.1, truth.y - 0.05, truth.yaw + 2 * kDeg};
  SearchWindow window{0.15, 0.1, 0.005};

  const MatchResult free = CorrelativeMatch(score, points, guess, window);
  // Without a penalty the ties along x go to the first one searched, the window's edge.
  EXPECT_NEAR(free.pose.x, guess.x - 0.15, 1e-9);
  EXPECT_NEAR(free.pose.y, truth.y, kResolution / 2 + 1e-9);

  window.translation_penalty = 5.0;
  window.rotation_penalty = 2.0;
  const MatchResult held = CorrelativeMatch(score, points, guess, window);
  EXPECT_NEAR(held.pose.x, guess.x, 1e-9);
  EXPECT_NEAR(held.pose.y, truth.y, kResolution / 2 + 1e-9);
  EXPECT_NEAR(NormalizeAngle(held.pose.yaw - truth.yaw), 0.0, 0.0025 + 1e-9);
  // The penalty only weighs the choice: the reported score is the plain mean there, the same
  // as at the tie the free search picked.
  EXPECT_NEAR(held.score, MeanScore(score, points, held.pose), 1e-12);
  EXPECT_NEAR(held.score, free.score, 1e-12);
}

// ---- Incremental score grids ----------------------------------------------------------------

TEST(ScoreGridUpdate, IncrementalEqualsAFreshComputation) {
  const sim::SegmentIndex walls(testing::RoomWalls());
  const testing::ScanGeometry g;
  const std::vector<Pose2> poses = testing::RoomMappingPoses();
  // A grid that holds every pose but not the east wall (x = 5.025); it grows for the last scan.
  mapping::OccupancyGrid grid(
      mapping::OccupancyGrid::GridForBounds(Vec2(-5, -4), Vec2(4, 4.5), 1.0, kResolution));
  localization::LikelihoodField field(Slam2dConfig::SlamFieldDefaults());
  ScoreGrid incremental;
  std::vector<float> last_table;
  std::vector<int> touched;
  const auto fresh = [&] {
    ScoreGrid s;
    std::vector<float> t;
    UpdateScoreGrid(field, &t, &s);
    return s;
  };
  const auto integrate = [&](const Pose2& p) {
    testing::IntegrateAt(walls, p, g, &grid, &touched);
    field.Update(grid, &touched);
  };
  integrate(poses[0]);
  integrate(poses[1]);
  UpdateScoreGrid(field, &last_table, &incremental);
  ScoreGrid before = incremental;
  for (int i = 2; i < 7; ++i) {
    integrate(poses[i]);
    UpdateScoreGrid(field, &last_table, &incremental);
    const ScoreGrid expected = fresh();
    ASSERT_EQ(incremental.info, expected.info) << "after scan " << i;
    EXPECT_EQ(incremental.score, expected.score) << "after scan " << i;
    EXPECT_EQ(incremental.outside, expected.outside);
  }
  EXPECT_EQ(incremental.info, before.info) << "no growth expected yet";
  EXPECT_NE(incremental.score, before.score) << "the later scans changed nothing";
  // Growth: the east half comes into view, the field's geometry changes, the grid follows.
  grid.GrowToContain(Vec2(-6, -5), Vec2(6, 5.5));
  integrate(Pose2{3.8, 1.5, -2.5});
  UpdateScoreGrid(field, &last_table, &incremental);
  const ScoreGrid expected = fresh();
  EXPECT_EQ(incremental.info, field.info());
  EXPECT_FALSE(incremental.info == before.info);
  EXPECT_EQ(incremental.score, expected.score);
  EXPECT_EQ(last_table, field.table());
}

// ---- Contracts ------------------------------------------------------------------------------

TEST(BranchAndBoundMatcherContract, RejectsBadDepthReachAndGrids) {
  ScoreGrid grid;
  grid.info.width = 4;
  grid.info.height = 3;
  grid.info.resolution_m = kResolution;
  grid.score.assign(12, 0.5f);
  EXPECT_NO_THROW(BranchAndBoundMatcher(grid, 1, 0.0));
  EXPECT_THROW(BranchAndBoundMatcher(grid, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(BranchAndBoundMatcher(grid, -2, 1.0), std::invalid_argument);
  EXPECT_THROW(BranchAndBoundMatcher(grid, 2, -0.1), std::invalid_argument);
  EXPECT_THROW(BranchAndBoundMatcher(grid, 2, std::nan("")), std::invalid_argument);
  ScoreGrid inconsistent = grid;
  inconsistent.score.pop_back();
  EXPECT_THROW(BranchAndBoundMatcher(inconsistent, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(BranchAndBoundMatcher(ScoreGrid{}, 2, 1.0), std::invalid_argument);
  try {
    BranchAndBoundMatcher(grid, 0, 1.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth"), std::string::npos) << e.what();
  }
}

TEST(RefineConfigValidate, NamesEachBadField) {
  EXPECT_TRUE(RefineConfig().Validate().empty());
  RefineConfig c;
  c.translation_weight = -1.0;
  c.rotation_weight = std::nan("");
  c.max_iterations = 0;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 3u);
  for (const char* field : {"translation_weight", "rotation_weight", "max_iterations"}) {
    EXPECT_TRUE(std::any_of(e.begin(), e.end(), [&](const std::string& m) {
      return m.find(field) != std::string::npos;
    })) << field;
  }
  c = RefineConfig();
  c.translation_weight = 0.0;  // no prior is allowed
  c.rotation_weight = 0.0;
  EXPECT_TRUE(c.Validate().empty());
}

TEST(ScanMatcherEdges, EmptyInputsKeepTheGuess) {
  ScoreGrid grid;
  const Pose2 guess{1.0, 2.0, 0.5};
  const MatchResult c = CorrelativeMatch(grid, {Vec2(1, 0)}, guess, SearchWindow{});
  EXPECT_EQ(c.pose.x, guess.x);
  EXPECT_EQ(c.score, 0.0);
  grid.info.width = grid.info.height = 2;
  grid.score.assign(4, 1.0f);
  const MatchResult r = RefineMatch(grid, {}, guess, guess, RefineConfig{});
  EXPECT_EQ(r.pose.y, guess.y);
  EXPECT_EQ(r.score, 0.0);
  EXPECT_EQ(MeanScore(grid, {}, guess), 0.0);
}

}  // namespace
}  // namespace entropy_explorer::slam2d
