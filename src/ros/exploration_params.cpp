#include "entropy_explorer/ros/exploration_params.h"

#include "entropy_explorer/ros/params.h"

namespace entropy_explorer::ros_params {
namespace {

void Prefixed(const std::string& prefix, const ValidationErrors& in, ValidationErrors* out) {
  for (const std::string& e : in) out->push_back(prefix + e);
}

}  // namespace

ValidationErrors ExplorationNodeConfig::Validate() const {
  ValidationErrors e;
  if (!exploration::ParseGoalSelectorType(goal_selector)) {
    e.push_back("goal_selector must be one of entropy, frontier, entropy_gain; got '" +
                goal_selector + "'");
  }
  Prefixed("entropy.", entropy.Validate(), &e);
  Prefixed("frontier.", frontier.Validate(), &e);
  Prefixed("entropy_gain.", entropy_gain.Validate(), &e);
  Prefixed("", exploration.Validate(), &e);
  if (map_frame.empty()) e.push_back("map_frame must not be empty");
  return e;
}

ExplorationNodeConfig LoadExplorationNodeConfig(const ros::NodeHandle& pnh) {
  ExplorationNodeConfig c;
  ValidationErrors e;
  Read(pnh, "goal_selector", &c.goal_selector, &e);
  Read(pnh, "map_frame", &c.map_frame, &e);
  Read(pnh, "publish_layers", &c.publish_layers, &e);
  auto& en = c.entropy;
  Read(pnh, "entropy/visit_decay", &en.visit_decay, &e);
  Read(pnh, "entropy/visit_radius_m", &en.visit_radius_m, &e);
  Read(pnh, "entropy/top_k", &en.top_k, &e);
  Read(pnh, "entropy/g_min", &en.g_min, &e);
  Read(pnh, "entropy/max_occupancy", &en.max_occupancy, &e);
  Read(pnh, "entropy/min_distance_m", &en.min_distance_m, &e);
  Read(pnh, "entropy/max_distance_m", &en.max_distance_m, &e);
  Read(pnh, "entropy/wider_max_distance_m", &en.wider_max_distance_m, &e);
  Read(pnh, "entropy/w_info", &en.w_info, &e);
  Read(pnh, "entropy/w_visit", &en.w_visit, &e);
  Read(pnh, "entropy/w_beacon", &en.w_beacon, &e);
  auto& fr = c.frontier;
  Read(pnh, "frontier/min_cluster_size", &fr.min_cluster_size, &e);
  Read(pnh, "frontier/min_distance_m", &fr.min_distance_m, &e);
  auto& eg = c.entropy_gain;
  Read(pnh, "entropy_gain/footprint_radius_m", &eg.footprint_radius_m, &e);
  Read(pnh, "entropy_gain/path_cost_per_m", &eg.path_cost_per_m, &e);
  Read(pnh, "entropy_gain/min_distance_m", &eg.min_distance_m, &e);
  Read(pnh, "entropy_gain/min_cluster_size", &eg.min_cluster_size, &e);
  Read(pnh, "entropy_gain/commit_radius_m", &eg.commit_radius_m, &e);
  Read(pnh, "entropy_gain/commit_bonus", &eg.commit_bonus, &e);
  // One search block for every selector.
  exploration::GoalSearchConfig search;
  Read(pnh, "search/max_plans_per_cycle", &search.max_plans_per_cycle, &e);
  Read(pnh, "search/reachability_prefilter", &search.reachability_prefilter, &e);
  Read(pnh, "search/blacklist_duration_cycles", &search.blacklist_duration_cycles, &e);
  Read(pnh, "search/blacklist_radius_m", &search.blacklist_radius_m, &e);
  Read(pnh, "search/start_search_radius_m", &search.start_search_radius_m, &e);
  Read(pnh, "search/blacklist_changed_cells", &search.blacklist_changed_cells, &e);
  Read(pnh, "search/blacklist_change_radius_m", &search.blacklist_change_radius_m, &e);
  en.search = search;
  fr.search = search;
  eg.search = search;
  auto& fb = c.exploration.fallback;
  Read(pnh, "fallback/min_cluster_size", &fb.min_cluster_size, &e);
  Read(pnh, "fallback/min_distance_m", &fb.min_distance_m, &e);
  fb.search = search;
  auto& nf = c.exploration.narrow_fallback;
  Read(pnh, "narrow_fallback/min_cluster_size", &nf.min_cluster_size, &e);
  Read(pnh, "narrow_fallback/min_distance_m", &nf.min_distance_m, &e);
  nf.search = search;
  auto& ex = c.exploration;
  Read(pnh, "reached_tolerance_m", &ex.reached_tolerance_m, &e);
  Read(pnh, "goal_timeout_s", &ex.goal_timeout_s, &e);
  Read(pnh, "goal_timeout_speed_mps", &ex.goal_timeout_speed_mps, &e);
  Read(pnh, "goal_known_radius_m", &ex.goal_known_radius_m, &e);
  Read(pnh, "time_limit_s", &ex.time_limit_s, &e);
  Read(pnh, "empty_cycles_to_stop", &ex.empty_cycles_to_stop, &e);
  Read(pnh, "retry_period_s", &ex.retry_period_s, &e);
  Read(pnh, "min_reachable_frontier_cells", &ex.min_reachable_frontier_cells, &e);
  Read(pnh, "goal_move_radius_m", &ex.goal_move_radius_m, &e);
  Read(pnh, "inflation/robot_radius_m", &ex.inflation.robot_radius_m, &e);
  Read(pnh, "inflation/margin_m", &ex.inflation.margin_m, &e);
  Read(pnh, "inflation/occupied_threshold", &ex.inflation.occupied_threshold, &e);
  Read(pnh, "inflation/unknown_penalty", &ex.inflation.unknown_penalty, &e);
  Read(pnh, "inflation/soft_margin_m", &ex.inflation.soft_margin_m, &e);
  Read(pnh, "inflation/soft_cost_m", &ex.inflation.soft_cost_m, &e);
  Read(pnh, "inflation/narrow_margin_m", &ex.inflation.narrow_margin_m, &e);
  Read(pnh, "inflation/narrow_soft_cost_m", &ex.inflation.narrow_soft_cost_m, &e);
  const ValidationErrors v = c.Validate();
  e.insert(e.end(), v.begin(), v.end());
  ThrowIfInvalid("exploration (" + pnh.getNamespace() + ")", e);
  return c;
}

}  // namespace entropy_explorer::ros_params
