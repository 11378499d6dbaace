#include "entropy_explorer/ros/localization_outputs.h"

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer::ros_loc {

LocalizationOutputs::LocalizationOutputs(ros::NodeHandle& nh,
                                         const ros_params::LocalizationNodeConfig& config)
    : config_(config),
      names_{config.map_frame, config.mode_name, config.sensors_name, config.MapperName()} {
  pose_pub_ =
      nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", ros_topics::kPerStepQueue);
  tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  map_pub_ = nh.advertise<BeaconMap>("beacons/map", ros_topics::kPerStepQueue);
  particles_pub_ = nh.advertise<geometry_msgs::PoseArray>("particles", 2);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("beacons/markers", 2);
  status_pub_ = nh.advertise<LocalizationStatus>("localization/status", ros_topics::kPerStepQueue);
}

void LocalizationOutputs::Publish(const ros::Time& stamp, std::uint32_t step,
                                  const localization::Localizer& localizer, const Vec2& map_to_odom,
                                  const ros_conv::LocalizationInputCounts& counts,
                                  ros_ring::StepRing* ring) {
  const std::string& map = config_.map_frame;
  const localization::BeaconSet beacons = localizer.Beacons();
  map_msg_ = ros_conv::MakeBeaconMap(stamp, map, beacons);
  ring->Publish(stamp, map_pub_, map_msg_);
  ring->Publish(
      stamp, pose_pub_,
      ros_conv::MakePoseWithCovariance(stamp, map, localizer.Mean(), localizer.Covariance()));
  tf2_msgs::TFMessagePtr tf(new tf2_msgs::TFMessage);
  tf->transforms.push_back(
      ros_conv::TranslationTransform(stamp, map, config_.odom_frame, map_to_odom));
  ring->Publish(stamp, tf_pub_, tf);
  if (step % config_.particles_every_n_steps == 0 && particles_pub_.getNumSubscribers() > 0) {
    particles_pub_.publish(ros_conv::MakeParticleArray(stamp, map, localizer.Particles()));
  }
  if (step % config_.markers_every_n_steps == 0 && markers_pub_.getNumSubscribers() > 0) {
    markers_pub_.publish(
        ros_conv::MakeBeaconMarkers(stamp, map, beacons, config_.markers_sigma_scale));
  }
  PublishStatus(stamp, localizer, counts);
}

void LocalizationOutputs::PublishStatus(const ros::Time& stamp,
                                        const localization::Localizer& localizer,
                                        const ros_conv::LocalizationInputCounts& counts) {
  status_pub_.publish(
      ros_conv::MakeLocalizationStatus(stamp, names_, localizer, *map_msg_, counts));
}

}  // namespace entropy_explorer::ros_loc
