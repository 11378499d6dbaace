#include "entropy_explorer/core/slam2d/slam_2d.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/slam2d/se2.h"

namespace entropy_explorer::slam2d {

/// A submap: a log-odds grid in its own frame (its origin is a pose in the graph), scored
/// through the likelihood field while active; once finished only the score grid (cropped to the
/// cells near obstacles) and its branch-and-bound pyramid remain.
struct Slam2d::Submap {
  int graph_index = 0;
  std::unique_ptr<mapping::OccupancyGrid> grid;
  std::unique_ptr<localization::LikelihoodField> field;
  std::vector<int> touched;
  ScoreGrid score;
  std::vector<float> last_table;
  bool score_stale = true;  ///< scans were inserted since `score` was brought up to date
  std::unique_ptr<BranchAndBoundMatcher> matcher;
  int insertions = 0;
  int last_node = -1;
  int last_closure_node = std::numeric_limits<int>::min() / 2;
  Vec2 position_sum = Vec2::Zero();  ///< of its nodes, submap frame
  Vec2 centre() const { return insertions ? Vec2(position_sum / insertions) : Vec2::Zero(); }
  bool finished() const { return matcher != nullptr; }
};

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

void CheckPositive(ValidationErrors* e, const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0)) e->push_back(std::string(name) + " must be > 0, got " + std::to_string(v));
}
void CheckNonNegative(ValidationErrors* e, const char* name, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) e->push_back(std::string(name) + " must be >= 0, got " + std::to_string(v));
}
void CheckWindow(ValidationErrors* e, const char* name, const SearchWindow& w) {
  CheckNonNegative(e, (std::string(name) + ".linear_m").c_str(), w.linear_m);
  CheckNonNegative(e, (std::string(name) + ".angular_rad").c_str(), w.angular_rad);
  CheckNonNegative(e, (std::string(name) + ".angular_step_rad").c_str(), w.angular_step_rad);
  CheckNonNegative(e, (std::string(name) + ".translation_penalty").c_str(), w.translation_penalty);
  CheckNonNegative(e, (std::string(name) + ".rotation_penalty").c_str(), w.rotation_penalty);
}

/// The score grid cropped to the cells scoring above `floor` (plus one cell); cells cut away
/// score `outside`, which must be at most `floor`.
ScoreGrid Crop(const ScoreGrid& g, float floor) {
  int x0 = g.info.width, y0 = g.info.height, x1 = -1, y1 = -1;
  for (int y = 0; y < g.info.height; ++y) {
    for (int x = 0; x < g.info.width; ++x) {
      if (g.score[static_cast<std::size_t>(y) * g.info.width + x] > floor) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
  }
  ScoreGrid out;
  out.outside = g.outside;
  if (x1 < 0) {  // nothing scores: one cell
    x0 = x1 = y0 = y1 = 0;
  }
  x0 = std::max(0, x0 - 1), y0 = std::max(0, y0 - 1);
  x1 = std::min(g.info.width - 1, x1 + 1), y1 = std::min(g.info.height - 1, y1 + 1);
  out.info = g.info;
  out.info.width = x1 - x0 + 1;
  out.info.height = y1 - y0 + 1;
  out.info.origin = g.info.origin + Vec2(x0, y0) * g.info.resolution_m;
  out.score.resize(static_cast<std::size_t>(out.info.width) * out.info.height);
  for (int y = y0; y <= y1; ++y) {
    std::copy_n(g.score.begin() + static_cast<std::ptrdiff_t>(y) * g.info.width + x0,
                out.info.width,
                out.score.begin() + static_cast<std::ptrdiff_t>(y - y0) * out.info.width);
  }
  return out;
}

}  // namespace

