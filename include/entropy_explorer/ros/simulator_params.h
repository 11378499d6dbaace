#pragma once

#include <ros/node_handle.h>

#include <string>

#include "entropy_explorer/core/sim/fault_schedule.h"
#include "entropy_explorer/core/sim/lockstep_gate.h"
#include "entropy_explorer/core/sim/remote_subscribers.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "entropy_explorer/core/sim/step_listeners.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::ros_params {

/// Everything the simulator nodelet is configured with (private parameters, SI units).
struct SimulatorNodeConfig {
  std::string world_file;               // ~world_file, required
  std::string faults_file;              // ~faults_file: fault schedule YAML; "" = none
  sim::SimulatorConfig sim;             // ~dt_s, ~control_noise_std_mps, ~lidar/..., ~camera/..., ~seed
  double real_time_factor = 0.0;        // 1 = wall-clock pace, 5 = five times faster, 0 = unpaced
  bool lockstep = true;                 // advance only when the command for the step has arrived
  double watchdog_timeout_s = 0.5;      // wall seconds without a command before the watchdog acts
  int watchdog_max_resends = 20;        // re-sends of one step before it advances without a command
  double startup_timeout_s = 30.0;      // wall seconds to wait for a command publisher (lockstep)
  int min_status_subscribers = 0;       // wait for this many simulator/status subscribers (recorders)
  int min_step_listeners = 0;           // and for this many listeners acking on simulator/step_ack
  sim::StepListenerConfig step_listeners;  // ~step_listeners/max_lag_steps, ~step_listeners/timeout_s
  int min_remote_subscribers = 0;       // and for this many nodes outside the manager (rosbag record)
  sim::RemoteSubscriberConfig remote_subscribers;  // ~remote_subscribers/pace, max_lag_messages, timeout_s
  double startup_settle_s = 1.0;        // wall seconds between "pipeline ready" and step 0
  double max_sim_time_s = 0.0;          // stop stepping after this much sim time; 0 = no limit
  bool shutdown_at_end = false;         // shut the manager down at max_sim_time_s (ends the launch)
  double start_time_s = 1.0;            // sim time of step 0 (tf reads stamp 0 as "latest")
  double command_timeout_s = 0.5;       // free-running: sim seconds a command stays valid
  bool publish_map_to_odom = false;     // identity map -> odom, when no localization runs
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string truth_frame = "base_link_truth";

  ValidationErrors Validate() const;
};

/// Reads the simulator's private parameters; throws ConfigError listing every problem.
SimulatorNodeConfig LoadSimulatorNodeConfig(const ros::NodeHandle& pnh);

/// The lockstep gate's settings (lockstep, dt, pacing, watchdog) of a simulator node config.
sim::LockstepConfig LockstepConfigOf(const SimulatorNodeConfig& config);

/// Loads and validates the world file; throws ConfigError with every error the loader found.
world::World LoadWorldOrThrow(const std::string& path);

/// The fault schedule of `path` checked against `world` and `robot_radius_m` (sim::LoadFaultFile);
/// an empty schedule when `path` is empty. Throws ConfigError with every error the loader found,
/// each naming the file, the line, the entry and the key.
sim::FaultSchedule LoadFaultsOrThrow(const std::string& path, const world::World& world,
                                     double robot_radius_m);

}  // namespace entropy_explorer::ros_params
