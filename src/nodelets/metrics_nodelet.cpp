// Metrics nodelet: off the lockstep ring, evaluates the run against ground truth every step
// (SPEC section 6, "Metrics"), publishes `metrics` and writes the results JSON (SPEC section 7).
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <optional>
#include <pluginlib/class_list_macros.hpp>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/ExplorationStatus.h"
#include "entropy_explorer/MapStep.h"
#include "entropy_explorer/PlannerStatus.h"
#include "entropy_explorer/SimulatorStatus.h"
#include "entropy_explorer/core/metrics/coverage.h"
#include "entropy_explorer/core/metrics/results_json.h"
#include "entropy_explorer/core/metrics/run_metrics.h"
#include "entropy_explorer/core/metrics/step_assembler.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/metrics_conversions.h"
#include "entropy_explorer/ros/metrics_params.h"
#include "entropy_explorer/ros/simulator_messages.h"
#include "entropy_explorer/ros/simulator_params.h"

namespace entropy_explorer {

class MetricsNodelet : public nodelet::Nodelet {
 public:
  // The manager unloads nodelets when it shuts down, also when the simulator ends the launch
  // at max_sim_time: the final results are written here unless a stop already wrote them.
  ~MetricsNodelet() override {
    for (ros::Subscriber* s :
         {&truth_sub_, &odom_sub_, &pose_sub_, &beacons_sub_, &map_sub_, &entropy_sub_, &plan_sub_,
          &planner_sub_, &exploration_sub_, &status_sub_}) {
      s->shutdown();
    }
    if (run_) WriteFinal(Ending::kShutdown);
  }

