#include "entropy_explorer/ros/controller_messages.h"

#include <geometry_msgs/Twist.h>

#include <sstream>

namespace entropy_explorer::ros_conv {

geometry_msgs::TwistStampedPtr MakeStampedCommand(const ros::Time& stamp, const std::string& frame,
                                                  const Vec2& u) {
  geometry_msgs::TwistStampedPtr stamped(new geometry_msgs::TwistStamped);
  stamped->header.stamp = stamp;
  stamped->header.frame_id = frame;
  stamped->twist.linear.x = u.x();
  stamped->twist.linear.y = u.y();
  return stamped;
}

void PublishCommand(const ros::Time& stamp, const std::string& frame, const Vec2& u,
                    const ros::Publisher& stamped_pub, const ros::Publisher& plain_pub,
                    ros_ring::StepRing* ring) {
  const geometry_msgs::TwistStampedPtr stamped = MakeStampedCommand(stamp, frame, u);
  ring->Publish(stamp, stamped_pub, stamped);
  ring->Publish(stamp, plain_pub, boost::make_shared<geometry_msgs::Twist>(stamped->twist));
}

std::string GuardStatsLine(const control::GuardStats& g) {
  std::ostringstream out;
  out << "guard changed " << g.interventions << " of " << g.commands << " commands (" << g.slowed
      << " slowed, " << g.slid << " slid, " << g.stopped << " stopped, " << g.backed_off
      << " backed off); " << g.speed_limited << " speed-limited by clearance; scan guard changed "
      << g.scan_interventions << " of " << g.scan_commands << " (" << g.scan_stopped
      << " stopped)";
  return out.str();
}

ControllerStatusPtr MakeControllerStatus(const ros::Time& stamp, const std::string& frame,
                                         const control::PathFollower& follower,
                                         std::uint32_t rejected_messages,
                                         const control::RecoveryHold* hold) {
  ControllerStatusPtr status(new ControllerStatus);
  status->header.stamp = stamp;
  status->header.frame_id = frame;
  status->has_map = follower.has_map();
  status->path_poses = static_cast<std::uint32_t>(follower.path().size());
  status->waypoint_index = static_cast<std::uint32_t>(follower.waypoint_index());
  const control::SafeCommand& safety = follower.last_safety();
  status->clearance_m = safety.clearance_m;
  status->speed_limit_mps = safety.speed_limit_mps;
  status->guard_action = control::ToString(safety.action);
  status->guard_scale = safety.scale;
  status->guard_backed_off_now = safety.backed_off;
  const control::GuardStats& g = follower.guard_stats();
  status->guarded_commands = static_cast<std::uint32_t>(g.commands);
  status->guard_interventions = static_cast<std::uint32_t>(g.interventions);
  status->guard_slowed = static_cast<std::uint32_t>(g.slowed);
  status->guard_slid = static_cast<std::uint32_t>(g.slid);
  status->guard_stopped = static_cast<std::uint32_t>(g.stopped);
  status->guard_backed_off = static_cast<std::uint32_t>(g.backed_off);
  status->speed_limited = static_cast<std::uint32_t>(g.speed_limited);
  status->rejected_messages = rejected_messages;
  const control::SafeCommand& scan = follower.last_scan_safety();
  status->has_scan = follower.has_scan();
  status->scan_clearance_m = scan.clearance_m;
  status->scan_guard_action = control::ToString(scan.action);
  status->scan_guarded_commands = static_cast<std::uint32_t>(g.scan_commands);
  status->scan_guard_interventions = static_cast<std::uint32_t>(g.scan_interventions);
  status->scan_guard_stopped = static_cast<std::uint32_t>(g.scan_stopped);
  if (hold) {
    status->held_for_recovery = hold->holding();
    status->recovery_hold_steps = static_cast<std::uint32_t>(hold->held_steps());
    status->recovery_hold_episodes = static_cast<std::uint32_t>(hold->episodes());
  }
  return status;
}

}  // namespace entropy_explorer::ros_conv