ValidationErrors Slam2dConfig::Validate() const {
  ValidationErrors e;
  CheckPositive(&e, "resolution_m", resolution_m);
  CheckPositive(&e, "max_range_m", max_range_m);
  if (std::isfinite(resolution_m) && resolution_m > 0.0 && std::isfinite(max_range_m) &&
      max_range_m > 0.0) {
    // The grid StartSubmap allocates; OccupancyGrid's constructor throws when it is too large.
    const double r = max_range_m + resolution_m;
    const GridInfo submap =
        mapping::OccupancyGrid::GridForBounds(Vec2(-r, -r), Vec2(r, r), 0.0, resolution_m);
    if (submap.width == 0) {
      e.push_back("resolution_m and max_range_m: a submap of 2 x " + std::to_string(r) +
                  " m square at " + std::to_string(resolution_m) + " m has more than " +
                  std::to_string(mapping::OccupancyGrid::kMaxCells) +
                  " cells (use a coarser resolution_m or a smaller max_range_m)");
    }
  }
  CheckNonNegative(&e, "node_distance_m", node_distance_m);
  CheckNonNegative(&e, "node_angle_rad", node_angle_rad);
  CheckPositive(&e, "node_interval_s", node_interval_s);
  if (nodes_per_submap < 1) e.push_back("nodes_per_submap must be >= 1, got " + std::to_string(nodes_per_submap));
  for (const std::string& m : field.Validate()) e.push_back("field: " + m);
  for (const std::string& m : grid.Validate()) e.push_back("grid: " + m);
  CheckWindow(&e, "local_window", local_window);
  for (const std::string& m : refine.Validate()) e.push_back("refine: " + m);
  CheckNonNegative(&e, "local_min_score", local_min_score);
  if (loop_skip_nodes < 0) e.push_back("loop_skip_nodes must be >= 0, got " + std::to_string(loop_skip_nodes));
  if (loop_every_nodes < 0) e.push_back("loop_every_nodes must be >= 0 (0 = no loop closure), got " + std::to_string(loop_every_nodes));
  CheckNonNegative(&e, "loop_search_distance_m", loop_search_distance_m);
  CheckWindow(&e, "loop_window", loop_window);
  if (!(loop_min_score > 0.0 && loop_min_score <= 1.0)) e.push_back("loop_min_score must be in (0, 1], got " + std::to_string(loop_min_score));
  if (branch_and_bound_depth < 1 || branch_and_bound_depth > 12) e.push_back("branch_and_bound_depth must be in [1, 12], got " + std::to_string(branch_and_bound_depth));
  CheckPositive(&e, "local_sigma_m", local_sigma_m);
  CheckPositive(&e, "local_sigma_rad", local_sigma_rad);
  CheckPositive(&e, "loop_sigma_m", loop_sigma_m);
  CheckPositive(&e, "loop_sigma_rad", loop_sigma_rad);
  CheckPositive(&e, "odometry_sigma_m", odometry_sigma_m);
  CheckPositive(&e, "odometry_sigma_rad", odometry_sigma_rad);
  CheckPositive(&e, "huber_scale", huber_scale);
  if (optimize_every_nodes < 1) e.push_back("optimize_every_nodes must be >= 1, got " + std::to_string(optimize_every_nodes));
  if (optimize_iterations < 1) e.push_back("optimize_iterations must be >= 1, got " + std::to_string(optimize_iterations));
  if (final_iterations < 1) e.push_back("final_iterations must be >= 1, got " + std::to_string(final_iterations));
  return e;
}

Slam2d::Slam2d(const Slam2dConfig& config) : config_(config) {
  ThrowIfErrors(config.Validate(), "invalid Slam2dConfig:");
  config_.field.z_max_m = config_.max_range_m;
}

Slam2d::~Slam2d() = default;

void Slam2d::SkipNoReturns(double range_max_m, std::vector<float>* ranges) {
  for (float& r : *ranges) {
    if (!(r < range_max_m) && !std::isnan(r)) r = std::numeric_limits<float>::quiet_NaN();
  }
}

PointCloud2 Slam2d::ScanPoints(const BaseScan& scan, double max_range_m) {
  PointCloud2 points;
  points.reserve(scan.ranges.size());
  const double limit = std::min(scan.range_max_m, max_range_m);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min_m || r >= limit) continue;
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    points.push_back(scan.laser_origin + r * Vec2(std::cos(a), std::sin(a)));
  }
  return points;
}

void Slam2d::StartSubmap(const Pose2& origin) {
  auto submap = std::make_unique<Submap>();
  submap->graph_index = graph_.AddSubmap(origin);
  const double r = config_.max_range_m + config_.resolution_m;
  submap->grid = std::make_unique<mapping::OccupancyGrid>(
      mapping::OccupancyGrid::GridForBounds(Vec2(-r, -r), Vec2(r, r), 0.0, config_.resolution_m),
      config_.grid);
  submap->field = std::make_unique<localization::LikelihoodField>(config_.field);
  active_.push_back(static_cast<int>(submaps_.size()));
  submaps_.push_back(std::move(submap));
}

Slam2dStats Slam2d::stats() const {
  Slam2dStats out = stats_;
  out.scans = scans_.size();
  out.nodes = nodes_.size();
  out.submaps = submaps_.size();
  return out;
}

