#include "entropy_explorer/ros/controller_inputs.h"

#include <utility>

namespace entropy_explorer::ros_ctrl {

StepInputs::StepInputs(ros::NodeHandle& nh, bool with_status, bool with_scan, int queue_size,
                       Callback callback)
    : callback_(std::move(callback)) {
  pose_sub_.subscribe(nh, "pose", queue_size);
  plan_sub_.subscribe(nh, "plan", queue_size);
  if (with_status) status_sub_.subscribe(nh, "localization/status", queue_size);
  if (with_scan) scan_sub_.subscribe(nh, "scan", queue_size);
  if (with_status && with_scan) {
    sync_both_ =
        std::make_unique<SyncBoth>(pose_sub_, plan_sub_, status_sub_, scan_sub_, queue_size);
    sync_both_->registerCallback(&StepInputs::OnBoth, this);
  } else if (with_status) {
    sync_status_ = std::make_unique<SyncStatus>(pose_sub_, plan_sub_, status_sub_, queue_size);
    sync_status_->registerCallback(&StepInputs::OnStatus, this);
  } else if (with_scan) {
    sync_scan_ = std::make_unique<SyncScan>(pose_sub_, plan_sub_, scan_sub_, queue_size);
    sync_scan_->registerCallback(&StepInputs::OnScan, this);
  } else {
    sync2_ = std::make_unique<Sync2>(pose_sub_, plan_sub_, queue_size);
    sync2_->registerCallback(&StepInputs::OnPair, this);
  }
}

void StepInputs::OnPair(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan) {
  callback_(pose, plan, nullptr, nullptr);
}

void StepInputs::OnStatus(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan,
                          const Status::ConstPtr& status) {
  callback_(pose, plan, status, nullptr);
}

void StepInputs::OnScan(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan,
                        const Scan::ConstPtr& scan) {
  callback_(pose, plan, nullptr, scan);
}

void StepInputs::OnBoth(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan,
                        const Status::ConstPtr& status, const Scan::ConstPtr& scan) {
  callback_(pose, plan, status, scan);
}

}  // namespace entropy_explorer::ros_ctrl
