#include "entropy_explorer/core/mapping/octomap_mirror.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/random.h"

namespace entropy_explorer::mapping {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Random scans from random poses in a rectangular room (0.5 m inside the grid edge) with a
// 1 m box in its middle; ranges are the exact distances to the walls, mixed with every other
// kind of range (NaN, -Inf, +Inf, too short). +Inf rays run to range_max through the walls and
// may leave the grid.
class RandomScans {
 public:
  RandomScans(const GridInfo& info, uint64_t seed)
      : room_min_(info.origin + Vec2(0.5, 0.5)),
        room_max_(info.origin + Vec2(info.width, info.height) * info.resolution_m -
                  Vec2(0.5, 0.5)),
        rng_(seed),
        ranges_(72) {
    const Vec2 centre = 0.5 * (room_min_ + room_max_);
    box_min_ = centre - Vec2(0.5, 0.5);
    box_max_ = centre + Vec2(0.5, 0.5);
  }

  ScanView Next() {
    ScanView v;
    do {
      v.origin = room_min_ + (room_max_ - room_min_)
                                 .cwiseProduct(Vec2(NormalSampler::Uniform(rng_),
                                                    NormalSampler::Uniform(rng_)));
    } while ((v.origin.array() > box_min_.array() - 0.1).all() &&
             (v.origin.array() < box_max_.array() + 0.1).all());
    v.angle_min_rad = -M_PI + NormalSampler::Uniform(rng_);
    v.angle_increment_rad = 2 * M_PI / 72;
    v.ranges = ranges_.data();
    v.count = static_cast<int>(ranges_.size());
    v.range_min_m = 0.1;
    v.range_max_m = 5.0;
    for (int i = 0; i < v.count; ++i) {
      const uint64_t kind = rng_() % 20;
      const double a = v.angle_min_rad + i * v.angle_increment_rad;
      const Vec2 d(std::cos(a), std::sin(a));
      ranges_[i] = kind == 0   ? kNaN
                   : kind == 1 ? -kInf
                   : kind == 2 ? kInf
                   : kind == 3 ? 0.01f
                               : static_cast<float>(Distance(v.origin, d));
    }
    return v;
  }

 private:
  // Exit distance from the room, or entry distance into the box when the ray meets it first.
  double Distance(const Vec2& o, const Vec2& d) const {
    double t = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2; ++k) {
      if (d[k] > 1e-12) t = std::min(t, (room_max_[k] - o[k]) / d[k]);
      if (d[k] < -1e-12) t = std::min(t, (room_min_[k] - o[k]) / d[k]);
    }
    double enter = 0.0;
    double leave = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2; ++k) {
      if (std::abs(d[k]) < 1e-12) {
        if (o[k] < box_min_[k] || o[k] > box_max_[k]) return t;
        continue;
      }
      double t0 = (box_min_[k] - o[k]) / d[k];
      double t1 = (box_max_[k] - o[k]) / d[k];
      if (t0 > t1) std::swap(t0, t1);
      enter = std::max(enter, t0);
      leave = std::min(leave, t1);
    }
    return enter <= leave && enter > 0.0 ? std::min(t, enter) : t;
  }

  Vec2 room_min_, room_max_, box_min_, box_max_;
  std::mt19937_64 rng_;
  std::vector<float> ranges_;
};

