#pragma once

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/LocalizationStatus.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/localization/beacon.h"
#include "entropy_explorer/core/localization/localizer.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::ros_conv {

/// Outcome of checking an incoming beacons/observed message.
enum class ObservationCheck {
  kOk,
  kWrongFrame,         ///< header.frame_id is not the expected base frame (empty included)
  kNonFinitePosition,  ///< some position has a NaN or Inf x or y
  kInvalidCovariance,  ///< R_cam not finite, symmetric and positive definite
};
const char* ToString(ObservationCheck check);

/// Checks `msg` and, when it is kOk, fills `positions` (x, y of each point; z ignored) and
/// `covariance` (the row-major 2x2 R_cam). Checked in the order frame, positions, covariance;
/// the covariance only when there are positions (an empty list, "nothing in view", is valid
/// whatever it carries). On failure the outputs are left unchanged.
ObservationCheck ParseObservations(const BeaconObservations& msg, const std::string& base_frame,
                                   std::vector<Vec2>* positions, Mat2* covariance);

/// The odometry position when the message is in `odom_frame` and finite.
bool ParseOdometryPosition(const nav_msgs::Odometry& msg, const std::string& odom_frame,
                           Vec2* position);

/// The 2x2 block of a 6x6 row-major pose covariance (x, y, z, roll, pitch, yaw): entries 0, 1,
/// 6 and 7. The other entries are written as zero.
void ToCovariance6(const Mat2& cov, boost::array<double, 36>* out);

geometry_msgs::PoseWithCovarianceStampedPtr MakePoseWithCovariance(const ros::Time& stamp,
                                                                   const std::string& frame,
                                                                   const Vec2& mean,
                                                                   const Mat2& cov);

/// One pose per particle, identity orientation.
geometry_msgs::PoseArrayPtr MakeParticleArray(const ros::Time& stamp, const std::string& frame,
                                              const std::vector<Vec2>& particles);

/// The positions of the confirmed mapped beacons, metres (tentative ones are left out).
std::vector<Vec2> ToBeaconPositions(const BeaconMap& map);

BeaconMapPtr MakeBeaconMap(const ros::Time& stamp, const std::string& frame,
                           const localization::BeaconSet& beacons);

/// Principal axes of a 2x2 covariance scaled by `sigma_scale`: the full lengths (diameters) of
/// the ellipse along the major and minor axes, 2 k sqrt(lambda), and the major axis' angle from
/// +x in (-pi/2, pi/2], radians. Negative eigenvalues (a not quite PSD input) count as zero.
struct Ellipse {
  double major_m = 0.0;
  double minor_m = 0.0;
  double angle_rad = 0.0;
};
Ellipse CovarianceEllipse(const Mat2& cov, double sigma_scale);

/// RViz view of the beacon map: a DELETEALL marker first (the map may shrink, e.g. FastSLAM's
/// best particle changes), then per beacon a flat CYLINDER "beacon_ellipses" (id = beacon id,
/// x/y scale = the sigma_scale ellipse's axes, at least 0.02 m so it stays visible, yaw = its
/// angle; blue when confirmed, grey while tentative) and a TEXT_VIEW_FACING "beacon_ids" with the
/// id and observation count.
visualization_msgs::MarkerArrayPtr MakeBeaconMarkers(const ros::Time& stamp,
                                                     const std::string& frame,
                                                     const localization::BeaconSet& beacons,
                                                     double sigma_scale);

/// What the localization node counted of its input, for localization/status.
struct LocalizationInputCounts {
  std::uint32_t steps = 0;
  std::uint32_t empty_observation_steps = 0;
  std::uint32_t rejected_nonfinite = 0;
  std::uint32_t rejected_covariance = 0;
  std::uint32_t rejected_frame = 0;
  std::uint32_t rejected_odometry = 0;
  std::uint32_t rejected_scans = 0;
  std::uint32_t resent_steps = 0;
  std::uint32_t old_stamps_dropped = 0;
  /// Counts a refused beacons/observed under its reason (kOk counts nothing).
  void CountRejected(ObservationCheck check);
};

/// The names localization/status reports the configuration under.
struct LocalizationNames {
  std::string frame, mode, sensors, beacon_mapper;
};

/// localization/status after a step: the localizer's state and counts, the number of
/// confirmed beacons in `published_map`, and the node's input counts.
LocalizationStatusPtr MakeLocalizationStatus(const ros::Time& stamp, const LocalizationNames& names,
                                             const localization::Localizer& localizer,
                                             const BeaconMap& published_map,
                                             const LocalizationInputCounts& counts);

/// Checks a scan for the localizer, which needs it in the map-aligned base frame (the robot
/// does not rotate): "" and `view` set (pointing into `scan`) when accepted, else why not.
std::string ScanForLocalizer(const sensor_msgs::LaserScan& scan, const std::string& base_frame,
                             mapping::ScanView* view);

}  // namespace entropy_explorer::ros_conv