void Slam2d::Insert(Submap* submap, const BaseScan& scan, const std::vector<float>& ranges,
                    const Pose2& global) {
  const Pose2 local = Between(graph_.submap(submap->graph_index), global);
  mapping::ScanView view;
  view.origin = Transform(local, scan.laser_origin);
  view.angle_min_rad = local.yaw + scan.angle_min_rad;
  view.angle_increment_rad = scan.angle_increment_rad;
  view.ranges = ranges.data();
  view.count = static_cast<int>(ranges.size());
  view.range_min_m = scan.range_min_m;
  view.range_max_m = std::min(scan.range_max_m, config_.max_range_m);
  const Vec2 reach = Vec2::Constant(view.range_max_m + config_.resolution_m);
  if (!submap->grid->GrowToContain(view.origin - reach, view.origin + reach, 2.0)) {
    ++stats_.insertions_refused;  // the parts inside the grid are still integrated
  }
  submap->grid->IntegrateScan(view, &submap->touched);
  submap->field->Update(*submap->grid, &submap->touched);
  submap->score_stale = true;
  ++submap->insertions;
  submap->position_sum += local.position();
  const int node = static_cast<int>(nodes_.size()) - 1;
  submap->last_node = std::max(submap->last_node, node);
}

void Slam2d::FinishSubmap(Submap* submap) {
  UpdateScoreGrid(*submap->field, &submap->last_table, &submap->score);
  // Cells scoring no more than outside carry no more than the area beyond the crop does.
  submap->score = Crop(submap->score, std::max(submap->score.outside, 0.01f));
  submap->matcher = std::make_unique<BranchAndBoundMatcher>(
      submap->score, config_.branch_and_bound_depth, config_.loop_window.linear_m);
  submap->grid.reset();
  submap->field.reset();
  submap->last_table = {};
  submap->touched = {};
  std::size_t bytes = 0;
  for (const auto& s : submaps_) {
    if (s->matcher) bytes += s->matcher->MemoryUsage() + s->score.score.size() * sizeof(float);
  }
  stats_.peak_matcher_bytes = std::max(stats_.peak_matcher_bytes, bytes);
}

void Slam2d::SearchLoopClosures(int node) {
  const Node& n = nodes_[node];
  const Pose2 global = graph_.node(node);
  // Submaps whose nodes are this recent are tied to this node by local matching already.
  const int recent = node - 3 * config_.nodes_per_submap;
  for (const auto& submap : submaps_) {
    if (!submap->finished() || submap->last_node >= recent) continue;
    if (node - submap->last_closure_node < config_.loop_skip_nodes) continue;
    const Pose2& origin = graph_.submap(submap->graph_index);
    if ((Transform(origin, submap->centre()) - global.position()).norm() >
        config_.loop_search_distance_m) {
      continue;
    }
    ++stats_.loop_searches;
    const Pose2 guess = Between(origin, global);
    const std::optional<MatchResult> found =
        submap->matcher->Match(n.points, guess, config_.loop_window, config_.loop_min_score);
    if (!found) continue;
    ++stats_.loop_candidates;
    const MatchResult refined =
        RefineMatch(submap->score, n.points, found->pose, found->pose, config_.refine);
    if (refined.score < config_.loop_min_score) continue;
    graph_.AddConstraint({PoseGraph::Kind::kLoopClosure, submap->graph_index, node, refined.pose,
                          config_.loop_sigma_m, config_.loop_sigma_rad});
    ++stats_.loop_closures;
    submap->last_closure_node = node;
  }
}

Pose2 Slam2d::LocalMatch(const PointCloud2& points, const Pose2& predicted) {
  Submap* target = submaps_[active_.front()].get();
  const Pose2& origin = graph_.submap(target->graph_index);
  const Pose2 guess = Between(origin, predicted);
  if (!target->field->Active() || points.empty()) return predicted;
  if (target->score_stale) {
    UpdateScoreGrid(*target->field, &target->last_table, &target->score);
    target->score_stale = false;
  }
  const MatchResult coarse = CorrelativeMatch(target->score, points, guess, config_.local_window);
  // Pulled towards the prediction's position and the search's heading (as Cartographer).
  const MatchResult fine = RefineMatch(target->score, points, coarse.pose,
                                       Pose2{guess.x, guess.y, coarse.pose.yaw}, config_.refine);
  if (fine.score < config_.local_min_score) {
    ++stats_.local_matches_rejected;
    return predicted;
  }
  return Compose(origin, fine.pose);
}

