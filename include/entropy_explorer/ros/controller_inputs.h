#pragma once

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <nav_msgs/Path.h>
#include <ros/node_handle.h>
#include <sensor_msgs/LaserScan.h>

#include <functional>
#include <memory>

#include "entropy_explorer/LocalizationStatus.h"

namespace entropy_explorer::ros_ctrl {

/// The controller step's inputs: `pose` and `plan`, with `localization/status` (`with_status`,
/// the hold while recovering) and the simulator's `scan` (`with_scan`, the scan guard), matched
/// by exact stamp. Each complete set calls the callback once; an input not asked for is a null
/// pointer.
class StepInputs {
 public:
  using Pose = geometry_msgs::PoseWithCovarianceStamped;
  using Plan = nav_msgs::Path;
  using Status = entropy_explorer::LocalizationStatus;
  using Scan = sensor_msgs::LaserScan;
  using Callback = std::function<void(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan,
                                      const Status::ConstPtr& status, const Scan::ConstPtr& scan)>;

  /// Subscribes on `nh`, keeping up to `queue_size` steps while waiting for a match.
  StepInputs(ros::NodeHandle& nh, bool with_status, bool with_scan, int queue_size,
             Callback callback);

 private:
  using Sync2 = message_filters::TimeSynchronizer<Pose, Plan>;
  using SyncStatus = message_filters::TimeSynchronizer<Pose, Plan, Status>;
  using SyncScan = message_filters::TimeSynchronizer<Pose, Plan, Scan>;
  using SyncBoth = message_filters::TimeSynchronizer<Pose, Plan, Status, Scan>;

  void OnPair(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan);
  void OnStatus(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan,
                const Status::ConstPtr& status);
  void OnScan(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan, const Scan::ConstPtr& scan);
  void OnBoth(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan,
              const Status::ConstPtr& status, const Scan::ConstPtr& scan);

  Callback callback_;
  message_filters::Subscriber<Pose> pose_sub_;
  message_filters::Subscriber<Plan> plan_sub_;
  message_filters::Subscriber<Status> status_sub_;
  message_filters::Subscriber<Scan> scan_sub_;
  std::unique_ptr<Sync2> sync2_;
  std::unique_ptr<SyncStatus> sync_status_;
  std::unique_ptr<SyncScan> sync_scan_;
  std::unique_ptr<SyncBoth> sync_both_;
};

}  // namespace entropy_explorer::ros_ctrl
