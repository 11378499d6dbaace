#include "entropy_explorer/ros/planner_params.h"

#include "entropy_explorer/ros/params.h"

namespace entropy_explorer::ros_params {

ValidationErrors PlannerNodeConfig::Validate() const {
  ValidationErrors e;
  if (!planning::ParsePlannerType(planner)) {
    e.push_back("planner must be one of astar, rrt; got '" + planner + "'");
  }
  const ValidationErrors inner = replanner.Validate();
  e.insert(e.end(), inner.begin(), inner.end());
  if (map_frame.empty()) e.push_back("map_frame must not be empty");
  if (sync_queue_size < 1) {
    e.push_back("sync_queue_size must be >= 1, got " + std::to_string(sync_queue_size));
  }
  return e;
}

PlannerNodeConfig LoadPlannerNodeConfig(const ros::NodeHandle& pnh) {
  PlannerNodeConfig c;
  planning::ReplannerConfig& r = c.replanner;
  ValidationErrors e;
  Read(pnh, "planner", &c.planner, &e);
  Read(pnh, "replan_every_n_steps", &r.replan_every_n_steps, &e);
  Read(pnh, "goal_tolerance_m", &r.goal_tolerance_m, &e);
  Read(pnh, "start_escape_radius_m", &r.start_escape_radius_m, &e);
  Read(pnh, "inflation/robot_radius_m", &r.inflation.robot_radius_m, &e);
  Read(pnh, "inflation/margin_m", &r.inflation.margin_m, &e);
  Read(pnh, "inflation/occupied_threshold", &r.inflation.occupied_threshold, &e);
  Read(pnh, "inflation/unknown_penalty", &r.inflation.unknown_penalty, &e);
  Read(pnh, "inflation/soft_margin_m", &r.inflation.soft_margin_m, &e);
  Read(pnh, "inflation/soft_cost_m", &r.inflation.soft_cost_m, &e);
  Read(pnh, "inflation/narrow_margin_m", &r.inflation.narrow_margin_m, &e);
  Read(pnh, "inflation/narrow_soft_cost_m", &r.inflation.narrow_soft_cost_m, &e);
  int max_expansions = static_cast<int>(r.astar.max_expansions);
  Read(pnh, "astar/max_expansions", &max_expansions, &e);
  r.astar.max_expansions = max_expansions;
  Read(pnh, "astar/smooth", &r.astar.smooth, &e);
  Read(pnh, "rrt/goal_bias", &r.rrt.goal_bias, &e);
  Read(pnh, "rrt/step_m", &r.rrt.step_m, &e);
  int max_iterations = static_cast<int>(r.rrt.max_iterations);
  Read(pnh, "rrt/max_iterations", &max_iterations, &e);
  r.rrt.max_iterations = max_iterations;
  Read(pnh, "rrt/smooth", &r.rrt.smooth, &e);
  Read(pnh, "rrt/astar_fallback", &r.rrt_astar_fallback, &e);
  Read(pnh, "seed", &r.rrt.seed, &e);
  Read(pnh, "map_frame", &c.map_frame, &e);
  Read(pnh, "sync_queue_size", &c.sync_queue_size, &e);
  for (const std::string& problem : c.Validate()) {
    e.push_back(problem.rfind("planner must", 0) == 0
                    ? "parameter '" + pnh.resolveName("planner") + "': " + problem
                    : problem);
  }
  ThrowIfInvalid("planner (" + pnh.getNamespace() + ")", e);
  if (const auto type = planning::ParsePlannerType(c.planner)) r.planner = *type;
  return c;
}

}  // namespace entropy_explorer::ros_params
