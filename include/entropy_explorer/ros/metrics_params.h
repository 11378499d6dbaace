#pragma once

#include <ros/node_handle.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "entropy_explorer/core/metrics/run_metrics.h"
#include "entropy_explorer/core/metrics/run_session.h"
#include "entropy_explorer/core/sim/fault_schedule.h"

namespace entropy_explorer::ros_params {

/// Everything the metrics nodelet is configured with (private parameters, SI units).
struct MetricsNodeConfig {
  std::string world_file;  ///< ~world_file, required: true beacons, reachable raster
  /// ~faults_file: the simulator's fault schedule (empty = none); each fault's recovery is
  /// reported in the results.
  std::string faults_file;
  double start_time_s = 1.0;  ///< ~start_time_s: the simulator's stamp of step 0
  int queue_size = 2000;      ///< ~queue_size of every subscription (off the ring)
  /// The run's evaluation: ~seed (echoed into the results), ~results (JSON path; empty = write
  /// none), ~robot_radius_m (clearance of the reachable cells), ~beacon_association_radius_m,
  /// ~split_step, ~max_sim_time_s (the simulator's limit, for the "max_sim_time" stop reason),
  /// ~dt_s (the simulator's step: stamp -> step), ~publish_every_n_steps (`metrics` on steps
  /// k % n == 0), ~shutdown_on_stop (write and end the launch on a stop) and ~config (a
  /// dictionary echoed as "config" in the results, e.g. variant names; values may be strings,
  /// numbers or booleans and are written as strings). The faults come from ~faults_file.
  metrics::RunSessionConfig session;

  ValidationErrors Validate() const;
};

/// Reads the metrics nodelet's private parameters; throws ConfigError listing every problem.
MetricsNodeConfig LoadMetricsNodeConfig(const ros::NodeHandle& pnh);

/// Loads the metrics nodelet's parameters into `*config` (LoadMetricsNodeConfig), then the
/// world of ~world_file and the faults of ~faults_file (checked against it), and returns the
/// run's session over them. Throws with a readable reason when any of them fails to load.
std::unique_ptr<metrics::RunSession> LoadRunSession(const ros::NodeHandle& pnh,
                                                    MetricsNodeConfig* config);

/// The faults of `schedule` as the results report them, in file order: kind name and window
/// (a kidnap's start_s = end_s = at_s).
std::vector<metrics::FaultWindow> ToFaultWindows(const sim::FaultSchedule& schedule);

}  // namespace entropy_explorer::ros_params
