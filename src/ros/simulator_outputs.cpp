#include "entropy_explorer/ros/simulator_outputs.h"

#include <visualization_msgs/MarkerArray.h>

#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/simulator_messages.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer::ros_msgs {

std::unique_ptr<SimulatorStepMessages> MakeSimulatorStepMessages(
    const ros::Time& stamp, const ros_params::SimulatorNodeConfig& config, sim::Simulator* sim,
    const Vec2& last_command, std::vector<float>* ranges, std::vector<Vec2>* observed) {
  auto m = std::make_unique<SimulatorStepMessages>();
  m->step = sim->step();
  rosgraph_msgs::ClockPtr clock(new rosgraph_msgs::Clock);
  clock->clock = stamp;
  m->clock = clock;
  m->tf = MakeSimulatorTf(stamp, config, *sim);
  m->odom = boost::make_shared<nav_msgs::Odometry>(
      ros_conv::MakeOdometry(stamp, config.odom_frame, config.base_frame, sim->odom_position(),
                             last_command, Mat2::Zero()));
  m->truth = boost::make_shared<nav_msgs::Odometry>(
      ros_conv::MakeOdometry(stamp, config.map_frame, config.truth_frame, sim->true_position(),
                             last_command, Mat2::Zero()));
  sim->Scan(ranges);
  m->scan = MakeLaserScan(stamp, config.base_frame, sim->lidar(), *ranges);
  sim->ObserveBeacons(observed);
  m->beacons =
      MakeBeaconObservations(stamp, config.base_frame, *observed, sim->camera_covariance());
  return m;
}

SimulatorStatusPtr MakeSimulatorStatus(const ros::Time& stamp, const sim::Simulator& sim,
                                       const SimulatorCounts& counts,
                                       const sim::StepListeners& listeners) {
  SimulatorStatusPtr status(new SimulatorStatus);
  status->header.stamp = stamp;
  status->step = static_cast<std::uint64_t>(sim.step());
  status->collisions = sim.collisions();
  status->rejected_commands = counts.rejected_commands;
  status->watchdog_resends = counts.watchdog_resends;
  status->watchdog_advances = counts.watchdog_advances;
  status->path_length_m = sim.path_length_m();
  status->kidnaps = static_cast<std::uint32_t>(sim.kidnaps());
  status->step_listeners = static_cast<std::uint32_t>(listeners.size());
  status->step_listeners_dropped = listeners.dropped_total();
  status->remote_subscribers = counts.remote_subscribers;
  status->remote_subscribers_ignored = counts.remote_subscribers_ignored;
  status->remote_messages_dropped = counts.remote_messages_dropped;
  for (const std::size_t i : sim.active_faults()) {
    status->active_faults.push_back(sim::FaultKindName(sim.faults().faults()[i].kind));
    status->active_fault_indices.push_back(static_cast<std::uint32_t>(i));
  }
  return status;
}

SimulatorOutputs::SimulatorOutputs(ros::NodeHandle& nh, const world::World& world,
                                   const std::string& map_frame) {
  clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", ros_topics::kPerStepQueue);
  tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 1000);
  odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", ros_topics::kPerStepQueue);
  truth_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth", ros_topics::kPerStepQueue);
  scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", ros_topics::kPerStepQueue);
  beacons_pub_ = nh.advertise<BeaconObservations>("beacons/observed", ros_topics::kPerStepQueue);
  status_pub_ = nh.advertise<SimulatorStatus>("simulator/status", ros_topics::kPerStepQueue);
  world_pub_ = nh.advertise<visualization_msgs::MarkerArray>("world/markers", 1, true);
  world_pub_.publish(MakeWorldMarkers(world, map_frame));
}

void SimulatorOutputs::Publish(const SimulatorStepMessages& step,
                               const SimulatorStatusPtr& status) const {
  clock_pub_.publish(step.clock);
  tf_pub_.publish(step.tf);
  odom_pub_.publish(step.odom);
  truth_pub_.publish(step.truth);
  scan_pub_.publish(step.scan);
  beacons_pub_.publish(step.beacons);
  status_pub_.publish(status);
}

void SimulatorOutputs::PublishClock(const ros::Time& t) const {
  rosgraph_msgs::Clock clock;
  clock.clock = t;
  clock_pub_.publish(clock);
}

}  // namespace entropy_explorer::ros_msgs
