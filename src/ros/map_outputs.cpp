#include "entropy_explorer/ros/map_outputs.h"

#include <nav_msgs/OccupancyGrid.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>

#include "entropy_explorer/ros/mapping_conversions.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer::ros_mapping {

std::string IntegrateScan(const sensor_msgs::LaserScan& scan, const tf2_ros::Buffer& tf,
                          const ros_params::MappingNodeConfig& config, MapBuilder* builder,
                          double* integrate_ms) {
  std::string problem = ros_conv::LaserScanProblem(scan);
  if (!problem.empty()) return problem;
  const ros_conv::LaserPoseLookup pose =
      ros_conv::LookupLaserPose(tf, config.fixed_frame, config.base_frame, config.MountFrame(),
                                scan.header.frame_id, scan.header.stamp);
  if (!pose.pose) return pose.reason + ": " + pose.detail;
  const auto start = std::chrono::steady_clock::now();
  const IntegrateResult result =
      builder->Integrate(ros_conv::ToScanView(scan, *pose.pose, config.max_range_m));
  *integrate_ms +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result == IntegrateResult::kIntegrated ? "" : ToString(result);
}

MapOutputs::MapOutputs(ros::NodeHandle& nh, const ros_params::MappingNodeConfig& config)
    : config_(config) {
  marker_style_.height_colour = config.markers_height_colour;
  marker_style_.colour.r = config.marker_colour[0];
  marker_style_.colour.g = config.marker_colour[1];
  marker_style_.colour.b = config.marker_colour[2];
  marker_style_.colour.a = config.marker_colour[3];
  map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 5, true);
  entropy_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map_entropy", 5, true);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("octomap/occupied_cells", 1);
}

void MapOutputs::AdvertiseStep(ros::NodeHandle& nh) {
  step_pub_ = nh.advertise<MapStep>("mapping/step", ros_topics::kPerStepQueue);
}

void MapOutputs::Publish(const ros::Time& stamp, unsigned step, MapBuilder* builder,
                         unsigned integrated, unsigned skipped, ros_ring::StepRing* ring) {
  const std::string& frame = config_.fixed_frame;
  MapStep::Ptr msg(new MapStep);
  msg->map_published = builder->HasGrid() && step % config_.publish_every_n_steps == 0;
  if (msg->map_published) {
    nav_msgs::OccupancyGrid::Ptr map(new nav_msgs::OccupancyGrid);
    ros_conv::ToOccupancyGridMsg(*builder->grid(), frame, stamp, map.get());
    map_pub_.publish(map);
    nav_msgs::OccupancyGrid::Ptr entropy(new nav_msgs::OccupancyGrid);
    ros_conv::ToEntropyGridMsg(*builder->grid(), frame, stamp, entropy.get());
    entropy_pub_.publish(entropy);
  }
  if (builder->HasGrid() && step % config_.markers_every_n_steps == 0 &&
      markers_pub_.getNumSubscribers() > 0) {
    markers_pub_.publish(
        boost::make_shared<visualization_msgs::MarkerArray>(ros_conv::MakeOccupiedCellMarkers(
            builder->mirror()->OccupiedCellCentres(config_.marker_occupied_thresh),
            builder->grid()->info().resolution_m, frame, stamp, marker_style_)));
  }
  msg->header.stamp = stamp;
  msg->header.frame_id = frame;
  msg->scans_integrated = integrated;
  msg->scans_skipped = skipped;
  msg->normalized_entropy = builder->NormalizedEntropy();
  ring->Publish(stamp, step_pub_, msg);
}

}  // namespace entropy_explorer::ros_mapping
