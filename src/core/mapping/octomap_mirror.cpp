#include "entropy_explorer/core/mapping/octomap_mirror.h"

#include <cmath>
#include <sstream>

namespace entropy_explorer::mapping {
namespace {

constexpr int kKeyCentre = 32768;  // octomap's tree_max_val for the 16-level tree

double ProbabilityOf(double l) { return 1.0 - 1.0 / (1.0 + std::exp(l)); }

/// A probability whose float log-odds (as OcTree stores its clamp thresholds) lies at or
/// beyond `l` on the side away from zero, so clamping to it never changes a value within `l`.
double ClampProbability(float l) {
  double p = ProbabilityOf(l);
  const double toward = l < 0.0f ? 0.0 : 1.0;
  for (int i = 0; i < 64; ++i) {
    const float back = octomap::logodds(p);
    if (l < 0.0f ? back <= l : back >= l) break;
    p = std::nextafter(p, toward);
  }
  return p;
}

}  // namespace

OctomapMirror::OctomapMirror(const OccupancyGrid& grid)
    : tree_(grid.info().resolution_m),
      l_min_(static_cast<float>(grid.config().l_min)),
      l_max_(static_cast<float>(grid.config().l_max)),
      info_(grid.info()) {
  tree_.setClampingThresMin(ClampProbability(l_min_));
  tree_.setClampingThresMax(ClampProbability(l_max_));
  tree_.setOccupancyThres(0.5);
}

std::optional<octomap::OcTreeKey> OctomapMirror::KeyOf(const GridInfo& info, const Cell& cell) {
  const long kx = std::lround(info.origin.x() / info.resolution_m) + cell.x() + kKeyCentre;
  const long ky = std::lround(info.origin.y() / info.resolution_m) + cell.y() + kKeyCentre;
  if (kx < 0 || ky < 0 || kx >= 2 * kKeyCentre || ky >= 2 * kKeyCentre) return std::nullopt;
  return octomap::OcTreeKey(static_cast<octomap::key_type>(kx), static_cast<octomap::key_type>(ky),
                            static_cast<octomap::key_type>(kKeyCentre));
}

bool OctomapMirror::Compatible(const OccupancyGrid& grid) const {
  return grid.info().resolution_m == tree_.getResolution() &&
         static_cast<float>(grid.config().l_min) == l_min_ &&
         static_cast<float>(grid.config().l_max) == l_max_;
}

bool OctomapMirror::WriteCell(const OccupancyGrid& grid, int index) {
  const float value = grid.log_odds()[index];
  octomap::OcTreeNode*& leaf = leaf_of_cell_[index];
  if (value != 0.0f && leaf != nullptr) {
    // The value lies within the clamp limits, so this is what setNodeValue would store.
    leaf->setLogOdds(value);
    inner_stale_ = true;
    return true;
  }
  const GridInfo& info = grid.info();
  const std::optional<octomap::OcTreeKey> key = KeyOf(info, info.CellOfIndex(index));
  if (!key) return true;
  if (value != 0.0f) {
    // Nothing is ever pruned, so the returned node is the leaf, valid until it is deleted.
    leaf = tree_.setNodeValue(*key, value);
    return true;
  }
  leaf = nullptr;
  if (tree_.search(*key) == nullptr) return true;
  // OcTree::deleteNode is only safe while the leaf has a sibling: removing a parent's last
  // child makes it delete that parent with its (empty) child array still allocated, which
  // trips an assertion in liboctomap 1.9. Without a sibling the caller rebuilds the tree.
  const octomap::OcTreeNode* parent = tree_.search(*key, tree_.getTreeDepth() - 1);
  int children = 0;
  for (unsigned int i = 0; i < 8; ++i) children += tree_.nodeChildExists(parent, i) ? 1 : 0;
  if (children < 2) return false;
  tree_.deleteNode(*key);
  return true;
}

void OctomapMirror::Follow(const GridInfo& info) {
  if (info == info_ && leaf_of_cell_.size() == static_cast<size_t>(info.NumCells())) return;
  info_ = info;
  leaf_of_cell_.assign(static_cast<size_t>(info.NumCells()), nullptr);
}

bool OctomapMirror::Update(const OccupancyGrid& grid, const std::vector<int>& touched_cells) {
  if (!Compatible(grid)) return false;
  Follow(grid.info());
  const int n = info_.NumCells();
  bool rebuild = false;
  for (int index : touched_cells) {
    if (index >= 0 && index < n && !WriteCell(grid, index)) rebuild = true;
  }
  if (rebuild) {
    ++num_rebuilds_;
    return UpdateAll(grid);
  }
  return true;
}

bool OctomapMirror::UpdateAll(const OccupancyGrid& grid) {
  if (!Compatible(grid)) return false;
  tree_.clear();
  inner_stale_ = false;
  info_ = grid.info();
  leaf_of_cell_.assign(static_cast<size_t>(info_.NumCells()), nullptr);
  const int n = info_.NumCells();
  for (int index = 0; index < n; ++index) {
    if (grid.log_odds()[index] != 0.0f) WriteCell(grid, index);  // never a delete
  }
  return true;
}

bool OctomapMirror::AgreesWith(const OccupancyGrid& grid, std::string* first_mismatch) const {
  const GridInfo& info = grid.info();
  const auto fail = [first_mismatch](const std::string& what) {
    if (first_mismatch != nullptr) *first_mismatch = what;
    return false;
  };
  if (!Compatible(grid)) return fail("grid resolution or clamp limits differ from the mirror's");
  size_t mirrored = 0;
  for (int index = 0; index < info.NumCells(); ++index) {
    const Cell cell = info.CellOfIndex(index);
    const std::optional<octomap::OcTreeKey> key = KeyOf(info, cell);
    if (!key) continue;
    const float value = grid.log_odds()[index];
    const octomap::OcTreeNode* node = tree_.search(*key);
    std::ostringstream where;
    where << "cell (" << cell.x() << ", " << cell.y() << "): grid L = " << value;
    if (value == 0.0f) {
      if (node != nullptr) {
        where << " (unknown), tree has a node with L = " << node->getLogOdds();
        return fail(where.str());
      }
      continue;
    }
    ++mirrored;
    if (node == nullptr) {
      where << ", tree has no node";
      return fail(where.str());
    }
    if (node->getLogOdds() != value) {
      where << ", tree L = " << node->getLogOdds();
      return fail(where.str());
    }
  }
  if (tree_.getNumLeafNodes() != mirrored) {
    std::ostringstream what;
    what << "tree has " << tree_.getNumLeafNodes() << " leaves, grid has " << mirrored
         << " observed cells";
    return fail(what.str());
  }
  return true;
}

std::vector<Vec2> OctomapMirror::OccupiedCellCentres(double occupied_thresh) const {
  std::vector<Vec2> centres;
  const double threshold = std::log(occupied_thresh / (1.0 - occupied_thresh));
  const long k0x = std::lround(info_.origin.x() / info_.resolution_m) + kKeyCentre;
  const long k0y = std::lround(info_.origin.y() / info_.resolution_m) + kKeyCentre;
  for (auto it = tree_.begin_leafs(), end = tree_.end_leafs(); it != end; ++it) {
    if (it->getLogOdds() <= threshold) continue;
    const octomap::OcTreeKey key = it.getKey();
    centres.push_back(info_.CellCenter(Cell(static_cast<int>(key[0] - k0x),
                                            static_cast<int>(key[1] - k0y))));
  }
  return centres;
}

const octomap::OcTree& OctomapMirror::tree() const {
  if (inner_stale_) {
    tree_.updateInnerOccupancy();
    inner_stale_ = false;
  }
  return tree_;
}

bool OctomapMirror::WriteBinary(const std::string& path) const {
  return tree().writeBinaryConst(path);
}

bool OctomapMirror::WriteFull(const std::string& path) const { return tree().write(path); }

size_t OctomapMirror::MemoryUsage() const {
  return tree_.memoryUsage() + leaf_of_cell_.capacity() * sizeof(octomap::OcTreeNode*);
}

}  // namespace entropy_explorer::mapping