 private:
  using Part = metrics::StepRecord;
  // How the run ended, which decides what the final results contain.
  enum class Ending {
    kShutdown,      // from outside (Ctrl-C, another node): the open step counts as it is
    kSimTimeLimit,  // the simulator's last step: only its own fields are certain to be here
    kStopped,       // exploration stopped at a step that is now complete
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      config_ = ros_params::LoadMetricsNodeConfig(getPrivateNodeHandle());
      world::World world = ros_params::LoadWorldOrThrow(config_.world_file);
      world_name_ = world.name;
      config_.run.faults = ros_params::ToFaultWindows(
          ros_params::LoadFaultsOrThrow(config_.faults_file, world, config_.robot_radius_m));
      run_ = std::make_unique<metrics::RunMetrics>(world.beacons, config_.run);
      coverage_ =
          std::make_unique<metrics::CoverageEvaluator>(std::move(world), config_.robot_radius_m);
      steps_ = std::make_unique<metrics::StepAssembler>(config_.dt_s);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    clock_ = ros_msgs::StepClock(config_.start_time_s, config_.dt_s);
    stop_ = metrics::StopTracker(config_.shutdown_on_stop);
    const int q = config_.queue_size;
    metrics_pub_ = nh.advertise<Metrics>("metrics", q);
    truth_sub_ = nh.subscribe<nav_msgs::Odometry>("ground_truth", q, [this](const auto& m) {
      Measure(m->header.stamp,
              [&](Part* p) { p->true_position = ros_conv::ToEigen(m->pose.pose.position); });
    });
    odom_sub_ = nh.subscribe<nav_msgs::Odometry>("odom", q, [this](const auto& m) {
      Measure(m->header.stamp,
              [&](Part* p) { p->odom_position = ros_conv::ToEigen(m->pose.pose.position); });
    });
    pose_sub_ =
        nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>("pose", q, [this](const auto& m) {
          Measure(m->header.stamp, [&](Part* p) {
            p->estimated_position = ros_conv::ToEigen(m->pose.pose.position);
          });
        });
    status_sub_ = nh.subscribe<SimulatorStatus>("simulator/status", q, [this](const auto& m) {
      const std::int64_t step = clock_.StepOf(m->header.stamp);
      if (step != static_cast<std::int64_t>(m->step)) {
        NODELET_WARN_ONCE(
            "metrics: simulator step %lu is not at stamp %.3f: dt_s / start_time_s "
            "differ from the simulator's",
            static_cast<unsigned long>(m->step), m->header.stamp.toSec());
      }
      Measure(m->header.stamp, [&](Part* p) {
        p->collisions = m->collisions;
        p->path_length_m = m->path_length_m;
      });
      // The simulator's status is the last message of its step; at max_sim_time it stops
      // without waiting for the ring, so the run ends here.
      if (metrics::ReachesSimTimeLimit(step, config_.dt_s, config_.run.max_sim_time_s)) {
        WriteFinal(Ending::kSimTimeLimit);
      }
    });
    beacons_sub_ = nh.subscribe<BeaconMap>("beacons/map", q, [this](const auto& m) {
      State(m->header.stamp, [&](Part* p) { p->mapped_beacons = ros_conv::ToBeaconPositions(*m); });
    });
    entropy_sub_ = nh.subscribe<MapStep>("mapping/step", q, [this](const auto& m) {
      State(m->header.stamp, [&](Part* p) { p->normalized_entropy = m->normalized_entropy; });
    });
    plan_sub_ = nh.subscribe<nav_msgs::Path>("plan", q, [this](const auto& m) {
      State(m->header.stamp, [&](Part* p) { p->plan = ros_conv::ToPolyline(*m); });
    });
    // A planning query ran at this step when the planner's count of queries went up.
    planner_sub_ = nh.subscribe<PlannerStatus>("planner/status", q, [this](const auto& m) {
      const bool planned = m->plans > planner_queries_;
      planner_queries_ = m->plans;
      if (!planned) return;
      State(m->header.stamp, [&](Part* p) { p->planning_time_ms = m->last_planning_time_ms; });
    });
    map_sub_ = nh.subscribe<nav_msgs::OccupancyGrid>("map", q, [this](const auto& m) {
      State(m->header.stamp, [&](Part* p) {
        p->coverage = coverage_->Coverage(ros_conv::ToGridInfo(m->info), m->data);
      });
    });
    exploration_sub_ =
        nh.subscribe<ExplorationStatus>("exploration/status", q, [this](const auto& m) {
          const bool stopped = !m->stop_reason.empty();
          if (stopped) {
            // Written once the stop step is complete, see Record(). The step is the message's
            // own (not the step open when this callback runs, which depends on thread timing),
            // and it is reported before this message's part can complete that step.
            std::lock_guard<std::mutex> lock(mutex_);
            stop_.OnStop(clock_.StepOf(m->header.stamp), m->stop_reason);
          }
          State(m->header.stamp, [&](Part* p) {
            p->goals_blacklisted = m->goals_blacklisted;
            if (m->reachable_frontier_cells >= 0) {
              p->reachable_frontier_cells = m->reachable_frontier_cells;
            }
            if (stopped) p->stop_reason = m->stop_reason;
          });
          if (!stopped) return;
          std::lock_guard<std::mutex> lock(mutex_);
          // The stop step may have completed before its status arrived: write now.
          if (stop_.Ended() && !final_written_) {
            WriteFinalLocked(Ending::kStopped);
            ros::requestShutdown();
          }
        });
    write_srv_ =
        getPrivateNodeHandle().advertiseService("write_results", &MetricsNodelet::OnWrite, this);
    NODELET_INFO("metrics: world '%s', %d true beacons, results %s", world_name_.c_str(),
                 run_->Summarize().beacons.true_count,
                 config_.results.empty() ? "not written" : config_.results.c_str());
  }

  template <typename Fill>
  void Measure(const ros::Time& stamp, Fill fill) {
    Part part;
    fill(&part);
    std::lock_guard<std::mutex> lock(mutex_);
    if (final_written_) return;
    if (!wall_start_) wall_start_ = ros::WallTime::now();
    Record(steps_->AddMeasurement(clock_.StepOf(stamp), part));
  }

  template <typename Fill>
  void State(const ros::Time& stamp, Fill fill) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (final_written_) return;
    Part part;
    fill(&part);  // under the lock: the coverage evaluator is not thread-safe
    Record(steps_->AddState(clock_.StepOf(stamp), part));
  }

