#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::slam2d {

/// A planar pose at a time: stamp in seconds (Unix time for real logs), pose in the
/// trajectory's fixed frame.
struct StampedPose2 {
  double stamp_s = 0.0;
  Pose2 pose;
};

/// Writes `poses` in the TUM format, one line per pose: "stamp x y z qx qy qz qw" with z = 0
/// and the quaternion of a rotation by yaw about z (qx = qy = 0, qz = sin(yaw/2),
/// qw = cos(yaw/2)). Stamps with 6 decimals (microseconds of a ~1e9 s Unix time), positions and
/// quaternion with 9. Written completely or not at all (metrics::WriteFileAtomically: PATH.tmp,
/// then renamed). Returns false with a message naming the path when a pose is not finite
/// (nothing is written then) or the file cannot be written.
bool WriteTum(const std::string& path, const std::vector<StampedPose2>& poses, std::string* error);

/// Reads a TUM trajectory ("stamp x y z qx qy qz qw" per line; blank lines and lines starting
/// with '#' skipped). Planar projection: z, roll and pitch are dropped; yaw is the heading of the
/// quaternion's x axis, atan2(2 (qw qz + qx qy), qw^2 + qx^2 - qy^2 - qz^2) (any non-zero norm),
/// in [-pi, pi). Stamps must not decrease from line to line. On a bad line returns false and
/// `error` is "PATH:LINE: " and what was wrong (field count, a field that is not a number or not
/// finite, a zero quaternion, a stamp before the previous one); `poses` is then unspecified.
bool ReadTum(const std::string& path, std::vector<StampedPose2>* poses, std::string* error);

/// A reference relative pose between two times: delta is the pose at t2 in the frame of the
/// pose at t1, i.e. inv(T(t1)) * T(t2).
struct Relation {
  double t1_s = 0.0;
  double t2_s = 0.0;
  Pose2 delta;
};

/// Reads a relations file of Kuemmerle et al., "On measuring the accuracy of SLAM algorithms",
/// Autonomous Robots 27(4), 2009: one relation per line, "time1 time2 x y z roll pitch yaw"
/// (seconds, metres, radians; blank lines and '#' lines skipped). Planar: z, roll and pitch are
/// read (and must be finite) but dropped. time2 may be before time1 (the published
/// intel.relations has 6 such lines; the relation is still inv(T(time1)) * T(time2)). On a bad
/// line returns false and `error` is "PATH:LINE: " and what was wrong (field count, a field that
/// is not a number or not finite).
bool ReadRelations(const std::string& path, std::vector<Relation>* relations, std::string* error);

/// The relations metric over the matched relations. Means and standard deviations are over the
/// matched relations; the standard deviation is the population one, sqrt((1/n) sum (e -
/// mean)^2), as metrics::Summarize and scripts/eval/stats.py. All statistics are 0 when nothing
/// matched.
struct RelationsErrorReport {
  std::size_t matched = 0;
  /// Relations with no trajectory pose within max_dt of t1 or of t2.
  std::size_t skipped = 0;
  double trans_mean_m = 0, trans_std_m = 0, trans_max_m = 0;
  double rot_mean_deg = 0, rot_std_deg = 0, rot_max_deg = 0;
};

/// The pose of `trajectory` (sorted by stamp) whose stamp is nearest `stamp_s` (the earlier one
/// on a tie), or nullptr when the trajectory is empty or that pose is more than `max_dt_s` away.
/// O(log n) binary search. The pointer is into `trajectory`.
const StampedPose2* NearestPose(const std::vector<StampedPose2>& trajectory, double stamp_s,
                                double max_dt_s);

/// The translational error |E.xy| in metres and the rotational error |E.yaw| in radians
/// ([0, pi]) of an estimated relative pose against the reference, E = inv(reference) *
/// estimated. In SE(2), |E.xy| equals |estimated.xy - reference.xy|.
struct RelationError {
  double trans_m = 0.0;
  double rot_rad = 0.0;
};
RelationError RelativePoseError(const Pose2& reference, const Pose2& estimated);

/// Kuemmerle et al. 2009's relations metric, as absolute errors (the form of their and of
/// Cartographer's published Intel tables): for each relation, the trajectory poses nearest t1
/// and t2 (each within max_dt_s, else the relation is skipped), the estimated relative pose
/// Between(T(t1), T(t2)), and its RelativePoseError against the relation's delta (rotation in
/// degrees). A trajectory that is not sorted by stamp is sorted on a copy first.
RelationsErrorReport EvaluateRelations(const std::vector<StampedPose2>& trajectory,
                                       const std::vector<Relation>& relations,
                                       double max_dt_s = 0.1);

}  // namespace entropy_explorer::slam2d