TEST(OctomapMirrorTest, AgreesWithTheGridAfterManyRandomScans) {
  for (double resolution : {0.1, 0.05}) {
    SCOPED_TRACE(resolution);
    const GridInfo info = OccupancyGrid::GridForBounds(Vec2(-2.0, 1.0), Vec2(6.0, 7.0), 1.0,
                                                       resolution);
    OccupancyGrid grid(info);
    OctomapMirror mirror(grid);
    RandomScans scans(info, DeriveSeed(11, "mirror"));
    std::vector<int> touched;
    std::string mismatch;
    for (int i = 0; i < 400; ++i) {
      grid.IntegrateScan(scans.Next(), &touched);
      ASSERT_TRUE(mirror.Update(grid, touched));
      if (i % 100 == 99) {
        ASSERT_TRUE(mirror.AgreesWith(grid, &mismatch)) << i << ": " << mismatch;
      }
    }
    // 400 scans drive many cells to both clamp limits: they must be stored unaltered.
    const auto [lo, hi] = std::minmax_element(grid.log_odds().begin(), grid.log_odds().end());
    EXPECT_EQ(*lo, -10.0f);
    EXPECT_EQ(*hi, 10.0f);
    EXPECT_TRUE(mirror.AgreesWith(grid, &mismatch)) << mismatch;
    size_t known = 0;
    for (float l : grid.log_odds()) known += l != 0.0f;
    EXPECT_EQ(mirror.NumNodes(), known);
    EXPECT_GT(mirror.MemoryUsage(), 0u);

    // Leaves are rewritten in place; tree() must bring every inner node (max of children) to
    // what a tree built by setNodeValue alone holds.
    octomap::OcTree reference(resolution);
    reference.setClampingThresMin(mirror.tree().getClampingThresMin());
    reference.setClampingThresMax(mirror.tree().getClampingThresMax());
    for (int i = 0; i < info.NumCells(); ++i) {
      if (grid.log_odds()[i] != 0.0f) {
        reference.setNodeValue(*OctomapMirror::KeyOf(info, info.CellOfIndex(i)),
                               grid.log_odds()[i]);
      }
    }
    const octomap::OcTree& tree = mirror.tree();
    ASSERT_EQ(tree.size(), reference.size());
    auto a = tree.begin_tree();
    auto b = reference.begin_tree();
    size_t nodes = 0;
    for (; a != tree.end_tree() && b != reference.end_tree(); ++a, ++b, ++nodes) {
      ASSERT_EQ(a.getKey(), b.getKey());
      ASSERT_EQ(a.getDepth(), b.getDepth());
      ASSERT_EQ(a->getLogOdds(), b->getLogOdds()) << "depth " << a.getDepth();
    }
    EXPECT_EQ(nodes, reference.size());
  }
}

TEST(OctomapMirrorTest, KeysMapCellsOneToOneAndTreeCoordinatesAreMapCoordinates) {
  const GridInfo info = OccupancyGrid::GridForBounds(Vec2(-3.0, 2.0), Vec2(1.0, 4.0), 0.5, 0.1);
  octomap::OcTree tree(0.1);
  for (int i = 0; i < info.NumCells(); i += 7) {
    const Cell c = info.CellOfIndex(i);
    const auto key = OctomapMirror::KeyOf(info, c);
    ASSERT_TRUE(key.has_value());
    const Vec2 centre = info.CellCenter(c);
    const octomap::OcTreeKey expected = tree.coordToKey(centre.x(), centre.y(), 0.05);
    ASSERT_EQ(*key, expected) << i;
    const octomap::point3d p = tree.keyToCoord(*key);
    EXPECT_NEAR(p.x(), centre.x(), 1e-5);
    EXPECT_NEAR(p.y(), centre.y(), 1e-5);
    EXPECT_NEAR(p.z(), 0.05, 1e-6);
  }
  // Beyond the 16-bit key range.
  EXPECT_FALSE(OctomapMirror::KeyOf(GridInfo{10, 10, 0.1, Vec2(4000.0, 0.0)}, Cell(0, 0)));
}

