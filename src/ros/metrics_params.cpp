#include "entropy_explorer/ros/metrics_params.h"

#include <XmlRpcValue.h>

#include <cmath>
#include <sstream>
#include <utility>

#include "entropy_explorer/ros/params.h"
#include "entropy_explorer/ros/simulator_params.h"

namespace entropy_explorer::ros_params {
namespace {

// A scalar parameter value as text; false for lists and dictionaries.
bool ScalarText(XmlRpc::XmlRpcValue& v, std::string* out) {
  std::ostringstream os;
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      *out = static_cast<std::string&>(v);
      return true;
    case XmlRpc::XmlRpcValue::TypeBoolean:
      *out = static_cast<bool>(v) ? "true" : "false";
      return true;
    case XmlRpc::XmlRpcValue::TypeInt:
      *out = std::to_string(static_cast<int>(v));
      return true;
    case XmlRpc::XmlRpcValue::TypeDouble:
      os << static_cast<double>(v);
      *out = os.str();
      return true;
    default:
      return false;
  }
}

void ReadConfigDictionary(const ros::NodeHandle& pnh, std::map<std::string, std::string>* config,
                          ValidationErrors* errors) {
  XmlRpc::XmlRpcValue dict;
  if (!pnh.getParam("config", dict)) return;
  const std::string full = pnh.resolveName("config");
  if (dict.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    errors->push_back("parameter '" + full + "' must be a dictionary of names to strings");
    return;
  }
  for (auto& [key, value] : dict) {
    std::string text;
    if (!ScalarText(value, &text)) {
      errors->push_back("parameter '" + full + "/" + key + "' must be a string, number or boolean");
      continue;
    }
    (*config)[key] = text;
  }
}

}  // namespace

ValidationErrors MetricsNodeConfig::Validate() const {
  ValidationErrors e = session.Validate();
  if (world_file.empty()) e.push_back("world_file is required (path to the run's world YAML)");
  if (!std::isfinite(start_time_s) || start_time_s < 0.0) {
    e.push_back("start_time_s must be finite and >= 0, got " + std::to_string(start_time_s));
  }
  if (queue_size < 1) e.push_back("queue_size must be >= 1, got " + std::to_string(queue_size));
  return e;
}

MetricsNodeConfig LoadMetricsNodeConfig(const ros::NodeHandle& pnh) {
  MetricsNodeConfig c;
  metrics::RunSessionConfig& s = c.session;
  ValidationErrors e;
  Read(pnh, "world_file", &c.world_file, &e);
  Read(pnh, "faults_file", &c.faults_file, &e);
  Read(pnh, "seed", &s.seed, &e);
  Read(pnh, "results", &s.results_path, &e);
  Read(pnh, "robot_radius_m", &s.robot_radius_m, &e);
  Read(pnh, "beacon_association_radius_m", &s.run.beacon_association_radius_m, &e);
  int split_step = static_cast<int>(s.run.split_step);
  Read(pnh, "split_step", &split_step, &e);
  s.run.split_step = split_step;
  Read(pnh, "max_sim_time_s", &s.run.max_sim_time_s, &e);
  Read(pnh, "dt_s", &s.dt_s, &e);
  Read(pnh, "start_time_s", &c.start_time_s, &e);
  Read(pnh, "publish_every_n_steps", &s.publish_every_n_steps, &e);
  Read(pnh, "shutdown_on_stop", &s.end_on_stop, &e);
  Read(pnh, "queue_size", &c.queue_size, &e);
  ReadConfigDictionary(pnh, &s.config, &e);
  const ValidationErrors v = c.Validate();
  e.insert(e.end(), v.begin(), v.end());
  ThrowIfInvalid("metrics (" + pnh.getNamespace() + ")", e);
  return c;
}

std::unique_ptr<metrics::RunSession> LoadRunSession(const ros::NodeHandle& pnh,
                                                    MetricsNodeConfig* config) {
  *config = LoadMetricsNodeConfig(pnh);
  world::World world = LoadWorldOrThrow(config->world_file);
  config->session.run.faults =
      ToFaultWindows(LoadFaultsOrThrow(config->faults_file, world, config->session.robot_radius_m));
  return std::make_unique<metrics::RunSession>(std::move(world), config->session);
}

std::vector<metrics::FaultWindow> ToFaultWindows(const sim::FaultSchedule& schedule) {
  std::vector<metrics::FaultWindow> windows;
  for (const sim::Fault& f : schedule.faults()) {
    windows.push_back({sim::FaultKindName(f.kind), f.from_s, f.to_s});
  }
  return windows;
}

}  // namespace entropy_explorer::ros_params
