#pragma once

#include <nav_msgs/Odometry.h>
#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/SimulatorStatus.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "entropy_explorer/core/sim/step_listeners.h"
#include "entropy_explorer/ros/simulator_params.h"

namespace entropy_explorer::ros_msgs {

/// One step's sensor messages, built once per step: a re-send (watchdog) publishes them again
/// as they were, since drawing the sensor noise again would move the noise streams on and
/// same-seed runs would differ after it.
struct SimulatorStepMessages {
  std::int64_t step = -1;
  rosgraph_msgs::ClockConstPtr clock;
  tf2_msgs::TFMessageConstPtr tf;
  nav_msgs::OdometryConstPtr odom, truth;
  sensor_msgs::LaserScanConstPtr scan;
  BeaconObservationsConstPtr beacons;
};

/// The simulator's messages for its current step at `stamp`: clock, tf, odometry and ground
/// truth (twist = `last_command`), a scan and the beacons in view. Draws the sensor noise;
/// `ranges` and `observed` are scratch buffers.
std::unique_ptr<SimulatorStepMessages> MakeSimulatorStepMessages(
    const ros::Time& stamp, const ros_params::SimulatorNodeConfig& config, sim::Simulator* sim,
    const Vec2& last_command, std::vector<float>* ranges, std::vector<Vec2>* observed);

/// What the simulator node counted of the commands it got and the watchdog's actions.
struct SimulatorCounts {
  unsigned rejected_commands = 0;
  unsigned watchdog_resends = 0;
  unsigned watchdog_advances = 0;
  unsigned remote_subscribers = 0;          // nodes outside the manager, on its own topics
  unsigned remote_subscribers_ignored = 0;  // ignored after holding for remote_subscribers/timeout_s
  std::uint64_t remote_messages_dropped = 0;
};

/// simulator/status for the current step: collisions, path length, kidnaps, active faults,
/// the node's counts and the step listeners.
SimulatorStatusPtr MakeSimulatorStatus(const ros::Time& stamp, const sim::Simulator& sim,
                                       const SimulatorCounts& counts,
                                       const sim::StepListeners& listeners);

/// The simulator's publishers: /clock, /tf, odom, ground_truth, scan, beacons/observed and
/// simulator/status per step, and world/markers latched once.
class SimulatorOutputs {
 public:
  /// Advertises every topic on `nh` and publishes the world's markers.
  SimulatorOutputs(ros::NodeHandle& nh, const world::World& world, const std::string& map_frame);
  /// A step in the ring's order: clock, tf, odom, ground_truth, scan, beacons, then the status
  /// (the last message of a step).
  void Publish(const SimulatorStepMessages& step, const SimulatorStatusPtr& status) const;
  std::uint32_t status_subscribers() const { return status_pub_.getNumSubscribers(); }
  /// /clock alone (before step 0, for nodes on sim time that wait for a valid time).
  void PublishClock(const ros::Time& t) const;

 private:
  ros::Publisher clock_pub_, tf_pub_, odom_pub_, truth_pub_, scan_pub_, beacons_pub_, status_pub_;
  ros::Publisher world_pub_;
};

}  // namespace entropy_explorer::ros_msgs
