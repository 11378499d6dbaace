#include "entropy_explorer/ros/localization_inputs.h"

#include <utility>

namespace entropy_explorer::ros_loc {

StepExtra StepExtraOf(const ros_params::LocalizationNodeConfig& config) {
  if (config.localizer.mode == localization::LocalizationMode::kGroundTruth) {
    return StepExtra::kGroundTruth;
  }
  return config.UsesScan() ? StepExtra::kScan : StepExtra::kNone;
}

StepInputs::StepInputs(ros::NodeHandle& nh, StepExtra extra, int queue_size, Callback callback)
    : callback_(std::move(callback)) {
  const int q = queue_size;
  odom_sub_.subscribe(nh, "odom", q);
  obs_sub_.subscribe(nh, "beacons/observed", q);
  switch (extra) {
    case StepExtra::kGroundTruth:
      truth_sub_.subscribe(nh, "ground_truth", q);
      sync3_ = std::make_unique<Sync3>(odom_sub_, obs_sub_, truth_sub_, q);
      sync3_->registerCallback(&StepInputs::OnTruth, this);
      break;
    case StepExtra::kScan:
      scan_sub_.subscribe(nh, "scan", q);
      sync_scan_ = std::make_unique<SyncScan>(odom_sub_, obs_sub_, scan_sub_, q);
      sync_scan_->registerCallback(&StepInputs::OnScan, this);
      break;
    case StepExtra::kNone:
      sync2_ = std::make_unique<Sync2>(odom_sub_, obs_sub_, q);
      sync2_->registerCallback(&StepInputs::OnPair, this);
      break;
  }
}

void StepInputs::OnPair(const Odometry::ConstPtr& odom, const BeaconObservations::ConstPtr& obs) {
  callback_(odom, obs, Odometry::ConstPtr(), Scan::ConstPtr());
}
void StepInputs::OnTruth(const Odometry::ConstPtr& odom, const BeaconObservations::ConstPtr& obs,
                         const Odometry::ConstPtr& truth) {
  callback_(odom, obs, truth, Scan::ConstPtr());
}
void StepInputs::OnScan(const Odometry::ConstPtr& odom, const BeaconObservations::ConstPtr& obs,
                        const Scan::ConstPtr& scan) {
  callback_(odom, obs, Odometry::ConstPtr(), scan);
}

}  // namespace entropy_explorer::ros_loc
