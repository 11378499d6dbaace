// Exploration nodelet: one step of the goal-selection state machine per ring step (SPEC 6, step
// 7). Triggered by the pose and the mapping stage's per-step output of the same stamp.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <memory>
#include <optional>
#include <pluginlib/class_list_macros.hpp>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/MapStep.h"
#include "entropy_explorer/PlannerStatus.h"
#include "entropy_explorer/core/exploration/exploration_state.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/exploration_messages.h"
#include "entropy_explorer/ros/exploration_params.h"
#include "entropy_explorer/ros/grid_messages.h"
#include "entropy_explorer/ros/localization_conversions.h"
#include "entropy_explorer/ros/step_ring.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer {

class ExplorationNodelet : public nodelet::Nodelet {
  using PoseMsg = geometry_msgs::PoseWithCovarianceStamped;

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      config_ = ros_params::LoadExplorationNodeConfig(pnh);
      state_ = std::make_unique<exploration::ExplorationState>(
          exploration::MakeGoalSelector(*exploration::ParseGoalSelectorType(config_.goal_selector),
                                        config_.entropy, config_.frontier, config_.entropy_gain),
          config_.exploration);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    goal_pub_ =
        nh.advertise<geometry_msgs::PoseStamped>("exploration/goal", ros_topics::kPerStepQueue);
    status_pub_ =
        nh.advertise<ExplorationStatus>("exploration/status", ros_topics::kPerStepQueue, true);
    for (const char* layer : {"entropy", "gradient", "visit", "score"}) {
      layer_pubs_.push_back(
          nh.advertise<nav_msgs::OccupancyGrid>(std::string("exploration/") + layer, 1, true));
    }
    map_sub_ = nh.subscribe("map", 2, &ExplorationNodelet::OnMap, this);
    beacons_sub_ = nh.subscribe("beacons/map", 10, &ExplorationNodelet::OnBeacons, this);
    planner_sub_ = nh.subscribe("planner/status", 10, &ExplorationNodelet::OnPlannerStatus, this);
    pose_sub_.subscribe(nh, "pose", 20);
    step_sub_.subscribe(nh, "mapping/step", 20);
    sync_ = std::make_unique<message_filters::TimeSynchronizer<PoseMsg, MapStep>>(pose_sub_,
                                                                                  step_sub_, 20);
    sync_->registerCallback(&ExplorationNodelet::OnStep, this);
    services_ = ros_conv::AdvertiseExplorationServices(nh, state_.get());
    NODELET_INFO("exploration: %s goal selector", config_.goal_selector.c_str());
  }

  void OnMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    if (ros_conv::FromOccupancyGridMsg(*msg, &map_)) {
      known_fraction_ = ros_conv::KnownFraction(*msg);
    } else {
      ++rejected_maps_;
      NODELET_WARN_THROTTLE(
          5.0, "exploration: map rejected (rotated origin or size mismatch), %u so far",
          rejected_maps_);
    }
  }

  void OnBeacons(const BeaconMap::ConstPtr& msg) { beacons_ = ros_conv::ToBeaconPositions(*msg); }

  // A failed planning query that left the robot without a path means the planner cannot reach
  // the current goal: the state machine blacklists it and selects another on the next step.
  void OnPlannerStatus(const PlannerStatus::ConstPtr& msg) {
    const bool new_failure = msg->failures > planner_failures_;
    planner_failures_ = msg->failures;
    if (new_failure && msg->has_goal && msg->path_poses == 0 && state_->has_goal()) {
      state_->ReportUnreachable();
    }
  }

  void OnStep(const PoseMsg::ConstPtr& pose, const MapStep::ConstPtr& /*step*/) {
    const ros::Time& stamp = pose->header.stamp;
    // A re-sent step (lockstep watchdog) gets the same answer again; an older one is dropped.
    if (!ring_.Admit(stamp)) return;
    ring_.Answer(stamp);
    const Vec2 robot = ros_conv::ToEigen(pose->pose.pose.position);
    if (!map_ || !ros_conv::AllFinite(robot.x(), robot.y())) {
      Publish(stamp);  // nothing to decide on yet: re-emit "no goal"
      return;
    }
    last_ = state_->Step(stamp.toSec(), *map_, robot, beacons_);
    if (last_.selection_ran && !last_.selection.ok()) {
      NODELET_DEBUG("exploration: selection %s", exploration::ToString(last_.selection.status));
    }
    if (last_.phase == exploration::ExplorationPhase::kStopped && !stop_logged_) {
      stop_logged_ = true;
      NODELET_INFO("exploration: stopped at t = %.1f s: %s", stamp.toSec(),
                   ros_conv::DescribeStop(last_, *state_).c_str());
    }
    Publish(stamp);
    if (last_.selection_ran && config_.publish_layers && map_) {
      ros_conv::PublishSelectorLayers(state_->selector(), *map_, config_.map_frame, stamp,
                                      layer_pubs_);
    }
  }

  // The step's answer, kept for a re-send: the goal, then the status.
  void Publish(const ros::Time& stamp) {
    const std::string& frame = config_.map_frame;
    ring_.Publish(stamp, goal_pub_, ros_conv::MakeGoalMsg(stamp, frame, last_));
    ring_.Publish(stamp, status_pub_,
                  ros_conv::MakeExplorationStatus(stamp, frame, last_, *state_, known_fraction_,
                                                  map_ ? map_->NormalizedEntropy() : 1.0));
  }

  ros_params::ExplorationNodeConfig config_;
  std::unique_ptr<exploration::ExplorationState> state_;
  std::optional<mapping::OccupancyGrid> map_;
  std::vector<Vec2> beacons_;
  exploration::ExplorationStep last_;
  ros::Publisher goal_pub_, status_pub_;
  std::vector<ros::Publisher> layer_pubs_;
  ros::Subscriber map_sub_, beacons_sub_, planner_sub_;
  std::uint32_t planner_failures_ = 0;
  message_filters::Subscriber<PoseMsg> pose_sub_;
  message_filters::Subscriber<MapStep> step_sub_;
  std::unique_ptr<message_filters::TimeSynchronizer<PoseMsg, MapStep>> sync_;
  std::vector<ros::ServiceServer> services_;
  ros_ring::StepRing ring_;
  bool stop_logged_ = false;
  unsigned rejected_maps_ = 0;
  double known_fraction_ = 0.0;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::ExplorationNodelet, nodelet::Nodelet)
