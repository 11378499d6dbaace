// Simulator nodelet: owns sim time, steps the plant in lockstep with the pipeline (SPEC section 5)
// and publishes /clock, tf, odom, ground_truth, scan, beacons/observed and simulator/status.
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <ros/topic_manager.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Header.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/transform_broadcaster.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/SimulatorStatus.h"
#include "entropy_explorer/core/sim/lockstep_gate.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "entropy_explorer/core/sim/step_listeners.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/simulator_params.h"
#include "entropy_explorer/ros/simulator_messages.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer {

class SimulatorNodelet : public nodelet::Nodelet {
 public:
  ~SimulatorNodelet() override {
    running_ = false;
    wake_.notify_all();
    if (loop_.joinable()) loop_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      config_ = ros_params::LoadSimulatorNodeConfig(pnh);
      world::World world = ros_params::LoadWorldOrThrow(config_.world_file);
      sim::FaultSchedule faults =
          ros_params::LoadFaultsOrThrow(config_.faults_file, world, config_.sim.robot_radius_m);
      sim_ = std::make_unique<sim::Simulator>(std::move(world), config_.sim, std::move(faults));
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    sim::LockstepConfig gate_config;
    gate_config.lockstep = config_.lockstep;
    gate_config.dt_s = config_.sim.dt_s;
    gate_config.real_time_factor = config_.real_time_factor;
    gate_config.watchdog_timeout_s = config_.watchdog_timeout_s;
    gate_config.watchdog_max_resends = config_.watchdog_max_resends;
    gate_ = std::make_unique<sim::LockstepGate>(gate_config);
    listeners_ = std::make_unique<sim::StepListeners>(config_.step_listeners);
    stamps_ = ros_msgs::StepClock(config_.start_time_s, config_.sim.dt_s);

    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", ros_topics::kPerStepQueue);
    tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 1000);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", ros_topics::kPerStepQueue);
    truth_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth", ros_topics::kPerStepQueue);
    scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", ros_topics::kPerStepQueue);
    beacons_pub_ = nh.advertise<BeaconObservations>("beacons/observed", ros_topics::kPerStepQueue);
    status_pub_ = nh.advertise<SimulatorStatus>("simulator/status", ros_topics::kPerStepQueue);
    world_pub_ = nh.advertise<visualization_msgs::MarkerArray>("world/markers", 1, true);
    world_pub_.publish(ros_msgs::MakeWorldMarkers(sim_->world(), config_.map_frame));
    cmd_sub_ = nh.subscribe("cmd_vel", 10, &SimulatorNodelet::OnTwist, this);
    cmd_stamped_sub_ = nh.subscribe("cmd_vel_stamped", 10, &SimulatorNodelet::OnTwistStamped, this);
    ack_sub_ = nh.subscribe("simulator/step_ack", ros_topics::kPerStepQueue,
                            &SimulatorNodelet::OnStepAck, this);
    reset_srv_ = pnh.advertiseService("reset", &SimulatorNodelet::OnReset, this);
    NODELET_INFO("simulator: world '%s' (%s), seed %lu, dt %.3f s, %s, real_time_factor %.2f",
                 sim_->world().name.c_str(), config_.world_file.c_str(),
                 static_cast<unsigned long>(config_.sim.seed), config_.sim.dt_s,
                 config_.lockstep ? "lockstep" : "free-running", config_.real_time_factor);
    if (!sim_->faults().empty()) {
      NODELET_INFO("simulator: %zu faults from %s", sim_->faults().faults().size(),
                   config_.faults_file.c_str());
    }
    running_ = true;
    loop_ = std::thread(&SimulatorNodelet::Loop, this);
  }

  void OnTwist(const geometry_msgs::Twist::ConstPtr& msg) {
    // Plain Twist answers the current step only when no stamped controller is connected.
    const bool as_answer = cmd_stamped_sub_.getNumPublishers() == 0;
    Accept(Vec2(msg->linear.x, msg->linear.y), as_answer ? -1 : -2);
  }
  void OnTwistStamped(const geometry_msgs::TwistStamped::ConstPtr& msg) {
    Accept(Vec2(msg->twist.linear.x, msg->twist.linear.y), stamps_.StepOf(msg->header.stamp));
  }

  // for_step: the step the command answers; -1 = the current one, -2 = none (just the latest).
  void Accept(const Vec2& u, std::int64_t for_step) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!ros_conv::AllFinite(u.x(), u.y()) || u.norm() > config_.sim.max_command_speed_mps) {
      ++rejected_commands_;
      NODELET_WARN_THROTTLE(1.0, "simulator: rejected cmd_vel (%g, %g): must be finite and at most "
                            "%.2f m/s (%u rejected so far)", u.x(), u.y(),
                            config_.sim.max_command_speed_mps, rejected_commands_);
      return;
    }
    if (for_step == -1) for_step = gate_->step();
    if (for_step >= 0 && !gate_->OnCommand(for_step)) return;
    command_ = u;
    command_step_ = gate_->step();
    wake_.notify_all();
  }

  // A listener's ack (SPEC section 5): header.stamp = the newest step whose messages it has all
  // taken in (0 = none yet: it is joining), header.frame_id = its name, unique per publisher.
  void OnStepAck(const ros::MessageEvent<const std_msgs::Header>& event) {
    const std_msgs::Header& ack = *event.getConstMessage();
    const std::string name = event.getPublisherName() + "/" + ack.frame_id;
    std::lock_guard<std::mutex> lock(mutex_);
    const std::int64_t step = stamps_.StepAtOrBefore(ack.stamp);
    const std::size_t known = listeners_->size();
    listeners_->OnAck(name, step);
    if (listeners_->size() != known) {
      NODELET_INFO("simulator: step listener '%s' joined (%zu listening)", name.c_str(),
                   listeners_->size());
    }
    wake_.notify_all();
  }

  bool OnReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    reset_requested_ = true;
    wake_.notify_all();
    res.success = true;
    res.message = "simulator reset to step 0 at the world's start";
    return true;
  }

  // Runs until the nodelet is destroyed or ROS shuts down. A publish racing with the manager's
  // shutdown may throw; the loop then ends quietly, since nothing is listening any more.
  void Loop() {
    try {
      RunSteps();
    } catch (const std::exception& e) {
      if (!ros::isShuttingDown()) NODELET_ERROR("simulator: step loop stopped: %s", e.what());
    }
  }

  void RunSteps() {
    WaitForPipeline();
    std::unique_lock<std::mutex> lock(mutex_);
    PublishStep();
    while (running_ && ros::ok() && !ros::isShuttingDown()) {
      if (reset_requested_) {
        reset_requested_ = false;
        sim_->Reset();
        step_msgs_.reset();
        command_ = Vec2::Zero();
        PublishStep();
        gate_->Restart(sim_->step(), ros::WallTime::now().toSec());
        listeners_->Restart();
        continue;
      }
      double wait_s = 0.0;
      const sim::GateAction action = gate_->Poll(ros::WallTime::now().toSec(), &wait_s);
      if (action == sim::GateAction::kWait) {
        wake_.wait_for(lock, std::chrono::duration<double>(std::min(wait_s, 0.1)));
        continue;
      }
      if (action == sim::GateAction::kResend) {
        ++watchdog_resends_;
        NODELET_WARN_THROTTLE(5.0, "simulator: no command for step %ld after %.2f s wall, re-sending",
                              static_cast<long>(sim_->step()), config_.watchdog_timeout_s);
        PublishStep();
        continue;
      }
      if (HoldForListeners()) {
        wake_.wait_for(lock, std::chrono::milliseconds(10));
        continue;
      }
      Vec2 u = command_;
      if (action == sim::GateAction::kAdvanceWithoutCommand) {
        ++watchdog_advances_;
        NODELET_WARN_THROTTLE(5.0, "simulator: step %ld advanced without a command (watchdog)",
                              static_cast<long>(sim_->step()));
        u = Vec2::Zero();
      } else if (!config_.lockstep &&
                 (sim_->step() - command_step_) * config_.sim.dt_s > config_.command_timeout_s) {
        u = Vec2::Zero();
      }
      sim_->Step(u);
      last_command_ = u;
      if (config_.max_sim_time_s > 0.0 && sim_->time_s() >= config_.max_sim_time_s - 1e-9) {
        PublishStep();
        NODELET_INFO("simulator: reached max_sim_time_s %.1f at step %ld (%d collisions)",
                     config_.max_sim_time_s, static_cast<long>(sim_->step()), sim_->collisions());
        if (config_.shutdown_at_end) ros::requestShutdown();
        return;
      }
      PublishStep();
    }
  }

  // Whether the next step must wait for a step listener (simulator/step_ack) that is too far
  // behind; one that held the loop for step_listeners/timeout_s is dropped. With mutex_ held.
  bool HoldForListeners() {
    std::vector<std::string> dropped;
    const bool holds =
        listeners_->Holds(sim_->step() + 1, ros::WallTime::now().toSec(), &dropped);
    for (const std::string& name : dropped) {
      NODELET_WARN("simulator: step listener '%s' acked nothing for %.1f s while %d steps behind; "
                   "no longer waiting for it", name.c_str(), config_.step_listeners.timeout_s,
                   config_.step_listeners.max_lag_steps);
    }
    return holds;
  }

  // Step 0 waits for a command publisher (lockstep) and for `min_status_subscribers` listeners
  // on simulator/status (a recorder) and `min_step_listeners` on simulator/step_ack, so the first
  // steps reach everyone who should see them.
  void WaitForPipeline() {
    auto ready = [this] {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (static_cast<int>(listeners_->size()) < config_.min_step_listeners) return false;
      }
      const bool commands = !config_.lockstep ||
                            cmd_sub_.getNumPublishers() + cmd_stamped_sub_.getNumPublishers() > 0;
      return commands &&
             static_cast<int>(status_pub_.getNumSubscribers()) >= config_.min_status_subscribers;
    };
    const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(config_.startup_timeout_s);
    while (running_ && ros::ok() && ros::WallTime::now() < give_up && !ready()) {
      ros::WallDuration(0.01).sleep();
    }
    // Connections between the other nodelets (map -> exploration, ...) are made in the background
    // after they load; give late loaders time, then wait until every in-process link is up, or the
    // first steps reach some stages and not others (and same-seed runs differ).
    if (ready() && config_.startup_settle_s > 0.0) ros::WallDuration(config_.startup_settle_s).sleep();
    std::vector<std::string> pending = UnconnectedLocalTopics();
    while (running_ && ros::ok() && ros::WallTime::now() < give_up && !pending.empty()) {
      ros::WallDuration(0.01).sleep();
      pending = UnconnectedLocalTopics();
    }
    for (const std::string& topic : pending) {
      NODELET_WARN("simulator: starting while '%s' has no connected publisher in this manager",
                   topic.c_str());
    }
    if (!ready()) {
      std::size_t listening = 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        listening = listeners_->size();
      }
      NODELET_WARN("simulator: pipeline not ready after %.1f s (command publishers: %u, status "
                   "subscribers: %u of %d, step listeners: %zu of %d); starting anyway",
                   config_.startup_timeout_s,
                   cmd_sub_.getNumPublishers() + cmd_stamped_sub_.getNumPublishers(),
                   status_pub_.getNumSubscribers(), config_.min_status_subscribers,
                   listening, config_.min_step_listeners);
    }
  }

  // Topics this process both advertises and subscribes to whose subscription has no connected
  // publisher yet. The master tells a subscriber that registered before its publisher advertised
  // through an asynchronous publisherUpdate, so such in-process links come up some time later.
  static std::vector<std::string> UnconnectedLocalTopics() {
    const ros::TopicManagerPtr& topics = ros::TopicManager::instance();
    std::vector<std::string> advertised, subscribed, pending;
    topics->getAdvertisedTopics(advertised);
    topics->getSubscribedTopics(subscribed);
    std::sort(advertised.begin(), advertised.end());
    for (const std::string& topic : subscribed) {
      if (std::binary_search(advertised.begin(), advertised.end(), topic) &&
          topics->getNumPublishers(topic) == 0) {
        pending.push_back(topic);
      }
    }
    return pending;
  }

  // Called with mutex_ held.
  void PublishStep() {
    const ros::Time stamp = stamps_.StampOf(sim_->step());
    // A re-send (watchdog) publishes the step's messages again as they were: drawing the sensor
    // noise again would move the noise streams on, and same-seed runs would differ after it.
    if (!step_msgs_ || step_msgs_->step != sim_->step()) {
      step_msgs_ = MakeStepMessages(stamp);
      LogKidnaps();
    }
    clock_pub_.publish(step_msgs_->clock);
    tf_pub_.publish(step_msgs_->tf);
    odom_pub_.publish(step_msgs_->odom);
    truth_pub_.publish(step_msgs_->truth);
    scan_pub_.publish(step_msgs_->scan);
    beacons_pub_.publish(step_msgs_->beacons);
    SimulatorStatusPtr status(new SimulatorStatus);
    status->header.stamp = stamp;
    status->step = static_cast<std::uint64_t>(sim_->step());
    status->collisions = sim_->collisions();
    status->rejected_commands = rejected_commands_;
    status->watchdog_resends = watchdog_resends_;
    status->watchdog_advances = watchdog_advances_;
    status->path_length_m = sim_->path_length_m();
    status->kidnaps = static_cast<std::uint32_t>(sim_->kidnaps());
    status->step_listeners = static_cast<std::uint32_t>(listeners_->size());
    status->step_listeners_dropped = listeners_->dropped_total();
    for (const std::size_t i : sim_->active_faults()) {
      status->active_faults.push_back(sim::FaultKindName(sim_->faults().faults()[i].kind));
      status->active_fault_indices.push_back(static_cast<std::uint32_t>(i));
    }
    status_pub_.publish(status);
    gate_->OnPublished(sim_->step(), ros::WallTime::now().toSec());
  }

  void LogKidnaps() {
    for (const std::size_t i : sim_->active_faults()) {
      const sim::Fault& f = sim_->faults().faults()[i];
      if (f.kind != sim::FaultKind::kKidnap) continue;
      NODELET_INFO("simulator: faults[%zu] kidnap at %.2f s: the robot is now at (%.2f, %.2f)", i,
                   sim_->time_s(), f.to.x(), f.to.y());
    }
  }

  // One step's sensor messages, built once per step. Called with mutex_ held.
  struct StepMessages {
    std::int64_t step = -1;
    rosgraph_msgs::ClockConstPtr clock;
    tf2_msgs::TFMessageConstPtr tf;
    nav_msgs::OdometryConstPtr odom, truth;
    sensor_msgs::LaserScanConstPtr scan;
    BeaconObservationsConstPtr beacons;
  };
  std::unique_ptr<StepMessages> MakeStepMessages(const ros::Time& stamp) {
    auto m = std::make_unique<StepMessages>();
    m->step = sim_->step();
    rosgraph_msgs::ClockPtr clock(new rosgraph_msgs::Clock);
    clock->clock = stamp;
    m->clock = clock;
    m->tf = ros_msgs::MakeSimulatorTf(stamp, config_, *sim_);
    m->odom = boost::make_shared<nav_msgs::Odometry>(ros_conv::MakeOdometry(
        stamp, config_.odom_frame, config_.base_frame, sim_->odom_position(), last_command_,
        Mat2::Zero()));
    m->truth = boost::make_shared<nav_msgs::Odometry>(ros_conv::MakeOdometry(
        stamp, config_.map_frame, config_.truth_frame, sim_->true_position(), last_command_,
        Mat2::Zero()));
    sim_->Scan(&ranges_);
    m->scan = ros_msgs::MakeLaserScan(stamp, config_.base_frame, sim_->lidar(), ranges_);
    sim_->ObserveBeacons(&observed_);
    m->beacons = ros_msgs::MakeBeaconObservations(stamp, config_.base_frame, observed_,
                                                  sim_->camera_covariance());
    return m;
  }

  ros_params::SimulatorNodeConfig config_;
  std::unique_ptr<StepMessages> step_msgs_;
  std::unique_ptr<sim::Simulator> sim_;
  std::unique_ptr<sim::LockstepGate> gate_;
  std::unique_ptr<sim::StepListeners> listeners_;
  ros_msgs::StepClock stamps_;
  ros::Publisher clock_pub_, tf_pub_, odom_pub_, truth_pub_, scan_pub_, beacons_pub_, status_pub_;
  ros::Publisher world_pub_;
  ros::Subscriber cmd_sub_, cmd_stamped_sub_, ack_sub_;
  ros::ServiceServer reset_srv_;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread loop_;
  std::atomic<bool> running_{false};
  bool reset_requested_ = false;
  Vec2 command_ = Vec2::Zero();
  Vec2 last_command_ = Vec2::Zero();
  std::int64_t command_step_ = 0;
  unsigned rejected_commands_ = 0, watchdog_resends_ = 0, watchdog_advances_ = 0;
  std::vector<float> ranges_;
  std::vector<Vec2> observed_;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::SimulatorNodelet, nodelet::Nodelet)
