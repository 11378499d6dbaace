#include "entropy_explorer/ros/simulator_loop.h"

#include <ros/ros.h>

#include <algorithm>
#include <chrono>
#include <utility>

#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/pipeline_startup.h"

namespace entropy_explorer::ros_sim {

SimulatorLoop::SimulatorLoop(const ros_params::SimulatorNodeConfig& config,
                             std::unique_ptr<sim::Simulator> sim, ros::NodeHandle& nh,
                             std::function<unsigned()> command_publishers)
    : config_(config),
      sim_(std::move(sim)),
      gate_(std::make_unique<sim::LockstepGate>(ros_params::LockstepConfigOf(config))),
      listeners_(std::make_unique<sim::StepListeners>(config.step_listeners)),
      remote_(std::make_unique<sim::RemoteSubscribers>(config.remote_subscribers)),
      stamps_(config.start_time_s, config.sim.dt_s),
      outputs_(std::make_unique<ros_msgs::SimulatorOutputs>(nh, sim_->world(), config.map_frame)),
      command_publishers_(std::move(command_publishers)) {}

SimulatorLoop::~SimulatorLoop() { Stop(); }

void SimulatorLoop::Start() {
  running_ = true;
  loop_ = std::thread(&SimulatorLoop::Loop, this);
}

void SimulatorLoop::Stop() {
  running_ = false;
  wake_.notify_all();
  if (loop_.joinable()) loop_.join();
}

void SimulatorLoop::RequestReset() {
  std::lock_guard<std::mutex> lock(mutex_);
  reset_requested_ = true;
  wake_.notify_all();
}

void SimulatorLoop::Accept(const Vec2& u, std::int64_t for_step) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!ros_conv::AllFinite(u.x(), u.y()) || u.norm() > config_.sim.max_command_speed_mps) {
    ++counts_.rejected_commands;
    ROS_WARN_THROTTLE(1.0,
                      "simulator: rejected cmd_vel (%g, %g): must be finite and at most "
                      "%.2f m/s (%u rejected so far)",
                      u.x(), u.y(), config_.sim.max_command_speed_mps, counts_.rejected_commands);
    return;
  }
  if (for_step == -1) for_step = gate_->step();
  if (for_step >= 0 && !gate_->OnCommand(for_step)) return;
  command_ = u;
  command_step_ = gate_->step();
  wake_.notify_all();
}

void SimulatorLoop::OnAck(const std::string& name, const ros::Time& stamp) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t step = stamps_.StepAtOrBefore(stamp);
  const std::size_t known = listeners_->size();
  listeners_->OnAck(name, step, ros::WallTime::now().toSec());
  if (listeners_->size() != known) {
    ROS_INFO("simulator: step listener '%s' joined (%zu listening)", name.c_str(),
             listeners_->size());
  }
  wake_.notify_all();
}

// Runs until Stop() or ROS shuts down. A publish racing with the manager's
// shutdown may throw; the loop then ends quietly, since nothing is listening any more.
void SimulatorLoop::Loop() {
  try {
    RunSteps();
  } catch (const std::exception& e) {
    if (!ros::isShuttingDown()) ROS_ERROR("simulator: step loop stopped: %s", e.what());
  }
}

void SimulatorLoop::RunSteps() {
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
      ++counts_.watchdog_resends;
      ROS_WARN_THROTTLE(5.0, "simulator: no command for step %ld after %.2f s wall, re-sending",
                        static_cast<long>(sim_->step()), config_.watchdog_timeout_s);
      PublishStep();
      continue;
    }
    if (HoldForListeners()) {
      wake_.wait_for(lock, std::chrono::milliseconds(10));
      continue;
    }
    if (HoldForRemoteSubscribers(&lock, config_.remote_subscribers.max_lag_messages)) {
      wake_.wait_for(lock, std::chrono::milliseconds(2));
      continue;
    }
    Vec2 u = command_;
    if (action == sim::GateAction::kAdvanceWithoutCommand) {
      ++counts_.watchdog_advances;
      ROS_WARN_THROTTLE(5.0, "simulator: step %ld advanced without a command (watchdog)",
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
      DrainListeners(&lock);
      DrainRemoteSubscribers(&lock);
      ROS_INFO("simulator: reached max_sim_time_s %.1f at step %ld (%d collisions)",
               config_.max_sim_time_s, static_cast<long>(sim_->step()), sim_->collisions());
      if (config_.shutdown_at_end) ros::requestShutdown();
      return;
    }
    PublishStep();
  }
}

