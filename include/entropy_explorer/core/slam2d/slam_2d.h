#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/localization/likelihood_field.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"
#include "entropy_explorer/core/slam2d/pose_graph.h"
#include "entropy_explorer/core/slam2d/scan_matcher.h"
#include "entropy_explorer/core/slam2d/trajectory.h"

namespace entropy_explorer::slam2d {

/// Parameters of the graph SLAM of real logs (units in the names).
struct Slam2dConfig {
  double resolution_m = 0.05;  ///< submap cell size
  double max_range_m = 20.0;   ///< returns at or beyond count as no return
  /// Motion filter: a scan becomes a node once the odometry moved this far from the last node.
  double node_distance_m = 0.2;
  double node_angle_rad = 0.1;
  double node_interval_s = 10.0;
  /// Nodes inserted into a submap before the next one starts; each submap holds twice this
  /// many (two submaps are active at a time, the older one is matched against).
  int nodes_per_submap = 35;
  /// The likelihood field that scores scan points against a submap (the localization's LiDAR
  /// model; distances in metres). Narrower than the simulator's and with weaker evidence
  /// thresholds: a submap is built from its own matched scans, and a wall seen once or twice must
  /// already count (z_max_m follows max_range_m).
  localization::LikelihoodFieldConfig field = SlamFieldDefaults();
  static localization::LikelihoodFieldConfig SlamFieldDefaults() {
    localization::LikelihoodFieldConfig f;
    f.sigma_hit_m = 0.05;
    f.max_distance_m = 0.3;
    f.occupied_log_odds = 0.5;
    f.known_log_odds = 0.3;
    f.unknown_distance_m = 0.3;
    f.z_max_m = 20.0;
    return f;
  }
  /// Rays without a return (+Inf, or at least the scan's range_max) clear the cells they cross
  /// in the submaps when true; real lasers report glass, black surfaces and open doors so, and
  /// skipping them (false) kept the Intel log's walls.
  bool no_return_clears = false;
  mapping::OccupancyGridConfig grid;
  /// Local matching of each node against the older active submap: an exhaustive correlative
  /// search around the odometry's prediction, then refinement.
  SearchWindow local_window{0.15, 0.1745, 0.0087, 5.0, 2.0};
  RefineConfig refine;
  /// Match every scan, not only the nodes' (a scan between nodes then follows its match rather
  /// than the odometry from its node; logs whose odometry stamps jitter need it).
  bool match_every_scan = true;
  /// A local match scoring below this keeps the odometry's prediction.
  double local_min_score = 0.3;
  /// Loop closure: every `loop_every_nodes`-th node is matched (branch and bound) against each
  /// finished submap whose centre lies within `loop_search_distance_m`; a match is accepted when
  /// its refined mean score reaches `loop_min_score`.
  int loop_every_nodes = 3;
  double loop_search_distance_m = 8.0;
  SearchWindow loop_window{2.0, 0.35, 0.0};
  double loop_min_score = 0.6;
  /// A submap that closed a loop with a node is not searched again for this many nodes (the
  /// graph is tied there already).
  int loop_skip_nodes = 10;
  int branch_and_bound_depth = 6;
  /// Constraint sigmas: a node in its own submaps, loop closures (both scan-to-submap matches,
  /// so equally sure), odometry between nodes.
  double local_sigma_m = 0.02;
  double local_sigma_rad = 0.005;
  double loop_sigma_m = 0.02;
  double loop_sigma_rad = 0.005;
  double odometry_sigma_m = 0.1;
  double odometry_sigma_rad = 0.05;
  double huber_scale = 2.0;  ///< of the loop closures' loss, in sigma units
  int optimize_every_nodes = 60;
  int optimize_iterations = 10;
  int final_iterations = 50;

