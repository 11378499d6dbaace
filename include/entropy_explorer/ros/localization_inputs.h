#pragma once

#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <nav_msgs/Odometry.h>
#include <ros/node_handle.h>
#include <sensor_msgs/LaserScan.h>

#include <functional>
#include <memory>

#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/ros/localization_params.h"

namespace entropy_explorer::ros_loc {

/// Which messages make one localization step, besides odom and beacons/observed.
enum class StepExtra {
  kNone,         ///< odometry and beacons only
  kGroundTruth,  ///< + ground_truth (the ground-truth mode)
  kScan,         ///< + scan (the particle filter weighing with the LiDAR)
};

/// The extra input the configured localizer needs.
StepExtra StepExtraOf(const ros_params::LocalizationNodeConfig& config);

/// The localization step's inputs: odom, beacons/observed and, per StepExtra, ground_truth or
/// scan, matched by exact stamp. Each complete set calls the callback once; a missing extra
/// is a null pointer.
class StepInputs {
 public:
  using Odometry = nav_msgs::Odometry;
  using Scan = sensor_msgs::LaserScan;
  using Callback = std::function<void(const Odometry::ConstPtr& odom,
                                      const BeaconObservations::ConstPtr& observations,
                                      const Odometry::ConstPtr& truth, const Scan::ConstPtr& scan)>;

  /// Subscribes on `nh`, keeping up to `queue_size` steps while waiting for a match.
  StepInputs(ros::NodeHandle& nh, StepExtra extra, int queue_size, Callback callback);

 private:
  using Sync2 = message_filters::TimeSynchronizer<Odometry, BeaconObservations>;
  using Sync3 = message_filters::TimeSynchronizer<Odometry, BeaconObservations, Odometry>;
  using SyncScan = message_filters::TimeSynchronizer<Odometry, BeaconObservations, Scan>;

  void OnPair(const Odometry::ConstPtr& odom, const BeaconObservations::ConstPtr& obs);
  void OnTruth(const Odometry::ConstPtr& odom, const BeaconObservations::ConstPtr& obs,
               const Odometry::ConstPtr& truth);
  void OnScan(const Odometry::ConstPtr& odom, const BeaconObservations::ConstPtr& obs,
              const Scan::ConstPtr& scan);

  Callback callback_;
  message_filters::Subscriber<Odometry> odom_sub_, truth_sub_;
  message_filters::Subscriber<BeaconObservations> obs_sub_;
  message_filters::Subscriber<Scan> scan_sub_;
  std::unique_ptr<Sync2> sync2_;
  std::unique_ptr<Sync3> sync3_;
  std::unique_ptr<SyncScan> sync_scan_;
};

}  // namespace entropy_explorer::ros_loc
