// Controller nodelet: the last stage of the step ring. ExactTime-syncs `pose` + `plan` per step,
// hands the plan to the PD or open-loop controller when its content changes
// (control::PathFollower) and answers the simulator with `cmd_vel_stamped` (stamp t_k) +
// `cmd_vel`; zero without a plan.
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "entropy_explorer/core/control/path_follower.h"
#include "entropy_explorer/ros/controller_params.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/planning_conversions.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer {

class ControllerNodelet : public nodelet::Nodelet {
  using Pose = geometry_msgs::PoseWithCovarianceStamped;
  using Plan = nav_msgs::Path;

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      config_ = ros_params::LoadControllerNodeConfig(getPrivateNodeHandle());
      follower_ = std::make_unique<control::PathFollower>(config_.follower);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", ros_topics::kPerStepQueue);
    cmd_stamped_pub_ =
        nh.advertise<geometry_msgs::TwistStamped>("cmd_vel_stamped", ros_topics::kPerStepQueue);
    pose_sub_.subscribe(nh, "pose", config_.sync_queue_size);
    plan_sub_.subscribe(nh, "plan", config_.sync_queue_size);
    sync_ = std::make_unique<message_filters::TimeSynchronizer<Pose, Plan>>(
        pose_sub_, plan_sub_, config_.sync_queue_size);
    sync_->registerCallback(&ControllerNodelet::OnStep, this);
    NODELET_INFO("controller: %s", config_.controller.c_str());
  }

  void OnStep(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan) {
    const ros::Time stamp = pose->header.stamp;
    // A re-sent step (lockstep watchdog) gets the same answer again; an older one is dropped.
    if (has_last_ && stamp <= last_stamp_) {
      if (stamp == last_stamp_) Publish(stamp, last_command_);
      return;
    }
    const double dt = has_last_ ? (stamp - last_stamp_).toSec() : config_.first_step_dt_s;
    last_stamp_ = stamp;
    has_last_ = true;

    const std::optional<std::vector<Vec2>> path = ros_conv::FromPathMsg(*plan);
    if (!path || plan->header.frame_id != config_.map_frame) {
      Reject("plan refused (frame '" + plan->header.frame_id + "', poses must be finite in '" +
             config_.map_frame + "'); following the previous plan");
    } else if (follower_->UpdatePath(*path)) {
      NODELET_DEBUG("controller: new plan with %zu poses at t = %.1f s", path->size(),
                    stamp.toSec());
    }
    const Vec2 position = ros_conv::ToEigen(pose->pose.pose.position);
    if (pose->header.frame_id != config_.map_frame || !position.allFinite()) {
      Reject("pose refused (frame '" + pose->header.frame_id + "', must be finite in '" +
             config_.map_frame + "'); commanding zero");
      last_command_ = Vec2::Zero();
    } else {
      last_command_ = follower_->Compute(position, dt);
    }
    Publish(stamp, last_command_);
  }

  void Publish(const ros::Time& stamp, const Vec2& u) {
    geometry_msgs::TwistStampedPtr stamped(new geometry_msgs::TwistStamped);
    stamped->header.stamp = stamp;
    stamped->header.frame_id = config_.base_frame;
    stamped->twist.linear.x = u.x();
    stamped->twist.linear.y = u.y();
    cmd_stamped_pub_.publish(stamped);
    cmd_pub_.publish(boost::make_shared<geometry_msgs::Twist>(stamped->twist));
  }

  void Reject(const std::string& why) {
    ++rejected_;
    NODELET_WARN_THROTTLE(1.0, "controller: %s (%u rejected so far)", why.c_str(), rejected_);
  }

  ros_params::ControllerNodeConfig config_;
  std::unique_ptr<control::PathFollower> follower_;
  ros::Publisher cmd_pub_, cmd_stamped_pub_;
  message_filters::Subscriber<Pose> pose_sub_;
  message_filters::Subscriber<Plan> plan_sub_;
  std::unique_ptr<message_filters::TimeSynchronizer<Pose, Plan>> sync_;
  ros::Time last_stamp_;
  bool has_last_ = false;
  Vec2 last_command_ = Vec2::Zero();
  unsigned rejected_ = 0;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::ControllerNodelet, nodelet::Nodelet)
