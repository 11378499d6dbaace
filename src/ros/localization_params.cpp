#include "entropy_explorer/ros/localization_params.h"

#include <XmlRpcValue.h>

#include <cmath>

#include "entropy_explorer/core/world/world_loader.h"
#include "entropy_explorer/ros/params.h"

namespace entropy_explorer::ros_params {
namespace {

using localization::ParticleFilterConfig;

bool ToDouble(const XmlRpc::XmlRpcValue& v, double* out) {
  auto& value = const_cast<XmlRpc::XmlRpcValue&>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    *out = static_cast<double>(value);
    return true;
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *out = static_cast<int>(value);
    return true;
  }
  return false;
}

// ~start: [x, y]. Returns true when the parameter is set (valid or not).
bool ReadStart(const ros::NodeHandle& pnh, Vec2* start, ValidationErrors* errors) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam("start", v)) return false;
  double x = 0.0, y = 0.0;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || v.size() != 2 || !ToDouble(v[0], &x) ||
      !ToDouble(v[1], &y) || !std::isfinite(x) || !std::isfinite(y)) {
    errors->push_back("parameter '" + pnh.resolveName("start") +
                      "' must be a pair of finite numbers [x, y] (metres, map frame)");
    return true;
  }
  *start = Vec2(x, y);
  return true;
}

// Beacon association: ~association (mahalanobis | radius) for the filter and the mapper, the
// mapper's gate ~association_gate_chi2 and the filter's ~filter_association_gate_chi2, and the
// mapper's tentative / merge settings.
void LoadAssociation(const ros::NodeHandle& pnh, LocalizationNodeConfig* c, ValidationErrors* e) {
  localization::SlamConfig& s = c->localizer.slam;
  Read(pnh, "association", &c->association_name, e);
  if (const auto a = localization::ParseAssociation(c->association_name)) {
    s.pf.association = *a;
    s.mapper.association = *a;
  }
  Read(pnh, "association_gate_chi2", &s.mapper.association_gate_chi2, e);
  Read(pnh, "filter_association_gate_chi2", &s.pf.association_gate_chi2, e);
  Read(pnh, "mapper/new_beacon_chi2", &s.mapper.new_beacon_chi2, e);
  Read(pnh, "mapper/confirm_observations", &s.mapper.confirm_observations, e);
  Read(pnh, "mapper/tentative_timeout_steps", &s.mapper.tentative_timeout_steps, e);
  Read(pnh, "mapper/merge_chi2", &s.mapper.merge_chi2, e);
}

}  // namespace

ValidationErrors LocalizationNodeConfig::Validate() const {
  ValidationErrors errors;
  auto check = [&errors](bool ok, const std::string& message) {
    if (!ok) errors.push_back(message);
  };
  check(localization::ParseLocalizationMode(mode_name).has_value(),
        "parameter 'mode' must be one of pf, odometry, ground_truth; got '" + mode_name + "'");
  check(localization::ParseBeaconMapperType(beacon_mapper_name).has_value(),
        "parameter 'beacon_mapper' must be one of kalman, particle, hybrid, fastslam; got '" +
            beacon_mapper_name + "'");
  check(localization::ParseSensors(sensors_name).has_value(),
        "parameter 'sensors' must be one of beacons, lidar, both; got '" + sensors_name + "'");
  check(localization::ParseAssociation(association_name).has_value(),
        "parameter 'association' must be one of mahalanobis, radius; got '" + association_name +
            "'");
  check(resample_name == "adaptive" || resample_name == "always",
        "parameter 'resample' must be one of adaptive, always; got '" + resample_name + "'");
  for (const std::string& e : localizer.Validate()) errors.push_back(e);
  check(has_start || !world_file.empty(),
        "the start is unknown: set 'world_file' (a world YAML) or 'start' [x, y]");
  check(start.allFinite(), "start must be finite");
  check(particles_every_n_steps >= 1,
        "particles_every_n_steps must be >= 1, got " + std::to_string(particles_every_n_steps));
  check(markers_every_n_steps >= 1,
        "markers_every_n_steps must be >= 1, got " + std::to_string(markers_every_n_steps));
  check(std::isfinite(markers_sigma_scale) && markers_sigma_scale > 0.0,
        "markers_sigma_scale must be > 0, got " + std::to_string(markers_sigma_scale));
  check(sync_queue_size >= 1,
        "sync_queue_size must be >= 1, got " + std::to_string(sync_queue_size));
  for (const std::string* f : {&map_frame, &odom_frame, &base_frame}) {
    check(!f->empty(), "frame names (map_frame, odom_frame, base_frame) must not be empty");
  }
  return errors;
}

