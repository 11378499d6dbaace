// Route follower nodelet: drives a fixed waypoint route with the PD or the open-loop law, one
// command per step of the lockstep ring (for the demo, tests and experiments). The path is the
// robot's first position followed by the route, published as the latched `plan` on the first
// pose, and replaced by an empty plan once the route is complete.
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "entropy_explorer/core/control/path_follower.h"
#include "entropy_explorer/ros/controller_messages.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/planning_conversions.h"
#include "entropy_explorer/ros/route_params.h"
#include "entropy_explorer/ros/step_ring.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer {

class RouteFollowerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      config_ = ros_params::LoadRouteFollowerConfig(getPrivateNodeHandle());
      follower_ = std::make_unique<control::PathFollower>(config_.follower);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", ros_topics::kPerStepQueue);
    cmd_stamped_pub_ =
        nh.advertise<geometry_msgs::TwistStamped>("cmd_vel_stamped", ros_topics::kPerStepQueue);
    path_pub_ = nh.advertise<nav_msgs::Path>("plan", 1, true);
    if (config_.pose_source == "pose") {
      pose_sub_ = nh.subscribe("pose", 10, &RouteFollowerNodelet::OnPose, this);
    } else {
      pose_sub_ = nh.subscribe(config_.pose_source, 10, &RouteFollowerNodelet::OnOdometry, this);
    }
    NODELET_INFO("route follower: %zu waypoints x %d loops, %s, pose from '%s'",
                 config_.waypoints.size(), config_.loops, config_.controller.c_str(),
                 config_.pose_source.c_str());
  }

  void OnOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    OnPosition(msg->header.stamp, ros_conv::ToEigen(msg->pose.pose.position));
  }
  void OnPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
    OnPosition(msg->header.stamp, ros_conv::ToEigen(msg->pose.pose.position));
  }

  void OnPosition(const ros::Time& stamp, const Vec2& position) {
    if (!ros_conv::AllFinite(position.x(), position.y())) {
      ++rejected_;
      NODELET_WARN_THROTTLE(1.0, "route follower: non-finite pose ignored (%u so far)", rejected_);
      return;
    }
    // A re-sent step (lockstep watchdog) gets the same answer again, not a new computation.
    if (!ring_.Admit(stamp)) return;
    const double dt_s = ring_.Answer(stamp, config_.first_step_dt_s);
    if (follower_->path().empty()) {
      follower_->UpdatePath(config_.PathFrom(position));
      path_pub_.publish(ros_conv::ToPathMsg(follower_->path(), config_.map_frame, stamp, stamp));
    }
    if (finished_ && !plan_cleared_) {
      // An empty plan from the step after the robot stood at the route's end: the cross-track
      // error (metrics) covers the mission and the final position, not the steps held still
      // before the shutdown.
      plan_cleared_ = true;
      path_pub_.publish(ros_conv::ToPathMsg({}, config_.map_frame, stamp, stamp));
    }
    const Vec2 u = follower_->Compute(position, dt_s);
    // The route is complete at the first zero command of a finished follower (for PD the step
    // that reached the last waypoint, for open loop the step after its last segment), when the
    // robot is at its final position.
    if (!finished_ && follower_->Done() && u == Vec2::Zero()) {
      finished_ = true;
      NODELET_INFO("route follower: route complete at t = %.1f s", stamp.toSec());
    }
    ros_conv::PublishCommand(stamp, "base_link", u, cmd_stamped_pub_, cmd_pub_, &ring_);
    if (finished_ && config_.shutdown_when_done && ++done_steps_ > config_.done_hold_steps) {
      NODELET_INFO("route follower: shutting down at t = %.1f s", stamp.toSec());
      ros::requestShutdown();
    }
  }

  ros_params::RouteFollowerConfig config_;
  std::unique_ptr<control::PathFollower> follower_;
  ros::Publisher cmd_pub_, cmd_stamped_pub_, path_pub_;
  ros::Subscriber pose_sub_;
  ros_ring::StepRing ring_;
  bool finished_ = false;
  bool plan_cleared_ = false;
  int done_steps_ = 0;
  unsigned rejected_ = 0;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::RouteFollowerNodelet, nodelet::Nodelet)
