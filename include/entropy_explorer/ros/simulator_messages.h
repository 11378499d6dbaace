#pragma once

#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdint>
#include <string>
#include <vector>

#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/core/sim/lidar_model.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "entropy_explorer/ros/simulator_params.h"

namespace entropy_explorer::ros_msgs {

/// Maps step numbers to stamps and back in integer nanoseconds: step k is at
/// start + k * dt, so every stage of the step ring computes identical stamps.
class StepClock {
 public:
  StepClock() = default;
  StepClock(double start_time_s, double dt_s);
  ros::Time StampOf(std::int64_t step) const;
  /// The step whose stamp is exactly `stamp`, or -2 when none is.
  std::int64_t StepOf(const ros::Time& stamp) const;
  /// The newest step stamped at or before `stamp`; -1 before step 0.
  std::int64_t StepAtOrBefore(const ros::Time& stamp) const;

 private:
  std::int64_t start_ns_ = 1000000000;
  std::int64_t dt_ns_ = 100000000;
};

/// odom -> base_link (naive odometry), map -> base_link_truth, and map -> odom (identity) when
/// configured, as one tf message.
tf2_msgs::TFMessagePtr MakeSimulatorTf(const ros::Time& stamp,
                                       const ros_params::SimulatorNodeConfig& config,
                                       const sim::Simulator& sim);

/// A 360-degree LaserScan in `frame` (REP 117: +Inf = no return, -Inf = closer than range_min).
sensor_msgs::LaserScanPtr MakeLaserScan(const ros::Time& stamp, const std::string& frame,
                                        const sim::LidarConfig& lidar,
                                        const std::vector<float>& ranges);

BeaconObservationsPtr MakeBeaconObservations(const ros::Time& stamp, const std::string& frame,
                                             const std::vector<Vec2>& relative, const Mat2& cov);

/// The true world for RViz: walls as a LINE_LIST ("walls") and true beacons as spheres
/// ("beacons_true"), in `frame`. Published latched once.
visualization_msgs::MarkerArrayPtr MakeWorldMarkers(const world::World& world,
                                                   const std::string& frame);

}  // namespace entropy_explorer::ros_msgs
