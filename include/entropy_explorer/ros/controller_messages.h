#pragma once

#include <geometry_msgs/TwistStamped.h>
#include <ros/publisher.h>
#include <ros/time.h>

#include <string>

#include "entropy_explorer/ControllerStatus.h"
#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/control/path_follower.h"
#include "entropy_explorer/core/control/recovery_hold.h"
#include "entropy_explorer/ros/step_ring.h"

namespace entropy_explorer::ros_conv {

/// The command velocity `u` (m/s, in `frame`) at step `stamp`.
geometry_msgs::TwistStampedPtr MakeStampedCommand(const ros::Time& stamp, const std::string& frame,
                                                  const Vec2& u);

/// A step's answer to the simulator: `cmd_vel_stamped` (the step's stamp) on `stamped_pub`,
/// then the same twist on `plain_pub` (`cmd_vel`), both kept in `ring` for a re-send.
void PublishCommand(const ros::Time& stamp, const std::string& frame, const Vec2& u,
                    const ros::Publisher& stamped_pub, const ros::Publisher& plain_pub,
                    ros_ring::StepRing* ring);

/// The guards' counts as one log line ("guard changed ... of ... commands (...); ...; scan
/// guard changed ... of ...").
std::string GuardStatsLine(const control::GuardStats& g);

/// controller/status: the follower's path, its last safety decision and guard counts, the
/// number of messages the node refused, and the recovery hold's state (`hold` null: none).
ControllerStatusPtr MakeControllerStatus(const ros::Time& stamp, const std::string& frame,
                                         const control::PathFollower& follower,
                                         std::uint32_t rejected_messages,
                                         const control::RecoveryHold* hold = nullptr);

}  // namespace entropy_explorer::ros_conv
