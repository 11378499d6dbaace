#pragma once

#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>

#include <string>

#include "entropy_explorer/MapStep.h"
#include "entropy_explorer/ros/map_builder.h"
#include "entropy_explorer/ros/mapping_conversions.h"
#include "entropy_explorer/ros/mapping_params.h"
#include "entropy_explorer/ros/step_ring.h"

namespace entropy_explorer::ros_mapping {

/// Integrates `scan` into `builder` at the laser's pose in the fixed frame at the scan's stamp
/// (looked up in `tf` through the base and mount frames): "" when integrated, else why the
/// scan was skipped. Adds the integration's wall time to `*integrate_ms`.
std::string IntegrateScan(const sensor_msgs::LaserScan& scan, const tf2_ros::Buffer& tf,
                          const ros_params::MappingNodeConfig& config, MapBuilder* builder,
                          double* integrate_ms);

/// What the mapping stage publishes per step, in this order: `map` and `map_entropy` (latched)
/// every publish_every_n_steps steps once there is a grid, `octomap/occupied_cells` every
/// markers_every_n_steps steps to subscribers, then `mapping/step`. The map goes out before
/// the step, so a stage woken by the step already has it; only the step is kept for a re-send.
class MapOutputs {
 public:
  /// Advertises the map topics on `nh`; Advertise the step last (AdvertiseStep) so that a
  /// listener that sees mapping/step knows the scans are subscribed.
  MapOutputs(ros::NodeHandle& nh, const ros_params::MappingNodeConfig& config);
  void AdvertiseStep(ros::NodeHandle& nh);

  /// Publishes step number `step` (0, 1, ...) at `stamp` with the scans counted so far.
  void Publish(const ros::Time& stamp, unsigned step, MapBuilder* builder, unsigned integrated,
               unsigned skipped, ros_ring::StepRing* ring);

 private:
  const ros_params::MappingNodeConfig& config_;
  ros_conv::OccupiedMarkerStyle marker_style_;
  ros::Publisher map_pub_, entropy_pub_, markers_pub_, step_pub_;
};

}  // namespace entropy_explorer::ros_mapping