  ValidationErrors Validate() const;
};

/// One laser scan in the robot's frame (base_link): the beams' origin and angles already turned
/// by the laser's mounting (angles in base_link, counter-clockwise), REP 117 ranges.
struct BaseScan {
  double stamp_s = 0.0;
  Pose2 odom;  ///< base_link in the odometry frame at the scan's stamp
  Vec2 laser_origin = Vec2::Zero();
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges;
};

/// Counters of a run.
struct Slam2dStats {
  std::size_t scans = 0;
  std::size_t nodes = 0;
  std::size_t submaps = 0;
  std::size_t insertions_refused = 0;  ///< a submap could not grow to hold a scan (too many cells)
  std::size_t local_matches_rejected = 0;  ///< scans matched below local_min_score: odometry kept
  std::size_t loop_searches = 0;           ///< branch-and-bound searches run
  std::size_t loop_candidates = 0;         ///< searches that found a pose above the threshold
  std::size_t loop_closures = 0;           ///< accepted after refinement
  std::size_t optimizations = 0;
  std::size_t peak_matcher_bytes = 0;  ///< branch-and-bound pyramids held
  /// CPU-independent wall time spent in the three stages, seconds.
  double local_matching_s = 0.0;
  double loop_search_s = 0.0;
  double optimization_s = 0.0;
};

/// Graph SLAM of a 2D laser log (the structure of Cartographer's 2D SLAM, Hess et al. 2016):
/// a motion filter picks nodes; each node's scan is matched (correlative search, then Ceres
/// refinement) against the older of two active submaps, each a log-odds grid scored through
/// the likelihood field; finished submaps get a branch-and-bound pyramid and later nodes are
/// matched against those near them (loop closures); a pose graph over submaps and nodes is
/// optimised every few nodes and at the end. Scans between nodes follow their node by odometry.
class Slam2d {
 public:
  /// Throws std::invalid_argument listing every problem when `config` does not validate.
  explicit Slam2d(const Slam2dConfig& config);
  ~Slam2d();

  /// Processes the next scan (stamps must not decrease). Returns true when it became a node.
  bool AddScan(const BaseScan& scan);
  /// Final optimisation (call once after the last scan).
  void Finish();

  /// One pose per scan added, base_link in the map frame (the first node's odometry pose
  /// defines it).
  std::vector<StampedPose2> Trajectory() const;
  /// Map-frame pose of node i and the index of its scan in AddScan order.
  Pose2 NodePose(int i) const;
  std::size_t NodeScanIndex(int i) const;
  int num_nodes() const;
  /// The counters so far (scans, nodes and submaps counted from what is held).
  Slam2dStats stats() const;
  const PoseGraph& graph() const { return graph_; }
  /// Marks the rays without a return (+Inf, NaN-free values >= range_max_m) as skipped (NaN):
  /// what Slam2dConfig::no_return_clears = false does to a scan before it is inserted (the saved
  /// map applies the same, so that it shows what the submaps held).
  static void SkipNoReturns(double range_max_m, std::vector<float>* ranges);
  /// Returns of a scan as points in base_link (within [range_min, min(range_max, max_range))).
  static PointCloud2 ScanPoints(const BaseScan& scan, double max_range_m);

 private:
  struct Submap;
  struct Node {
    std::size_t scan_index = 0;
    Pose2 odom;
    PointCloud2 points;
  };
  struct ScanRef {
    double stamp_s = 0.0;
    int node = 0;
    Pose2 from_node;  ///< odometry from the node to this scan
  };

  /// The scan's map-frame pose matched against the older active submap around `predicted`
  /// (`predicted` itself when the submap has too little yet or the match scores too low).
  Pose2 LocalMatch(const PointCloud2& points, const Pose2& predicted);
  void StartSubmap(const Pose2& origin);
  /// Integrates `ranges` (the scan's, no-returns already handled) into `submap`.
  void Insert(Submap* submap, const BaseScan& scan, const std::vector<float>& ranges,
              const Pose2& global);
  /// Inserts the newest node's scan into every active submap, each with its constraint.
  void InsertNode(const BaseScan& scan, const Pose2& global);
  void FinishSubmap(Submap* submap);
  void SearchLoopClosures(int node);

  Slam2dConfig config_;
  PoseGraph graph_;
  std::vector<std::unique_ptr<Submap>> submaps_;
  std::vector<int> active_;  ///< indices of the active submaps, oldest first
  std::vector<Node> nodes_;
  std::vector<ScanRef> scans_;
  Slam2dStats stats_;
  bool pending_closures_ = false;  ///< loop closures added since the last optimisation
};

}  // namespace entropy_explorer::slam2d
