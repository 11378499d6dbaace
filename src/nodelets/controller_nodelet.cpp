// Controller nodelet: the last stage of the step ring. ExactTime-syncs `pose` + `plan` (+
// `localization/status` with ~recovery_hold/enabled, + `scan` for the scan guard) per step, hands the plan to the PD or
// open-loop controller when its content changes (control::PathFollower), guards PD commands
// against the latest `map` and the step's `scan` and answers the simulator with `cmd_vel_stamped` (stamp t_k) +
// `cmd_vel` + `controller/status`; zero without a plan and while the localization recovers
// (control::RecoveryHold).
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <sensor_msgs/LaserScan.h>
#include <ros/ros.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "entropy_explorer/LocalizationStatus.h"
#include "entropy_explorer/core/control/path_follower.h"
#include "entropy_explorer/core/control/recovery_hold.h"
#include "entropy_explorer/ros/controller_inputs.h"
#include "entropy_explorer/ros/controller_messages.h"
#include "entropy_explorer/ros/controller_params.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/localization_conversions.h"
#include "entropy_explorer/ros/planning_conversions.h"
#include "entropy_explorer/ros/step_ring.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer {

class ControllerNodelet : public nodelet::Nodelet {
  using Pose = ros_ctrl::StepInputs::Pose;
  using Plan = ros_ctrl::StepInputs::Plan;
  using Status = ros_ctrl::StepInputs::Status;
  using Scan = ros_ctrl::StepInputs::Scan;

 public:
  ~ControllerNodelet() override {
    if (follower_) LogGuardStats();
  }

 private:
  // Steps between two log lines of the guard's counts (50 s at dt = 0.1 s).
  static constexpr std::uint64_t kGuardLogEverySteps = 500;

  void LogGuardStats() {
    NODELET_INFO("controller: t = %.1f s, %s", ring_.last().toSec(),
                 ros_conv::GuardStatsLine(follower_->guard_stats()).c_str());
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      config_ = ros_params::LoadControllerNodeConfig(getPrivateNodeHandle());
      follower_ = std::make_unique<control::PathFollower>(config_.follower);
      hold_ = std::make_unique<control::RecoveryHold>(config_.recovery_hold);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", ros_topics::kPerStepQueue);
    cmd_stamped_pub_ =
        nh.advertise<geometry_msgs::TwistStamped>("cmd_vel_stamped", ros_topics::kPerStepQueue);
    status_pub_ = nh.advertise<ControllerStatus>("controller/status", ros_topics::kPerStepQueue);
    map_sub_ = nh.subscribe("map", 1, &ControllerNodelet::OnMap, this);
    const bool with_scan = ScanGuarded();
    inputs_ = std::make_unique<ros_ctrl::StepInputs>(
        nh, config_.recovery_hold.enabled, with_scan, config_.sync_queue_size,
        [this](const auto& pose, const auto& plan, const auto& status, const auto& scan) {
          OnStep(pose, plan, status.get(), scan.get());
        });
    const control::SafetyConfig& s = config_.follower.safety;
    NODELET_INFO(
        "controller: %s, advance %s, safety %s (clearance %.2f-%.2f m, guard %d steps), "
        "scan guard %s, hold while recovering %s (at most %.1f s)",
        config_.controller.c_str(), control::ToString(config_.follower.pd.advance),
        s.enabled ? "on" : "off", s.slow_clearance_m, s.full_speed_clearance_m,
        s.guard_horizon_steps, with_scan ? "on" : "off",
        config_.recovery_hold.enabled ? "on" : "off", config_.recovery_hold.max_hold_s);
  }