// Whether the next step must wait for a step listener (simulator/step_ack) that is too far
// behind; one that held the loop for step_listeners/timeout_s is dropped. With mutex_ held.
bool SimulatorLoop::HoldForListeners() {
  std::vector<std::string> dropped;
  const bool holds = listeners_->Holds(sim_->step() + 1, ros::WallTime::now().toSec(), &dropped);
  for (const std::string& name : dropped) {
    ROS_WARN(
        "simulator: step listener '%s' acked nothing for %.1f s while %d steps behind; "
        "no longer waiting for it",
        name.c_str(), config_.step_listeners.timeout_s, config_.step_listeners.max_lag_steps);
  }
  return holds;
}

// Whether the next step must wait for a subscriber outside the manager that has read less than
// all but `max_lag` of the messages queued for it. Asks the subscribers that may be behind for
// their counts, with mutex_ released (a call takes about a millisecond, and a stopped node up to
// remote_subscribers/timeout_s); called with it held.
bool SimulatorLoop::HoldForRemoteSubscribers(std::unique_lock<std::mutex>* lock,
                                             std::int64_t max_lag) {
  if (!config_.remote_subscribers.pace) return false;
  const double now_s = ros::WallTime::now().toSec();
  // With no remote subscriber known, roscpp's links are scanned every 20 ms wall, not every step:
  // a subscriber that joins meanwhile is a few steps behind at most, far within its queue.
  if (remote_->size() == 0 && max_lag > 0 && now_s - remote_scan_s_ < 0.02) return false;
  remote_scan_s_ = now_s;
  lock->unlock();
  remote_->OnSent(remote_links_.Sent());
  const double answer_s = std::min(1.0, config_.remote_subscribers.timeout_s);
  for (const std::string& node : remote_->NodesToAsk(now_s, max_lag)) {
    std::vector<sim::RemoteLinkCount> received;
    std::string error;
    if (!remote_links_.Ask(node, answer_s, &received, &error)) {
      ROS_WARN("simulator: remote subscriber %s: %s; not waiting for it", node.c_str(),
               error.c_str());
      remote_->OnNoAnswer(node, ros::WallTime::now().toSec());
      continue;
    }
    for (const sim::RemoteLinkCount& d : remote_->OnReceived(node, received)) {
      ROS_WARN("simulator: remote subscriber %s dropped %ld messages on %s (its queue was full)",
               node.c_str(), static_cast<long>(d.dropped), d.topic.c_str());
    }
  }
  std::vector<std::string> ignored;
  const bool holds = remote_->Holds(ros::WallTime::now().toSec(), &ignored);
  lock->lock();
  for (const std::string& node : ignored) {
    ++counts_.remote_subscribers_ignored;
    ROS_WARN("simulator: remote subscriber %s read nothing for %.1f s while more than %d "
             "messages behind; no longer waiting for it",
             node.c_str(), config_.remote_subscribers.timeout_s,
             config_.remote_subscribers.max_lag_messages);
  }
  counts_.remote_subscribers = static_cast<unsigned>(remote_links_.nodes());
  counts_.remote_messages_dropped = static_cast<std::uint64_t>(remote_->messages_dropped());
  return holds;
}

// At the end of a run: while a step listener still at work (one that acked within the last
// second) has not taken in the step before the last (the metrics nodelet completes a step when
// the next one begins, and the last one when the run ends), for at most step_listeners/timeout_s.
// What it publishes for those steps then still reaches the recorders before the shutdown.
void SimulatorLoop::DrainListeners(std::unique_lock<std::mutex>* lock) {
  const double deadline_s = ros::WallTime::now().toSec() + config_.step_listeners.timeout_s;
  while (running_ && ros::WallTime::now().toSec() < deadline_s &&
         listeners_->Catching(sim_->step() - 1, ros::WallTime::now().toSec(), 1.0)) {
    wake_.wait_for(*lock, std::chrono::milliseconds(5));
  }
}

// At the end of a run: until every remote subscriber has read every message queued for it (or
// remote_subscribers/timeout_s), so that a recorder beside the launch gets the last steps too.
void SimulatorLoop::DrainRemoteSubscribers(std::unique_lock<std::mutex>* lock) {
  const double deadline_s = ros::WallTime::now().toSec() + config_.remote_subscribers.timeout_s;
  while (running_ && ros::WallTime::now().toSec() < deadline_s) {
    HoldForRemoteSubscribers(lock, 0);
    if (remote_->max_lag() == 0) return;
    wake_.wait_for(*lock, std::chrono::milliseconds(2));
  }
}

