#include "entropy_explorer/ros/exploration_messages.h"

#include <std_srvs/Trigger.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "entropy_explorer/core/exploration/entropy_goal_selector.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/grid_messages.h"

namespace entropy_explorer::ros_conv {
namespace {

bool HasGoal(const exploration::ExplorationStep& step) {
  return step.has_goal && step.phase == exploration::ExplorationPhase::kExploring;
}

}  // namespace

geometry_msgs::PoseStampedPtr MakeGoalMsg(const ros::Time& stamp, const std::string& frame,
                                          const exploration::ExplorationStep& step) {
  geometry_msgs::PoseStampedPtr goal(new geometry_msgs::PoseStamped);
  goal->header.stamp = stamp;
  goal->header.frame_id = frame;
  goal->pose.orientation.w = 1.0;
  const bool has_goal = HasGoal(step);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  goal->pose.position.x = has_goal ? step.goal.x() : nan;
  goal->pose.position.y = has_goal ? step.goal.y() : nan;
  return goal;
}

ExplorationStatusPtr MakeExplorationStatus(const ros::Time& stamp, const std::string& frame,
                                           const exploration::ExplorationStep& step,
                                           const exploration::ExplorationState& state,
                                           double coverage, double normalized_entropy) {
  ExplorationStatusPtr status(new ExplorationStatus);
  status->header.stamp = stamp;
  status->header.frame_id = frame;
  status->state = exploration::ToString(step.phase);
  status->stop_reason = exploration::ToString(step.stop_reason);
  status->coverage = coverage;
  status->normalized_entropy = normalized_entropy;
  status->has_goal = HasGoal(step);
  status->goal = ToPoint(step.goal);
  status->goal_score = step.terms.score;
  status->goal_gradient = step.terms.gradient;
  status->goal_distance_m = step.terms.distance_m;
  status->goal_visit = step.terms.visit;
  status->goal_beacon_term = step.terms.beacon_term;
  status->goals_selected = state.goals_selected();
  status->goals_blacklisted = state.goals_blacklisted();
  status->selection_source = exploration::ToString(step.source);
  status->wider_window_selections = state.wider_window_selections();
  status->nearest_frontier_selections = state.nearest_frontier_selections();
  status->narrow_passage_selections = state.narrow_passage_selections();
  status->goals_moved = state.goals_moved();
  status->reachable_frontier_cells = step.reachable_frontier_cells;
  status->robot_in_inflation = step.robot_in_inflation;
  return status;
}

std::string DescribeStop(const exploration::ExplorationStep& step,
                         const exploration::ExplorationState& state) {
  char text[512];
  std::snprintf(text, sizeof(text),
                "%s (%d goals, %d blacklisted, %d moved, %d wider window, %d nearest frontier, "
                "%d narrow passage; %d reachable frontier cells%s)",
                exploration::ToString(step.stop_reason), state.goals_selected(),
                state.goals_blacklisted(), state.goals_moved(), state.wider_window_selections(),
                state.nearest_frontier_selections(), state.narrow_passage_selections(),
                step.reachable_frontier_cells,
                step.robot_in_inflation ? ", the robot in the inflation band" : "");
  return text;
}

void PublishSelectorLayers(const exploration::GoalSelector& selector,
                           const mapping::OccupancyGrid& map, const std::string& frame,
                           const ros::Time& stamp, const std::vector<ros::Publisher>& pubs) {
  const auto* entropy = dynamic_cast<const exploration::EntropyGoalSelector*>(&selector);
  if (entropy == nullptr) return;
  const cv::Mat* layers[] = {&entropy->layers().entropy, &entropy->layers().gradient,
                             &entropy->visits(), &entropy->scores()};
  const double scale[] = {std::log(2.0), 1.0, 1.0, entropy->max_score()};
  for (std::size_t i = 0; i < pubs.size() && i < 4; ++i) {
    if (pubs[i].getNumSubscribers() == 0) continue;
    const GridInfo& info = i == 2 ? entropy->visit_info() : map.info();
    pubs[i].publish(LayerToGridMsg(*layers[i], scale[i], info, frame, stamp));
  }
}

std::vector<ros::ServiceServer> AdvertiseExplorationServices(ros::NodeHandle& nh,
                                                             exploration::ExplorationState* state) {
  using Request = std_srvs::Trigger::Request;
  using Response = std_srvs::Trigger::Response;
  using Handler = boost::function<bool(Request&, Response&)>;
  std::vector<ros::ServiceServer> servers;
  servers.push_back(nh.advertiseService<Request, Response>(
      "exploration/pause", Handler([state](Request&, Response& res) {
        state->Pause();
        res.success = true;
        res.message = "exploration paused";
        return true;
      })));
  servers.push_back(nh.advertiseService<Request, Response>(
      "exploration/resume", Handler([state](Request&, Response& res) {
        res.success = state->phase() != exploration::ExplorationPhase::kStopped;
        if (res.success) state->Resume();
        res.message =
            res.success ? "exploration resumed" : "exploration has stopped and cannot resume";
        return true;
      })));
  servers.push_back(nh.advertiseService<Request, Response>(
      "exploration/stop", Handler([state](Request&, Response& res) {
        state->Stop();
        res.success = true;
        res.message = "exploration stopped by the user";
        return true;
      })));
  return servers;
}

}  // namespace entropy_explorer::ros_conv