  // Called with mutex_ held.
  void Record(const std::optional<metrics::StepRecord>& done) {
    wall_last_ = ros::WallTime::now();
    if (!done) return;
    const std::optional<metrics::StepMetrics> m = run_->AddStep(*done);
    if (m && m->step % config_.publish_every_n_steps == 0) {
      metrics_pub_.publish(ros_conv::ToMetricsMsg(*m, clock_.StampOf(m->step)));
    }
    if (stop_.OnStepDone(static_cast<std::int64_t>(done->step))) {
      WriteFinalLocked(Ending::kStopped);
      ros::requestShutdown();
    }
  }

  // Called with mutex_ held.
  metrics::RunSummary Summary() const {
    metrics::RunSummary s = run_->Summarize();
    // The stop status can arrive after its step's record was complete; its reason still counts.
    if (!s.stop_reason && stop_.reason()) s.stop_reason = stop_.reason();
    s.world = world_name_;
    s.seed = config_.seed;
    s.config = config_.config;
    if (wall_start_ && wall_last_) {
      s.wall_time_s = (*wall_last_ - *wall_start_).toSec();
      if (s.wall_time_s > 0.0) s.real_time_factor = s.sim_time_s / s.wall_time_s;
    }
    return s;
  }

  // The final results, exactly once.
  void WriteFinal(Ending ending) {
    std::lock_guard<std::mutex> lock(mutex_);
    WriteFinalLocked(ending);
  }

  void WriteFinalLocked(Ending ending) {
    if (final_written_) return;
    final_written_ = true;
    if (ending != Ending::kStopped) {
      std::optional<metrics::StepRecord> last = steps_->Flush();
      if (last && ending == Ending::kSimTimeLimit) last = metrics::KeepSimulatorFields(*last);
      Record(last);
    }
    if (config_.results.empty()) return;
    const std::string error =
        metrics::WriteFileAtomically(config_.results, metrics::ResultsJson(Summary()));
    static const char* const kWhy[] = {"shutdown", "max_sim_time", "exploration stopped"};
    if (error.empty()) {
      NODELET_INFO("metrics: results of %ld steps written to %s (%s)",
                   static_cast<long>(run_->steps()), config_.results.c_str(),
                   kWhy[static_cast<int>(ending)]);
    } else {
      NODELET_ERROR("metrics: %s", error.c_str());
    }
  }

  // ~write_results: writes a snapshot of the steps completed so far to the results path and
  // returns the JSON as the message (the final write still happens once, at the end; after it,
  // the service changes nothing and fails).
  bool OnWrite(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (config_.results.empty() || final_written_) {
      res.success = false;
      res.message = config_.results.empty() ? "no results path set" : "final results written";
      return true;
    }
    const std::string json = metrics::ResultsJson(Summary());
    const std::string error = metrics::WriteFileAtomically(config_.results, json);
    res.success = error.empty();
    res.message = error.empty() ? json : error;
    return true;
  }

  ros_params::MetricsNodeConfig config_;
  std::string world_name_;
  std::unique_ptr<metrics::RunMetrics> run_;
  std::unique_ptr<metrics::CoverageEvaluator> coverage_;
  std::unique_ptr<metrics::StepAssembler> steps_;
  ros_msgs::StepClock clock_;
  ros::Publisher metrics_pub_;
  ros::Subscriber truth_sub_, odom_sub_, pose_sub_, beacons_sub_, map_sub_, entropy_sub_, plan_sub_,
      planner_sub_, exploration_sub_, status_sub_;
  ros::ServiceServer write_srv_;
  std::mutex mutex_;
  bool final_written_ = false;
  std::uint32_t planner_queries_ = 0;
  metrics::StopTracker stop_{false};  // set from config_.shutdown_on_stop in onInit
  std::optional<ros::WallTime> wall_start_, wall_last_;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::MetricsNodelet, nodelet::Nodelet)
