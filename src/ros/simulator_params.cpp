#include "entropy_explorer/ros/simulator_params.h"

#include <cmath>
#include <stdexcept>

#include "entropy_explorer/core/sim/fault_loader.h"
#include "entropy_explorer/core/world/world_loader.h"
#include "entropy_explorer/ros/params.h"

namespace entropy_explorer::ros_params {

ValidationErrors SimulatorNodeConfig::Validate() const {
  ValidationErrors errors = sim.Validate();
  for (const ValidationErrors& more : {step_listeners.Validate(), remote_subscribers.Validate()}) {
    errors.insert(errors.end(), more.begin(), more.end());
  }
  auto check = [&errors](bool ok, const std::string& message) {
    if (!ok) errors.push_back(message);
  };
  check(!world_file.empty(), "world_file is required (path to a world YAML, see README)");
  check(std::isfinite(real_time_factor) && real_time_factor >= 0.0,
        "real_time_factor must be >= 0 (0 = as fast as possible), got " +
            std::to_string(real_time_factor));
  check(std::isfinite(watchdog_timeout_s) && watchdog_timeout_s > 0.0,
        "watchdog_timeout_s must be > 0, got " + std::to_string(watchdog_timeout_s));
  check(watchdog_max_resends >= 0,
        "watchdog_max_resends must be >= 0, got " + std::to_string(watchdog_max_resends));
  check(std::isfinite(startup_timeout_s) && startup_timeout_s > 0.0,
        "startup_timeout_s must be > 0, got " + std::to_string(startup_timeout_s));
  check(std::isfinite(startup_settle_s) && startup_settle_s >= 0.0,
        "startup_settle_s must be >= 0, got " + std::to_string(startup_settle_s));
  check(min_status_subscribers >= 0,
        "min_status_subscribers must be >= 0, got " + std::to_string(min_status_subscribers));
  check(min_step_listeners >= 0,
        "min_step_listeners must be >= 0, got " + std::to_string(min_step_listeners));
  check(min_remote_subscribers >= 0,
        "min_remote_subscribers must be >= 0, got " + std::to_string(min_remote_subscribers));
  check(std::isfinite(max_sim_time_s) && max_sim_time_s >= 0.0,
        "max_sim_time_s must be >= 0 (0 = no limit), got " + std::to_string(max_sim_time_s));
  check(std::isfinite(start_time_s) && start_time_s > 0.0,
        "start_time_s must be > 0, got " + std::to_string(start_time_s));
  check(std::isfinite(command_timeout_s) && command_timeout_s > 0.0,
        "command_timeout_s must be > 0, got " + std::to_string(command_timeout_s));
  for (const std::string* f : {&map_frame, &odom_frame, &base_frame, &truth_frame}) {
    check(!f->empty(), "frame names must not be empty");
  }
  return errors;
}

sim::LockstepConfig LockstepConfigOf(const SimulatorNodeConfig& config) {
  sim::LockstepConfig gate;
  gate.lockstep = config.lockstep;
  gate.dt_s = config.sim.dt_s;
  gate.real_time_factor = config.real_time_factor;
  gate.watchdog_timeout_s = config.watchdog_timeout_s;
  gate.watchdog_max_resends = config.watchdog_max_resends;
  return gate;
}

SimulatorNodeConfig LoadSimulatorNodeConfig(const ros::NodeHandle& pnh) {
  SimulatorNodeConfig c;
  ValidationErrors e;
  Read(pnh, "world_file", &c.world_file, &e);
  Read(pnh, "faults_file", &c.faults_file, &e);
  Read(pnh, "seed", &c.sim.seed, &e);
  Read(pnh, "dt_s", &c.sim.dt_s, &e);
  Read(pnh, "control_noise_std_mps", &c.sim.control_noise_std_mps, &e);
  Read(pnh, "robot_radius_m", &c.sim.robot_radius_m, &e);
  Read(pnh, "max_command_speed_mps", &c.sim.max_command_speed_mps, &e);
  Read(pnh, "lidar/num_rays", &c.sim.lidar.num_rays, &e);
  Read(pnh, "lidar/min_range_m", &c.sim.lidar.min_range_m, &e);
  Read(pnh, "lidar/max_range_m", &c.sim.lidar.max_range_m, &e);
  Read(pnh, "lidar/range_noise_std_m", &c.sim.lidar.range_noise_std_m, &e);
  Read(pnh, "camera/range_m", &c.sim.camera.range_m, &e);
  Read(pnh, "camera/noise_std_m", &c.sim.camera.noise_std_m, &e);
  Read(pnh, "real_time_factor", &c.real_time_factor, &e);
  Read(pnh, "lockstep", &c.lockstep, &e);
  Read(pnh, "watchdog_timeout_s", &c.watchdog_timeout_s, &e);
  Read(pnh, "watchdog_max_resends", &c.watchdog_max_resends, &e);
  Read(pnh, "startup_timeout_s", &c.startup_timeout_s, &e);
  Read(pnh, "min_status_subscribers", &c.min_status_subscribers, &e);
  Read(pnh, "min_step_listeners", &c.min_step_listeners, &e);
  Read(pnh, "step_listeners/max_lag_steps", &c.step_listeners.max_lag_steps, &e);
  Read(pnh, "step_listeners/timeout_s", &c.step_listeners.timeout_s, &e);
  Read(pnh, "min_remote_subscribers", &c.min_remote_subscribers, &e);
  Read(pnh, "remote_subscribers/pace", &c.remote_subscribers.pace, &e);
  Read(pnh, "remote_subscribers/max_lag_messages", &c.remote_subscribers.max_lag_messages, &e);
  Read(pnh, "remote_subscribers/timeout_s", &c.remote_subscribers.timeout_s, &e);
  Read(pnh, "startup_settle_s", &c.startup_settle_s, &e);
  Read(pnh, "max_sim_time_s", &c.max_sim_time_s, &e);
  Read(pnh, "shutdown_at_end", &c.shutdown_at_end, &e);
  Read(pnh, "start_time_s", &c.start_time_s, &e);
  Read(pnh, "command_timeout_s", &c.command_timeout_s, &e);
  Read(pnh, "publish_map_to_odom", &c.publish_map_to_odom, &e);
  Read(pnh, "map_frame", &c.map_frame, &e);
  Read(pnh, "odom_frame", &c.odom_frame, &e);
  Read(pnh, "base_frame", &c.base_frame, &e);
  Read(pnh, "truth_frame", &c.truth_frame, &e);
  // The lidar's increment follows its ray count unless given explicitly.
  c.sim.lidar.angle_increment_rad = 0.0;
  const ValidationErrors v = c.Validate();
  e.insert(e.end(), v.begin(), v.end());
  ThrowIfInvalid("simulator (" + pnh.getNamespace() + ")", e);
  return c;
}

world::World LoadWorldOrThrow(const std::string& path) {
  world::WorldLoadResult r = world::LoadWorldFile(path);
  if (!r.ok() || !r.world) {
    ThrowIfInvalid("world", r.errors.empty() ? ValidationErrors{path + ": could not be loaded"}
                                             : r.errors);
  }
  return *r.world;
}

sim::FaultSchedule LoadFaultsOrThrow(const std::string& path, const world::World& world,
                                     double robot_radius_m) {
  if (path.empty()) return {};
  try {
    return sim::LoadFaultFile(path, world, robot_radius_m);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
}

}  // namespace entropy_explorer::ros_params