  void OnMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    const std::string problem = ros_conv::OccupancyGridProblem(*msg, config_.map_frame);
    if (!problem.empty()) {
      Reject("map refused: " + problem);
      return;
    }
    ros_conv::FromOccupancyGridMsg(*msg, &info_, &probability_, &known_);
    if (!follower_->SetMap(info_, probability_, known_)) Reject("map refused: sizes differ");
  }

  // The scan guard runs (and the scan is synced) for the PD controller with safety on.
  bool ScanGuarded() const {
    return config_.follower.controller == control::ControllerType::kPd &&
           config_.follower.safety.enabled && config_.follower.scan_guard.enabled;
  }

  // `status`: the step's localization/status (null without the recovery hold); `scan`: the
  // step's LiDAR scan (null without the scan guard).
  void OnStep(const Pose::ConstPtr& pose, const Plan::ConstPtr& plan, const Status* status,
              const Scan* scan) {
    const ros::Time stamp = pose->header.stamp;
    // A re-sent step (lockstep watchdog) gets the same answer again; an older one is dropped.
    if (!ring_.Admit(stamp)) return;
    const double dt = ring_.Answer(stamp, config_.first_step_dt_s);

    const std::optional<std::vector<Vec2>> path = ros_conv::FromPathMsg(*plan);
    if (!path || plan->header.frame_id != config_.map_frame) {
      Reject("plan refused (frame '" + plan->header.frame_id + "', poses must be finite in '" +
             config_.map_frame + "'); following the previous plan");
    } else if (follower_->UpdatePath(*path)) {
      NODELET_DEBUG("controller: new plan with %zu poses at t = %.1f s", path->size(),
                    stamp.toSec());
    }
    if (scan) UseScan(*scan);
    const Vec2 position = ros_conv::ToEigen(pose->pose.pose.position);
    Vec2 u = Vec2::Zero();
    if (pose->header.frame_id != config_.map_frame || !position.allFinite()) {
      Reject("pose refused (frame '" + pose->header.frame_id + "', must be finite in '" +
             config_.map_frame + "'); commanding zero");
    } else if (!Held(status, dt)) {
      u = follower_->Compute(position, dt);
    }
    ros_conv::PublishCommand(stamp, config_.base_frame, u, cmd_stamped_pub_, cmd_pub_, &ring_);
    status_pub_.publish(ros_conv::MakeControllerStatus(stamp, config_.map_frame, *follower_,
                                                       rejected_, status ? hold_.get() : nullptr));
    if (++steps_ % kGuardLogEverySteps == 0) LogGuardStats();
  }

  // Hands the step's scan to the scan guard; a refused scan leaves this step guarded by the map
  // alone.
  void UseScan(const Scan& scan) {
    mapping::ScanView view;  // points into `scan`, used within this call
    const std::string problem = ros_conv::ScanForLocalizer(scan, config_.base_frame, &view);
    if (problem.empty() && follower_->SetScan(view)) return;
    follower_->ClearScan();
    Reject("scan refused (" + (problem.empty() ? std::string("geometry not finite") : problem) +
           "); this step is guarded by the map alone");
  }

  // True when this step's command must be zero: the localization recovers (RecoveryHold). The
  // first step that drives again after a hold restarts the follower's derivative and idle point.
  bool Held(const Status* status, double dt) {
    if (!status) return false;
    const bool was_holding = hold_->holding();
    const bool held = hold_->Step(status->tracking_state == "recovering",
                                  status->tracking_state == "tracking", dt);
    if (held && !was_holding) {
      NODELET_INFO("controller: localization recovering at t = %.1f s: holding still",
                   status->header.stamp.toSec());
    }
    if (!held && was_holding) {
      follower_->Resume();
      NODELET_INFO("controller: driving again at t = %.1f s (%s, %.1f s held)",
                   status->header.stamp.toSec(), status->tracking_state.c_str(),
                   hold_->episode_held_s());
    }
    return held;
  }

  void Reject(const std::string& why) {
    ++rejected_;
    NODELET_WARN_THROTTLE(1.0, "controller: %s (%u rejected so far)", why.c_str(), rejected_);
  }

  ros_params::ControllerNodeConfig config_;
  std::unique_ptr<control::PathFollower> follower_;
  std::unique_ptr<control::RecoveryHold> hold_;
  ros::Publisher cmd_pub_, cmd_stamped_pub_, status_pub_;
  ros::Subscriber map_sub_;
  GridInfo info_;
  std::vector<float> probability_;
  std::vector<std::uint8_t> known_;
  std::unique_ptr<ros_ctrl::StepInputs> inputs_;
  ros_ring::StepRing ring_;
  unsigned rejected_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::ControllerNodelet, nodelet::Nodelet)
