// Localization nodelet: one step of the lockstep ring per odom + beacons/observed pair (SPEC
// section 5). Publishes, in this order: beacons/map, pose, tf map -> odom, then particles and
// beacons/markers every N steps, then localization/status.
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <vector>

#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/core/localization/localizer.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/localization_conversions.h"
#include "entropy_explorer/ros/localization_inputs.h"
#include "entropy_explorer/ros/localization_outputs.h"
#include "entropy_explorer/ros/localization_params.h"
#include "entropy_explorer/ros/step_ring.h"

namespace entropy_explorer {

class LocalizationNodelet : public nodelet::Nodelet {
 private:
  using Odometry = nav_msgs::Odometry;
  using Observations = BeaconObservations;
  using Scan = sensor_msgs::LaserScan;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      config_ = ros_params::LoadLocalizationNodeConfig(getPrivateNodeHandle());
      localizer_ = std::make_unique<localization::Localizer>(config_.localizer, config_.start);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    outputs_ = std::make_unique<ros_loc::LocalizationOutputs>(nh, config_);
    inputs_ = std::make_unique<ros_loc::StepInputs>(
        nh, ros_loc::StepExtraOf(config_), config_.sync_queue_size,
        [this](const auto& odom, const auto& obs, const auto& truth, const auto& scan) {
          OnStep(odom, obs, truth, scan);
        });
    NODELET_INFO(
        "localization: mode %s, sensors %s, beacon mapper %s, %d particles, start "
        "(%.2f, %.2f)",
        config_.mode_name.c_str(), config_.sensors_name.c_str(), config_.MapperName().c_str(),
        config_.localizer.slam.pf.num_particles, config_.start.x(), config_.start.y());
  }

  void OnStep(const Odometry::ConstPtr& odom, const Observations::ConstPtr& obs,
              const Odometry::ConstPtr& truth, const Scan::ConstPtr& scan) {
    const ros::Time stamp = odom->header.stamp;
    // A re-sent step (lockstep watchdog) gets the kept answer and a fresh status; an older one
    // is dropped.
    const auto drop = [&] {
      NODELET_WARN_THROTTLE(1.0,
                            "localization: dropped step at t = %.3f s older than %.3f s "
                            "(%u so far)",
                            stamp.toSec(), ring_.last().toSec(), ring_.stamps().old());
    };
    if (!ring_.Admit(
            stamp, [this] { outputs_->PublishStatus(ring_.last(), *localizer_, Counts()); }, drop))
      return;
    ring_.Answer(stamp);
    const std::uint32_t step = counts_.steps++;
    if (Localize(*odom, *obs, truth, scan)) map_to_odom_ = localizer_->Mean() - odom_position_;
    outputs_->Publish(stamp, step, *localizer_, map_to_odom_, Counts(), &ring_);
  }

  // One localizer step on the step's messages; false when they were refused (estimate kept).
  bool Localize(const Odometry& odom, const Observations& obs, const Odometry::ConstPtr& truth,
                const Scan::ConstPtr& scan) {
    Vec2 truth_position = Vec2::Zero();
    const bool odom_ok =
        ros_conv::ParseOdometryPosition(odom, config_.odom_frame, &odom_position_) &&
        (!truth || ros_conv::AllFinite(truth->pose.pose.position.x, truth->pose.pose.position.y));
    if (truth) truth_position = ros_conv::ToEigen(truth->pose.pose.position);
    const ros_conv::ObservationCheck check =
        ros_conv::ParseObservations(obs, config_.base_frame, &observations_, &camera_cov_);
    if (!odom_ok) {
      ++counts_.rejected_odometry;
      NODELET_WARN_THROTTLE(1.0, "localization: odometry not finite or not in '%s' (%u so far)",
                            config_.odom_frame.c_str(), counts_.rejected_odometry);
      return false;
    }
    if (check != ros_conv::ObservationCheck::kOk) {
      counts_.CountRejected(check);
      NODELET_WARN_THROTTLE(1.0,
                            "localization: beacons/observed rejected: %s (frame '%s', "
                            "expected '%s'); step predicts nothing, estimate kept",
                            ros_conv::ToString(check), obs.header.frame_id.c_str(),
                            config_.base_frame.c_str());
      return false;
    }
    if (observations_.empty()) ++counts_.empty_observation_steps;
    mapping::ScanView scan_view;  // points into `scan`, alive for this call
    const mapping::ScanView* view = nullptr;
    if (scan) {
      const std::string problem = ros_conv::ScanForLocalizer(*scan, config_.base_frame, &scan_view);
      if (problem.empty()) {
        view = &scan_view;
      } else {
        ++counts_.rejected_scans;
        NODELET_WARN_THROTTLE(1.0,
                              "localization: scan rejected: %s; step weighs without the "
                              "LiDAR (%u so far)",
                              problem.c_str(), counts_.rejected_scans);
      }
    }
    const localization::StepStatus status =
        localizer_->Step(odom_position_, observations_, camera_cov_, truth_position, view);
    if (status == localization::StepStatus::kOk) return true;
    ++counts_.rejected_odometry;
    NODELET_WARN_THROTTLE(1.0, "localization: step refused: %s", localization::ToString(status));
    return false;
  }

  const ros_conv::LocalizationInputCounts& Counts() {
    counts_.resent_steps = ring_.stamps().resent();
    counts_.old_stamps_dropped = ring_.stamps().old();
    return counts_;
  }

  ros_params::LocalizationNodeConfig config_;
  std::unique_ptr<localization::Localizer> localizer_;
  std::unique_ptr<ros_loc::LocalizationOutputs> outputs_;
  std::unique_ptr<ros_loc::StepInputs> inputs_;

  ros_ring::StepRing ring_;
  ros_conv::LocalizationInputCounts counts_;
  Vec2 map_to_odom_ = Vec2::Zero();
  Vec2 odom_position_ = Vec2::Zero();
  std::vector<Vec2> observations_;
  Mat2 camera_cov_ = Mat2::Identity();
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::LocalizationNodelet, nodelet::Nodelet)