void Slam2d::InsertNode(const BaseScan& scan, const Pose2& global) {
  const int node = static_cast<int>(nodes_.size()) - 1;
  std::vector<float> ranges = scan.ranges;
  if (!config_.no_return_clears) SkipNoReturns(scan.range_max_m, &ranges);
  for (int index : active_) {
    Submap* s = submaps_[index].get();
    Insert(s, scan, ranges, global);
    graph_.AddConstraint({PoseGraph::Kind::kSubmapToNode, s->graph_index, node,
                          Between(graph_.submap(s->graph_index), global), config_.local_sigma_m,
                          config_.local_sigma_rad});
  }
}

bool Slam2d::AddScan(const BaseScan& scan) {
  const std::size_t scan_index = scans_.size();
  if (nodes_.empty()) {
    scans_.push_back(ScanRef{scan.stamp_s, 0, Pose2{}});
    StartSubmap(scan.odom);
    graph_.AddNode(scan.odom);
    nodes_.push_back(Node{scan_index, scan.odom, ScanPoints(scan, config_.max_range_m)});
    InsertNode(scan, scan.odom);
    return true;
  }
  const int last = static_cast<int>(nodes_.size()) - 1;
  const Pose2 from_last = Between(nodes_[last].odom, scan.odom);
  const double since_s = scan.stamp_s - scans_[nodes_[last].scan_index].stamp_s;
  const bool moved = !(from_last.position().norm() < config_.node_distance_m &&
                       std::abs(from_last.yaw) < config_.node_angle_rad &&
                       since_s < config_.node_interval_s);
  const Pose2 predicted = Compose(graph_.node(last), from_last);
  PointCloud2 points = ScanPoints(scan, config_.max_range_m);
  const auto t0 = Clock::now();
  const Pose2 global =
      (moved || config_.match_every_scan) ? LocalMatch(points, predicted) : predicted;
  stats_.local_matching_s += Seconds(t0);
  if (!moved) {
    // Not a node: the scan's pose is its match (or odometry), kept relative to the last node.
    scans_.push_back(ScanRef{scan.stamp_s, last, Between(graph_.node(last), global)});
    return false;
  }

  const int node = graph_.AddNode(global);
  nodes_.push_back(Node{scan_index, scan.odom, std::move(points)});
  scans_.push_back(ScanRef{scan.stamp_s, node, Pose2{}});
  InsertNode(scan, global);
  graph_.AddConstraint({PoseGraph::Kind::kOdometry, last, node, from_last,
                        config_.odometry_sigma_m, config_.odometry_sigma_rad});

  // Submap rotation: the newest has nodes_per_submap insertions -> the oldest (2x) finishes.
  Submap* newest = submaps_[active_.back()].get();
  if (newest->insertions >= config_.nodes_per_submap) {
    if (active_.size() == 2) {
      FinishSubmap(submaps_[active_.front()].get());
      active_.erase(active_.begin());
    }
    StartSubmap(global);
  }

  const std::size_t closures_before = stats_.loop_closures;
  if (config_.loop_every_nodes > 0 && node % config_.loop_every_nodes == 0) {
    const auto t1 = Clock::now();
    SearchLoopClosures(node);
    stats_.loop_search_s += Seconds(t1);
  }
  if (stats_.loop_closures > closures_before) pending_closures_ = true;
  if (pending_closures_ && node % config_.optimize_every_nodes == 0) {
    const auto t2 = Clock::now();
    graph_.Optimize(config_.optimize_iterations, config_.huber_scale);
    stats_.optimization_s += Seconds(t2);
    ++stats_.optimizations;
    pending_closures_ = false;
  }
  return true;
}

void Slam2d::Finish() {
  const auto t = Clock::now();
  graph_.Optimize(config_.final_iterations, config_.huber_scale);
  stats_.optimization_s += Seconds(t);
  ++stats_.optimizations;
  pending_closures_ = false;
}

std::vector<StampedPose2> Slam2d::Trajectory() const {
  std::vector<StampedPose2> out;
  out.reserve(scans_.size());
  for (const ScanRef& s : scans_) {
    out.push_back(StampedPose2{s.stamp_s, Compose(graph_.node(s.node), s.from_node)});
  }
  return out;
}

Pose2 Slam2d::NodePose(int i) const { return graph_.node(i); }
std::size_t Slam2d::NodeScanIndex(int i) const { return nodes_[i].scan_index; }
int Slam2d::num_nodes() const { return static_cast<int>(nodes_.size()); }

}  // namespace entropy_explorer::slam2d