TEST(OctomapMirrorTest, DetectsDisagreementAndFollowsCellsResetToUnknown) {
  OccupancyGrid grid(GridInfo{50, 50, 0.1, Vec2(0.0, 0.0)});
  OctomapMirror mirror(grid);
  grid.SetLogOdds(Cell(3, 4), 1.5f);
  grid.SetLogOdds(Cell(5, 4), -2.0f);
  std::string mismatch;
  EXPECT_FALSE(mirror.AgreesWith(grid, &mismatch));
  EXPECT_NE(mismatch.find("cell (3, 4)"), std::string::npos) << mismatch;
  EXPECT_NE(mismatch.find("no node"), std::string::npos) << mismatch;

  std::vector<int> touched = {grid.info().Index(Cell(3, 4)), grid.info().Index(Cell(5, 4))};
  mirror.Update(grid, touched);
  EXPECT_TRUE(mirror.AgreesWith(grid, &mismatch)) << mismatch;

  grid.SetLogOdds(Cell(5, 4), -1.0f);
  EXPECT_FALSE(mirror.AgreesWith(grid, &mismatch));
  EXPECT_NE(mismatch.find("tree L = -2"), std::string::npos) << mismatch;

  // Back to unknown: the node must go. (5, 4) has no sibling under its OcTree parent (the
  // 2 x 2 block x 4..5, y 4..5): the mirror rebuilds.
  grid.SetLogOdds(Cell(5, 4), 0.0f);
  mirror.Update(grid, {grid.info().Index(Cell(5, 4))});
  EXPECT_TRUE(mirror.AgreesWith(grid, &mismatch)) << mismatch;
  EXPECT_EQ(mirror.NumNodes(), 1u);
  EXPECT_EQ(mirror.num_rebuilds(), 1u);

  // With a sibling (2, 4) next to (3, 4) the node is deleted in place.
  grid.SetLogOdds(Cell(2, 4), 0.5f);
  mirror.Update(grid, {grid.info().Index(Cell(2, 4))});
  grid.SetLogOdds(Cell(3, 4), 0.0f);
  mirror.Update(grid, {grid.info().Index(Cell(3, 4))});
  EXPECT_TRUE(mirror.AgreesWith(grid, &mismatch)) << mismatch;
  EXPECT_EQ(mirror.NumNodes(), 1u);
  EXPECT_EQ(mirror.num_rebuilds(), 1u);
  grid.SetLogOdds(Cell(2, 4), 0.0f);
  mirror.Update(grid, {grid.info().Index(Cell(2, 4))});
  EXPECT_TRUE(mirror.AgreesWith(grid, &mismatch)) << mismatch;
  EXPECT_EQ(mirror.NumNodes(), 0u);
}

TEST(OctomapMirrorTest, RefusesGridsOfAnotherResolutionOrClamp) {
  OccupancyGrid grid(GridInfo{20, 20, 0.1, Vec2::Zero()});
  OctomapMirror mirror(grid);
  OccupancyGrid finer(GridInfo{20, 20, 0.05, Vec2::Zero()});
  finer.SetLogOdds(Cell(1, 1), 1.0f);
  EXPECT_FALSE(mirror.Update(finer, {21}));
  EXPECT_EQ(mirror.NumNodes(), 0u);
  OccupancyGridConfig other;
  other.l_max = 3.5;
  OccupancyGrid clamped(GridInfo{20, 20, 0.1, Vec2::Zero()}, other);
  EXPECT_FALSE(mirror.UpdateAll(clamped));
  std::string mismatch;
  EXPECT_FALSE(mirror.AgreesWith(clamped, &mismatch));
  EXPECT_NE(mismatch.find("resolution"), std::string::npos);
}

TEST(OctomapMirrorTest, SurvivesGridGrowthAndUpdateAllRebuilds) {
  OccupancyGrid grid(GridInfo{40, 40, 0.1, Vec2(0.0, 0.0)});
  OctomapMirror mirror(grid);
  RandomScans scans(grid.info(), DeriveSeed(12, "grow"));
  std::vector<int> touched;
  for (int i = 0; i < 20; ++i) {
    grid.IntegrateScan(scans.Next(), &touched);
    mirror.Update(grid, touched);
  }
  ASSERT_TRUE(grid.GrowToContain(Vec2(-3.0, -2.0), Vec2(8.0, 9.0)));
  std::string mismatch;
  EXPECT_TRUE(mirror.AgreesWith(grid, &mismatch)) << mismatch;  // keys are absolute
  RandomScans more(grid.info(), DeriveSeed(12, "grown"));
  for (int i = 0; i < 20; ++i) {
    grid.IntegrateScan(more.Next(), &touched);
    mirror.Update(grid, touched);
  }
  EXPECT_TRUE(mirror.AgreesWith(grid, &mismatch)) << mismatch;

  OctomapMirror fresh(grid);
  EXPECT_FALSE(fresh.AgreesWith(grid, nullptr));
  ASSERT_TRUE(fresh.UpdateAll(grid));
  EXPECT_TRUE(fresh.AgreesWith(grid, &mismatch)) << mismatch;
}

