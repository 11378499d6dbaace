#pragma once

#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <ros/time.h>

#include <cstdint>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/core/localization/localizer.h"
#include "entropy_explorer/ros/localization_conversions.h"
#include "entropy_explorer/ros/localization_params.h"
#include "entropy_explorer/ros/step_ring.h"

namespace entropy_explorer::ros_loc {

/// What the localization stage publishes per step, in this order: beacons/map first
/// (exploration reads it when mapping/step arrives, which the tf triggers on another thread;
/// published after, it raced that step and same-seed runs chose different goals), pose and
/// tf map -> odom (these three kept for a re-send), particles and beacons/markers every N steps
/// to subscribers, then localization/status.
class LocalizationOutputs {
 public:
  /// Advertises every topic on `nh`; `config` must outlive this.
  LocalizationOutputs(ros::NodeHandle& nh, const ros_params::LocalizationNodeConfig& config);

  /// Step number `step` (0, 1, ...) at `stamp`.
  void Publish(const ros::Time& stamp, std::uint32_t step,
               const localization::Localizer& localizer, const Vec2& map_to_odom,
               const ros_conv::LocalizationInputCounts& counts, ros_ring::StepRing* ring);
  /// localization/status alone, with the counts as they are now (after a re-send).
  void PublishStatus(const ros::Time& stamp, const localization::Localizer& localizer,
                     const ros_conv::LocalizationInputCounts& counts);

 private:
  const ros_params::LocalizationNodeConfig& config_;
  ros_conv::LocalizationNames names_;
  ros::Publisher pose_pub_, tf_pub_, map_pub_, particles_pub_, markers_pub_, status_pub_;
  BeaconMapPtr map_msg_;  // the last published beacon map (its confirmed count is in the status)
};

}  // namespace entropy_explorer::ros_loc
