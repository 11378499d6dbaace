#include "entropy_explorer/core/slam2d/slam_params.h"

#include <yaml-cpp/yaml.h>

#include <map>
#include <variant>

#include "entropy_explorer/core/common/yaml_node.h"

namespace entropy_explorer::slam2d {
namespace {

using Target = std::variant<double*, int*, bool*>;

/// Every settable field of Slam2dConfig by its dotted key.
std::map<std::string, Target> Fields(Slam2dConfig* c) {
  std::map<std::string, Target> f = {
      {"resolution_m", &c->resolution_m},
      {"max_range_m", &c->max_range_m},
      {"node_distance_m", &c->node_distance_m},
      {"node_angle_rad", &c->node_angle_rad},
      {"node_interval_s", &c->node_interval_s},
      {"nodes_per_submap", &c->nodes_per_submap},
      {"no_return_clears", &c->no_return_clears},
      {"match_every_scan", &c->match_every_scan},
      {"local_min_score", &c->local_min_score},
      {"loop_every_nodes", &c->loop_every_nodes},
      {"loop_search_distance_m", &c->loop_search_distance_m},
      {"loop_min_score", &c->loop_min_score},
      {"loop_skip_nodes", &c->loop_skip_nodes},
      {"branch_and_bound_depth", &c->branch_and_bound_depth},
      {"local_sigma_m", &c->local_sigma_m},
      {"local_sigma_rad", &c->local_sigma_rad},
      {"loop_sigma_m", &c->loop_sigma_m},
      {"loop_sigma_rad", &c->loop_sigma_rad},
      {"odometry_sigma_m", &c->odometry_sigma_m},
      {"odometry_sigma_rad", &c->odometry_sigma_rad},
      {"huber_scale", &c->huber_scale},
      {"optimize_every_nodes", &c->optimize_every_nodes},
      {"optimize_iterations", &c->optimize_iterations},
      {"final_iterations", &c->final_iterations},
      {"field.sigma_hit_m", &c->field.sigma_hit_m},
      {"field.z_hit", &c->field.z_hit},
      {"field.z_rand", &c->field.z_rand},
      {"field.max_distance_m", &c->field.max_distance_m},
      {"field.occupied_log_odds", &c->field.occupied_log_odds},
      {"field.known_log_odds", &c->field.known_log_odds},
      {"field.unknown_distance_m", &c->field.unknown_distance_m},
      {"field.min_obstacle_cells", &c->field.min_obstacle_cells},
      {"grid.l_free", &c->grid.l_free},
      {"grid.l_occ", &c->grid.l_occ},
      {"grid.l_min", &c->grid.l_min},
      {"grid.l_max", &c->grid.l_max},
      {"refine.translation_weight", &c->refine.translation_weight},
      {"refine.rotation_weight", &c->refine.rotation_weight},
      {"refine.max_iterations", &c->refine.max_iterations},
  };
  for (const auto& [name, w] : {std::pair<std::string, SearchWindow*>{"local_window", &c->local_window},
                                {"loop_window", &c->loop_window}}) {
    f[name + ".linear_m"] = &w->linear_m;
    f[name + ".angular_rad"] = &w->angular_rad;
    f[name + ".angular_step_rad"] = &w->angular_step_rad;
    f[name + ".translation_penalty"] = &w->translation_penalty;
    f[name + ".rotation_penalty"] = &w->rotation_penalty;
  }
  return f;
}

/// Stores scalar `node` into `target`, or says why not.
std::string Store(const YAML::Node& node, const Target& target) {
  if (!node.IsScalar()) return std::string("expected a scalar, got ") + YamlTypeName(node);
  try {
    if (auto* d = std::get_if<double*>(&target)) {
      **d = node.as<double>();
    } else if (auto* i = std::get_if<int*>(&target)) {
      **i = node.as<int>();
    } else {
      *std::get<bool*>(target) = node.as<bool>();
    }
  } catch (const YAML::Exception&) {
    const char* kind = std::holds_alternative<double*>(target)  ? "a number"
                       : std::holds_alternative<int*>(target) ? "an integer"
                                                                : "true or false";
    return "expected " + std::string(kind) + ", got '" + node.Scalar() + "'";
  }
  return "";
}

void Walk(const YAML::Node& map, const std::string& prefix,
          const std::map<std::string, Target>& fields, ValidationErrors* errors) {
  for (const auto& entry : map) {
    const std::string key = prefix + entry.first.as<std::string>();
    const auto it = fields.find(key);
    if (it != fields.end()) {
      const std::string problem = Store(entry.second, it->second);
      if (!problem.empty()) errors->push_back("slam2d." + key + ": " + problem);
    } else if (entry.second.IsMap()) {
      Walk(entry.second, key + ".", fields, errors);
    } else {
      errors->push_back("slam2d." + key + ": unknown key");
    }
  }
}

}  // namespace

std::map<std::string, std::string> Slam2dParamValues(const Slam2dConfig& config) {
  Slam2dConfig copy = config;
  std::map<std::string, std::string> out;
  for (const auto& [key, target] : Fields(&copy)) {
    YAML::Node n;
    if (auto* d = std::get_if<double*>(&target)) {
      n = **d;
    } else if (auto* i = std::get_if<int*>(&target)) {
      n = **i;
    } else {
      n = *std::get<bool*>(target);
    }
    out["slam2d." + key] = n.as<std::string>();
  }
  return out;
}

ValidationErrors LoadSlam2dParams(const std::string& path, Slam2dConfig* config) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return {path + ": cannot be read"};
  } catch (const YAML::Exception& e) {
    return {path + ": not YAML: " + e.what()};
  }
  if (!root.IsMap() || !root["slam2d"] || !root["slam2d"].IsMap()) {
    return {path + ": expected a map under the key 'slam2d'"};
  }
  Slam2dConfig loaded = *config;
  ValidationErrors errors;
  Walk(root["slam2d"], "", Fields(&loaded), &errors);
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (key != "slam2d") errors.push_back(key + ": unknown key");
  }
  if (!errors.empty()) {
    for (std::string& e : errors) e = path + ": " + e;
    return errors;
  }
  for (const std::string& e : loaded.Validate()) errors.push_back(path + ": " + e);
  if (errors.empty()) *config = loaded;
  return errors;
}

}  // namespace entropy_explorer::slam2d