// Step 0 waits for a command publisher (lockstep) and for `min_status_subscribers` listeners
// on simulator/status (a recorder) and `min_step_listeners` on simulator/step_ack, so the first
// steps reach everyone who should see them; then for the in-process links to come up.
void SimulatorLoop::WaitForPipeline() {
  auto listening = [this] {
    std::lock_guard<std::mutex> lock(mutex_);
    return listeners_->size();
  };
  auto commands = [this] { return command_publishers_(); };
  auto ready = [&] {
    return static_cast<int>(listening()) >= config_.min_step_listeners &&
           (!config_.lockstep || commands() > 0) &&
           static_cast<int>(outputs_->status_subscribers()) >= config_.min_status_subscribers &&
           RemoteSubscribersSettled();
  };
  const std::vector<std::string> pending = ros_ring::WaitForPipeline(
      ready, [this] { return running_ && ros::ok(); }, config_.startup_timeout_s,
      config_.startup_settle_s);
  for (const std::string& topic : pending) {
    ROS_WARN("simulator: starting while '%s' has no connected publisher in this manager",
             topic.c_str());
  }
  if (!ready()) {
    ROS_WARN(
        "simulator: pipeline not ready after %.1f s (command publishers: %u, status "
        "subscribers: %u of %d, step listeners: %zu of %d, remote subscribers: %d of %d); "
        "starting anyway",
        config_.startup_timeout_s, commands(), outputs_->status_subscribers(),
        config_.min_status_subscribers, listening(), config_.min_step_listeners, RemoteNodes(),
        config_.min_remote_subscribers);
  }
}

// Nodes outside the manager subscribed to one of its topics (before step 0: loop thread only).
int SimulatorLoop::RemoteNodes() {
  remote_links_.Sent();
  return static_cast<int>(remote_links_.nodes());
}

// Whether min_remote_subscribers nodes outside the manager subscribe, and their links have not
// changed for startup_settle_s: `rosbag record -a` subscribes topic by topic, and under load
// that takes longer than one settle time, so "the first link is up" is not enough.
//
// A node on sim time blocks until /clock gives a valid time, and `rosbag record` subscribes to
// nothing before that: until enough remote nodes subscribe, /clock is published every 0.5 s
// wall at the step before step 0 (start_time_s - dt_s), a time no step has, so nothing of a
// step's is repeated (a recorder may record one such /clock before step 0's).
bool SimulatorLoop::RemoteSubscribersSettled() {
  if (config_.min_remote_subscribers == 0) return true;
  const double now_s = ros::WallTime::now().toSec();
  if (RemoteNodes() < config_.min_remote_subscribers) {
    if (now_s - pre_start_clock_s_ >= 0.5) {
      pre_start_clock_s_ = now_s;
      outputs_->PublishClock(ros::Time(std::max(1e-3, config_.start_time_s - config_.sim.dt_s)));
    }
    return false;
  }
  return now_s - remote_links_.links_changed_s() >=
         std::max(0.5, config_.startup_settle_s);
}

// Called with mutex_ held.
void SimulatorLoop::PublishStep() {
  const ros::Time stamp = stamps_.StampOf(sim_->step());
  if (!step_msgs_ || step_msgs_->step != sim_->step()) {
    step_msgs_ = ros_msgs::MakeSimulatorStepMessages(stamp, config_, sim_.get(), last_command_,
                                                     &ranges_, &observed_);
    LogKidnaps();
  }
  outputs_->Publish(*step_msgs_, ros_msgs::MakeSimulatorStatus(stamp, *sim_, counts_, *listeners_));
  gate_->OnPublished(sim_->step(), ros::WallTime::now().toSec());
}

void SimulatorLoop::LogKidnaps() {
  for (const std::size_t i : sim_->active_faults()) {
    const sim::Fault& f = sim_->faults().faults()[i];
    if (f.kind != sim::FaultKind::kKidnap) continue;
    ROS_INFO("simulator: faults[%zu] kidnap at %.2f s: the robot is now at (%.2f, %.2f)", i,
             sim_->time_s(), f.to.x(), f.to.y());
  }
}

}  // namespace entropy_explorer::ros_sim
