// Metrics nodelet: off the lockstep ring, evaluates the run against ground truth every step,
// publishes `metrics` and writes the results JSON once, at the end of the run.
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <memory>
#include <mutex>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <utility>
#include <vector>

#include "entropy_explorer/core/metrics/run_session.h"
#include "entropy_explorer/ros/metrics_conversions.h"
#include "entropy_explorer/ros/metrics_params.h"
#include "entropy_explorer/ros/simulator_messages.h"
#include "entropy_explorer/ros/step_ack.h"

namespace entropy_explorer {

class MetricsNodelet : public nodelet::Nodelet {
 public:
  // The manager unloads nodelets when it shuts down, also when the simulator ends the launch
  // at max_sim_time: the final results are written here unless a stop already wrote them.
  ~MetricsNodelet() override {
    for (ros::Subscriber& s : subs_) s.shutdown();
    std::lock_guard<std::mutex> lock(mutex_);
    if (session_) EndLocked(metrics::RunEnding::kShutdown);
  }

 private:
  void onInit() override {
    try {
      session_ = ros_params::LoadRunSession(getPrivateNodeHandle(), &config_);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    clock_ = ros_msgs::StepClock(config_.start_time_s, config_.session.dt_s);
    ros::NodeHandle& nh = getNodeHandle();
    const int q = config_.queue_size;
    metrics_pub_ = nh.advertise<Metrics>("metrics", q);
    // Off the ring, this nodelet fell up to 173 steps behind on a loaded machine, and the
    // metrics it had not published when the run ended at max_sim_time never reached the bag.
    ack_ = std::make_unique<ros_sim::StepAck>(nh, "metrics");
    subs_.push_back(SubscribeSample("ground_truth", &ros_conv::TruePositionPart));
    subs_.push_back(SubscribeSample("odom", &ros_conv::OdometryPart));
    subs_.push_back(SubscribeSample("pose", &ros_conv::EstimatePart));
    subs_.push_back(nh.subscribe<SimulatorStatus>("simulator/status", q, [this](const auto& m) {
      const std::int64_t step = clock_.StepOf(m->header.stamp);
      if (step != static_cast<std::int64_t>(m->step)) {
        NODELET_WARN_ONCE(
            "metrics: simulator step %lu is not at stamp %.3f: dt_s / start_time_s "
            "differ from the simulator's",
            static_cast<unsigned long>(m->step), m->header.stamp.toSec());
      }
      const metrics::StepRecord part = ros_conv::SimulatorPart(*m);
      std::lock_guard<std::mutex> lock(mutex_);
      Handle(session_->AddSimulatorStatus(step, part, WallNow()));
    }));
    subs_.push_back(SubscribeState<BeaconMap>("beacons/map", &ros_conv::BeaconMapPart));
    subs_.push_back(SubscribeState<MapStep>("mapping/step", &ros_conv::EntropyPart));
    subs_.push_back(SubscribeState<nav_msgs::Path>("plan", &ros_conv::PlanPart));
    // A planning query ran at this step when the planner's count of queries went up.
    subs_.push_back(nh.subscribe<PlannerStatus>("planner/status", q, [this](const auto& m) {
      if (std::exchange(planner_queries_, m->plans) >= m->plans) return;
      State(m->header.stamp, [&] { return ros_conv::PlanningTimePart(*m); });
    }));
    subs_.push_back(SubscribeState<nav_msgs::OccupancyGrid>("map", [this](const auto& m) {
      return session_->CoveragePart(ros_conv::ToGridInfo(m.info), m.data);
    }));
    subs_.push_back(
        SubscribeState<ExplorationStatus>("exploration/status", &ros_conv::ExplorationPart));
    write_srv_ =
        getPrivateNodeHandle().advertiseService("write_results", &MetricsNodelet::OnWrite, this);
    NODELET_INFO("metrics: world '%s', %d true beacons, results %s", session_->world_name().c_str(),
                 session_->Summary().beacons.true_count,
                 Path().empty() ? "not written" : Path().c_str());
  }

  // Samples are made outside the lock, states under it: the coverage evaluator is not thread-safe.
  template <class M>
  ros::Subscriber SubscribeSample(const std::string& topic, metrics::StepRecord (*part)(const M&)) {
    return getNodeHandle().subscribe<M>(topic, config_.queue_size, [this, part](const auto& m) {
      const metrics::StepRecord sample = part(*m);
      std::lock_guard<std::mutex> lock(mutex_);
      Handle(session_->AddMeasurement(clock_.StepOf(m->header.stamp), sample, WallNow()));
    });
  }

  template <class M, class MakePart>
  ros::Subscriber SubscribeState(const std::string& topic, MakePart part) {
    return getNodeHandle().subscribe<M>(topic, config_.queue_size, [this, part](const auto& m) {
      State(m->header.stamp, [&] { return part(*m); });
    });
  }

  template <class MakePart>
  void State(const ros::Time& stamp, MakePart make_part) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (session_->ended()) return;
    Handle(session_->AddState(clock_.StepOf(stamp), make_part(), WallNow()));
  }

  // The rest of this class runs with mutex_ held.
  void Handle(const metrics::StepOutcome& out) {
    if (out.publish) metrics_pub_.publish(ros_conv::ToMetricsMsg(*out.publish, clock_));
    if (session_->steps() > 0) ack_->Ack(clock_.StampOf(session_->steps() - 1));
    if (!out.end) return;
    EndLocked(*out.end);
    if (*out.end == metrics::RunEnding::kStopped) ros::requestShutdown();
  }

  // Ends the run and writes the final results, exactly once.
  void EndLocked(metrics::RunEnding ending) {
    const std::optional<metrics::StepOutcome> last = session_->End(ending, WallNow());
    if (!last) return;
    Handle(*last);
    if (Path().empty()) return;
    if (const std::string error = session_->WriteResults(); !error.empty()) {
      NODELET_ERROR("metrics: %s", error.c_str());
    } else {
      NODELET_INFO("metrics: results of %ld steps written to %s (%s)",
                   static_cast<long>(session_->steps()), Path().c_str(),
                   metrics::RunEndingName(ending));
    }
  }

  // ~write_results: a snapshot of the results so far, written and returned (fails after the end).
  bool OnWrite(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    const metrics::SnapshotResult snapshot = session_->WriteSnapshot();
    res.success = snapshot.ok;
    res.message = snapshot.message;
    return true;
  }

  const std::string& Path() const { return config_.session.results_path; }
  static double WallNow() { return ros::WallTime::now().toSec(); }

  ros_params::MetricsNodeConfig config_;
  std::unique_ptr<metrics::RunSession> session_;
  ros_msgs::StepClock clock_;
  ros::Publisher metrics_pub_;
  std::unique_ptr<ros_sim::StepAck> ack_;
  std::vector<ros::Subscriber> subs_;
  ros::ServiceServer write_srv_;
  std::mutex mutex_;
  std::uint32_t planner_queries_ = 0;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::MetricsNodelet, nodelet::Nodelet)