bool LocalizationNodeConfig::UsesScan() const {
  const localization::SlamConfig& s = localizer.slam;
  return localizer.mode == localization::LocalizationMode::kParticleFilter &&
         s.sensors != localization::Sensors::kBeacons;
}

std::string LocalizationNodeConfig::MapperName() const {
  return localizer.mode == localization::LocalizationMode::kParticleFilter
             ? ToString(localizer.slam.mapper.type)
             : ToString(localization::BeaconMapperType::kKalman);
}

LocalizationNodeConfig LoadLocalizationNodeConfig(const ros::NodeHandle& pnh) {
  LocalizationNodeConfig c;
  localization::SlamConfig& s = c.localizer.slam;
  ValidationErrors e;
  Read(pnh, "mode", &c.mode_name, &e);
  Read(pnh, "beacon_mapper", &c.beacon_mapper_name, &e);
  if (const auto type = localization::ParseBeaconMapperType(c.beacon_mapper_name)) {
    s.mapper.type = *type;
  }
  std::uint64_t seed = 0;
  Read(pnh, "seed", &seed, &e);
  s.pf.seed = seed;
  s.mapper.seed = seed;
  Read(pnh, "num_particles", &s.pf.num_particles, &e);
  Read(pnh, "init_std_m", &s.pf.init_std_m, &e);
  Read(pnh, "process_noise_std_m", &s.pf.process_noise_std_m, &e);
  double radius = s.pf.association_radius_m;
  Read(pnh, "association_radius_m", &radius, &e);
  s.pf.association_radius_m = radius;
  s.mapper.association_radius_m = radius;
  LoadAssociation(pnh, &c, &e);
  Read(pnh, "resample", &c.resample_name, &e);
  s.pf.resample = c.resample_name == "always" ? ParticleFilterConfig::Resample::kAlways
                                              : ParticleFilterConfig::Resample::kAdaptive;
  Read(pnh, "resample_threshold", &s.pf.resample_threshold, &e);
  Read(pnh, "kld/enabled", &s.pf.kld.enabled, &e);
  Read(pnh, "kld/epsilon", &s.pf.kld.epsilon, &e);
  Read(pnh, "kld/z", &s.pf.kld.z, &e);
  Read(pnh, "kld/min_particles", &s.pf.kld.min_particles, &e);
  Read(pnh, "kld/max_particles", &s.pf.kld.max_particles, &e);
  Read(pnh, "kld/bin_size_m", &s.pf.kld.bin_size_m, &e);
  Read(pnh, "mapper/reservoir_size", &s.mapper.reservoir_size, &e);
  Read(pnh, "mapper/vote_fraction", &s.mapper.vote_fraction, &e);
  Read(pnh, "mapper/hybrid_switch_count", &s.mapper.hybrid_switch_count, &e);
  Read(pnh, "mapper/fastslam_gate_chi2", &s.mapper.fastslam_gate_chi2, &e);
  Read(pnh, "mapper/fastslam_new_landmark_chi2", &s.mapper.fastslam_new_landmark_chi2, &e);
  Read(pnh, "ground_truth_std_m", &c.localizer.ground_truth_std_m, &e);
  // The LiDAR likelihood field, the filter's own map, and the recovery (SPEC section 9).
  Read(pnh, "sensors", &c.sensors_name, &e);
  if (const auto sensors = localization::ParseSensors(c.sensors_name)) s.sensors = *sensors;
  localization::LikelihoodFieldConfig& l = s.lidar;
  Read(pnh, "lidar/sigma_hit_m", &l.sigma_hit_m, &e);
  Read(pnh, "lidar/z_hit", &l.z_hit, &e);
  Read(pnh, "lidar/z_rand", &l.z_rand, &e);
  Read(pnh, "lidar/z_max_m", &l.z_max_m, &e);
  Read(pnh, "lidar/max_distance_m", &l.max_distance_m, &e);
  Read(pnh, "lidar/occupied_log_odds", &l.occupied_log_odds, &e);
  Read(pnh, "lidar/known_log_odds", &l.known_log_odds, &e);
  Read(pnh, "lidar/unknown_distance_m", &l.unknown_distance_m, &e);
  Read(pnh, "lidar/obstacle_hits", &l.obstacle_hits, &e);
  Read(pnh, "lidar/frontier_radius_m", &l.frontier_radius_m, &e);
  Read(pnh, "lidar/fill_ray_gaps", &l.fill_ray_gaps, &e);
  Read(pnh, "lidar/min_obstacle_cells", &l.min_obstacle_cells, &e);
  Read(pnh, "lidar/beams", &l.beams, &e);
  Read(pnh, "lidar/beam_weight", &l.beam_weight, &e);
  Read(pnh, "lidar/map_resolution_m", &s.lidar_map_resolution_m, &e);
  localization::RecoveryConfig& r = s.recovery;
  Read(pnh, "recovery/enabled", &r.enabled, &e);
  Read(pnh, "recovery/alpha_slow", &r.alpha_slow, &e);
  Read(pnh, "recovery/alpha_fast", &r.alpha_fast, &e);
  Read(pnh, "recovery/uncertain_p", &r.uncertain_p, &e);
  Read(pnh, "recovery/recover_p", &r.recover_p, &e);
  Read(pnh, "recovery/warmup_steps", &r.warmup_steps, &e);
  Read(pnh, "recovery/scan_candidates", &r.scan_candidates, &e);
  Read(pnh, "recovery/keep_candidates", &r.keep_candidates, &e);
  Read(pnh, "recovery/keep_within", &r.keep_within, &e);
  Read(pnh, "recovery/min_gain", &r.min_gain, &e);
  Read(pnh, "recovery/cooldown_steps", &r.cooldown_steps, &e);
  Read(pnh, "recovery/injection_std_m", &r.injection_std_m, &e);
  Read(pnh, "recovery/candidate_clearance_m", &r.candidate_clearance_m, &e);
  Read(pnh, "recovery/near_radius_m", &r.near_radius_m, &e);
  Read(pnh, "recovery/near_candidates", &r.near_candidates, &e);
  Read(pnh, "recovery/far_gain", &r.far_gain, &e);
  Read(pnh, "recovery/far_confirm_steps", &r.far_confirm_steps, &e);
  Read(pnh, "recovery/max_unjudged_steps", &r.max_unjudged_steps, &e);
  Read(pnh, "recovery/see_through_margin_m", &r.see_through_margin_m, &e);
  Read(pnh, "recovery/expected_beacon_range_m", &r.expected_beacon_range_m, &e);
  Read(pnh, "recovery/expected_beacon_radius_m", &r.expected_beacon_radius_m, &e);
  Read(pnh, "recovery/expected_beacon_misses", &r.expected_beacon_misses, &e);
  Read(pnh, "recovery/gate_chi2", &s.recovery_gate_chi2, &e);
  Read(pnh, "world_file", &c.world_file, &e);
  c.has_start = ReadStart(pnh, &c.start, &e);
  Read(pnh, "map_frame", &c.map_frame, &e);
  Read(pnh, "odom_frame", &c.odom_frame, &e);
  Read(pnh, "base_frame", &c.base_frame, &e);
  Read(pnh, "particles_every_n_steps", &c.particles_every_n_steps, &e);
  Read(pnh, "markers_every_n_steps", &c.markers_every_n_steps, &e);
  Read(pnh, "markers_sigma_scale", &c.markers_sigma_scale, &e);
  Read(pnh, "sync_queue_size", &c.sync_queue_size, &e);
  if (const auto mode = localization::ParseLocalizationMode(c.mode_name)) c.localizer.mode = *mode;

  if (!c.has_start && !c.world_file.empty()) {
    const world::WorldLoadResult w = world::LoadWorldFile(c.world_file);
    if (w.ok()) {
      c.start = w.world->start;
      c.has_start = true;
    } else {
      for (const std::string& we : w.errors) e.push_back("world_file: " + we);
      if (w.errors.empty()) e.push_back("world_file '" + c.world_file + "' could not be loaded");
    }
  }
  const ValidationErrors v = c.Validate();
  // A world that failed to load already explained why the start is unknown.
  for (const std::string& msg : v) {
    if (c.has_start || msg.rfind("the start is unknown", 0) != 0 || e.empty()) e.push_back(msg);
  }
  ThrowIfInvalid("localization (" + pnh.getNamespace() + ")", e);
  return c;
}

}  // namespace entropy_explorer::ros_params