TEST(OctomapMirrorTest, OccupiedCellCentresAreTheGridsOccupiedCells) {
  const GridInfo info = OccupancyGrid::GridForBounds(Vec2(0.0, 0.0), Vec2(6.0, 6.0), 1.0, 0.1);
  OccupancyGrid grid(info);
  OctomapMirror mirror(grid);
  RandomScans scans(info, DeriveSeed(13, "occupied"));
  std::vector<int> touched;
  for (int i = 0; i < 50; ++i) {
    grid.IntegrateScan(scans.Next(), &touched);
    mirror.Update(grid, touched);
  }
  for (double thresh : {0.5, 0.8}) {
    std::vector<Vec2> expected;
    for (int i = 0; i < info.NumCells(); ++i) {
      const Cell c = info.CellOfIndex(i);
      if (grid.Probability(c) > thresh) expected.push_back(info.CellCenter(c));
    }
    std::vector<Vec2> actual = mirror.OccupiedCellCentres(thresh);
    ASSERT_EQ(actual.size(), expected.size());
    ASSERT_FALSE(actual.empty());
    const auto less = [](const Vec2& a, const Vec2& b) {
      return a.y() < b.y() - 1e-9 || (std::abs(a.y() - b.y()) < 1e-9 && a.x() < b.x());
    };
    std::sort(actual.begin(), actual.end(), less);
    std::sort(expected.begin(), expected.end(), less);
    for (size_t i = 0; i < actual.size(); ++i) {
      ASSERT_NEAR((actual[i] - expected[i]).norm(), 0.0, 1e-9) << i;
    }
  }
}

TEST(OctomapMirrorTest, WritesBinaryTreeThatReadsBack) {
  OccupancyGrid grid(OccupancyGrid::GridForBounds(Vec2(0.0, 0.0), Vec2(5.0, 5.0)));
  OctomapMirror mirror(grid);
  RandomScans scans(grid.info(), DeriveSeed(14, "bt"));
  std::vector<int> touched;
  for (int i = 0; i < 30; ++i) {
    grid.IntegrateScan(scans.Next(), &touched);
    mirror.Update(grid, touched);
  }
  const std::string path = testing::TempDir() + "mirror_test.bt";
  ASSERT_TRUE(mirror.WriteBinary(path));
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(path));
  EXPECT_EQ(back.getResolution(), 0.1);
  // .bt keeps occupied/free per leaf; the writer must not have pruned or altered the mirror.
  std::string mismatch;
  EXPECT_TRUE(mirror.AgreesWith(grid, &mismatch)) << mismatch;
  size_t occupied = 0;
  size_t checked = 0;
  const int k0x = 32768 + static_cast<int>(std::lround(grid.info().origin.x() / 0.1));
  const int k0y = 32768 + static_cast<int>(std::lround(grid.info().origin.y() / 0.1));
  for (auto it = back.begin_leafs(); it != back.end_leafs(); ++it) {
    const Cell c(static_cast<int>(it.getKey()[0]) - k0x, static_cast<int>(it.getKey()[1]) - k0y);
    ASSERT_NE(grid.LogOdds(c), 0.0f);
    EXPECT_EQ(back.isNodeOccupied(*it), grid.LogOdds(c) > 0.0f);
    occupied += back.isNodeOccupied(*it);
    ++checked;
  }
  EXPECT_GT(occupied, 0u);
  EXPECT_GT(checked, 0u);
  const std::string full = testing::TempDir() + "mirror_test.ot";
  EXPECT_TRUE(mirror.WriteFull(full));
  EXPECT_FALSE(mirror.WriteBinary("/nonexistent_dir/x.bt"));
  std::remove(path.c_str());
  std::remove(full.c_str());
}

}  // namespace
}  // namespace entropy_explorer::mapping
