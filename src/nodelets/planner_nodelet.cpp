// Planner nodelet: the planning stage of the step ring. Keeps the inflated planning grid of the
// latest `map`, ExactTime-syncs `pose` + `exploration/goal` per step, replans on events or
// every N steps (planning::Replanner) and publishes `plan` + `planner/status` every step.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "entropy_explorer/core/planning/replanner.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/planner_params.h"
#include "entropy_explorer/ros/planning_conversions.h"
#include "entropy_explorer/ros/step_ring.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer {

class PlannerNodelet : public nodelet::Nodelet {
  using Pose = geometry_msgs::PoseWithCovarianceStamped;
  using Goal = geometry_msgs::PoseStamped;

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      config_ = ros_params::LoadPlannerNodeConfig(getPrivateNodeHandle());
      replanner_ = std::make_unique<planning::Replanner>(config_.replanner);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    plan_pub_ = nh.advertise<nav_msgs::Path>("plan", ros_topics::kPerStepQueue);
    status_pub_ = nh.advertise<PlannerStatus>("planner/status", ros_topics::kPerStepQueue);
    map_sub_ = nh.subscribe("map", 1, &PlannerNodelet::OnMap, this);
    pose_sub_.subscribe(nh, "pose", config_.sync_queue_size);
    goal_sub_.subscribe(nh, "exploration/goal", config_.sync_queue_size);
    sync_ = std::make_unique<message_filters::TimeSynchronizer<Pose, Goal>>(
        pose_sub_, goal_sub_, config_.sync_queue_size);
    sync_->registerCallback(&PlannerNodelet::OnStep, this);
    const planning::InflationConfig& inflation = config_.replanner.inflation;
    const std::string narrow =
        inflation.HasNarrow()
            ? "down to a margin of " + std::to_string(inflation.narrow_margin_m) + " m"
            : "off";
    NODELET_INFO(
        "planner: %s, replan every %d steps, inflation %.2f + %.2f m, soft band %.2f m "
        "at %.2f m per cell, narrow passages %s",
        config_.planner.c_str(), config_.replanner.replan_every_n_steps, inflation.robot_radius_m,
        inflation.margin_m, inflation.soft_margin_m, inflation.soft_cost_m, narrow.c_str());
  }

  void OnMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    const std::string problem = ros_conv::OccupancyGridProblem(*msg, config_.map_frame);
    if (!problem.empty()) {
      Reject("map refused: " + problem);
      return;
    }
    ros_conv::FromOccupancyGridMsg(*msg, &info_, &probability_, &known_);
    replanner_->SetMap(info_, probability_, known_);
  }

  void OnStep(const Pose::ConstPtr& pose, const Goal::ConstPtr& goal) {
    const ros::Time stamp = pose->header.stamp;
    // A re-sent step (lockstep watchdog) gets the same answer again; an older one is dropped.
    if (!ring_.Admit(stamp)) return;
    ring_.Answer(stamp);
    const Vec2 position = ros_conv::ToEigen(pose->pose.pose.position);
    std::optional<Vec2> target;
    if (!ros_conv::IsNoGoal(*goal)) target = ros_conv::ToEigen(goal->pose.position);
    if (pose->header.frame_id != config_.map_frame || !position.allFinite()) {
      Reject("pose refused (frame '" + pose->header.frame_id + "', must be finite in '" +
             config_.map_frame + "'); plan kept");
      last_outcome_ = planning::ReplanOutcome();
    } else if (target && (goal->header.frame_id != config_.map_frame || !target->allFinite())) {
      Reject("goal refused (frame '" + goal->header.frame_id + "', must be finite in '" +
             config_.map_frame + "'); stopping");
      Step(stamp, position, std::nullopt);
    } else {
      Step(stamp, position, target);
    }
    Publish(stamp);
  }

  void Step(const ros::Time& stamp, const Vec2& position, const std::optional<Vec2>& goal) {
    const std::uint64_t version = replanner_->path_version();
    const ros::WallTime started = ros::WallTime::now();
    last_outcome_ = replanner_->Step(position, goal);
    if (last_outcome_.reason == planning::ReplanReason::kNone) return;
    // Wall time is measured for the report only; it never feeds a decision.
    planning_time_ms_ = (ros::WallTime::now() - started).toSec() * 1e3;
    if (!last_outcome_.result.ok()) {
      NODELET_WARN_THROTTLE(2.0, "planner: %s at t = %.1f s (%s); %ld of %ld queries failed",
                            planning::ToString(last_outcome_.result.status), stamp.toSec(),
                            planning::ToString(last_outcome_.reason), replanner_->failures(),
                            replanner_->plans());
    }
    if (replanner_->path_version() != version) plan_stamp_ = stamp;
  }

  void Publish(const ros::Time& stamp) {
    if (replanner_->path_version() != published_version_ || !last_plan_) {
      last_plan_ = ros_conv::ToPathMsg(replanner_->path(), config_.map_frame, stamp, plan_stamp_);
      published_version_ = replanner_->path_version();
    }
    // Status before plan: exploration learns of a failed query from it on the next step, and the
    // plan is what lets the ring reach that step (published first, the next step could reach
    // exploration before this status did, and same-seed runs chose different goals).
    ring_.Publish(stamp, status_pub_,
                  ros_conv::MakePlannerStatus(stamp, config_.map_frame, *replanner_, last_outcome_,
                                              planning_time_ms_, rejected_));

    // The same poses re-stamped: a new message per step, the path content shared by value.
    nav_msgs::PathPtr plan(new nav_msgs::Path(*last_plan_));
    plan->header.stamp = stamp;
    ring_.Publish(stamp, plan_pub_, plan);
  }

  void Reject(const std::string& why) {
    ++rejected_;
    NODELET_WARN_THROTTLE(1.0, "planner: %s (%u rejected so far)", why.c_str(), rejected_);
  }

  ros_params::PlannerNodeConfig config_;
  std::unique_ptr<planning::Replanner> replanner_;
  ros::Publisher plan_pub_, status_pub_;
  ros::Subscriber map_sub_;
  message_filters::Subscriber<Pose> pose_sub_;
  message_filters::Subscriber<Goal> goal_sub_;
  std::unique_ptr<message_filters::TimeSynchronizer<Pose, Goal>> sync_;
  GridInfo info_;
  std::vector<float> probability_;
  std::vector<std::uint8_t> known_;
  ros_ring::StepRing ring_;
  ros::Time plan_stamp_;
  planning::ReplanOutcome last_outcome_;
  nav_msgs::PathPtr last_plan_;
  std::uint64_t published_version_ = 0;
  double planning_time_ms_ = 0.0;
  unsigned rejected_ = 0;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::PlannerNodelet, nodelet::Nodelet)
