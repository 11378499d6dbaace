#pragma once

#include <ros/node_handle.h>
#include <ros/time.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "entropy_explorer/core/sim/lockstep_gate.h"
#include "entropy_explorer/core/sim/remote_subscribers.h"
#include "entropy_explorer/core/sim/simulator.h"
#include "entropy_explorer/core/sim/step_listeners.h"
#include "entropy_explorer/ros/simulator_messages.h"
#include "entropy_explorer/ros/simulator_outputs.h"
#include "entropy_explorer/ros/remote_links.h"
#include "entropy_explorer/ros/simulator_params.h"

namespace entropy_explorer::ros_sim {

/// The simulator's step loop, on a thread of its own: waits for the pipeline, then publishes a
/// step, waits for the lockstep gate (the command for the step, pacing, the watchdog's
/// re-sends), for step listeners that are too far behind and for subscribers outside the
/// manager that have not read enough of what was sent (sim::RemoteSubscribers), steps the plant, until
/// max_sim_time_s or Stop(). Commands, acks and resets come in from ROS callbacks on other
/// threads; every entry point is thread-safe.
class SimulatorLoop {
 public:
  /// `command_publishers()`: how many publishers the simulator's command topics have (a
  /// lockstep start waits for one). Advertises the simulator's topics on `nh`.
  SimulatorLoop(const ros_params::SimulatorNodeConfig& config, std::unique_ptr<sim::Simulator> sim,
                ros::NodeHandle& nh, std::function<unsigned()> command_publishers);
  /// Stops the loop and joins its thread.
  ~SimulatorLoop();

  void Start();
  void Stop();
  /// A command for step `for_step`: -1 = the current one, -2 = none (only the latest command).
  /// Refused (and counted) when not finite or faster than max_command_speed_mps.
  void Accept(const Vec2& u, std::int64_t for_step);
  /// A step listener `name` has taken in every message of the step at `stamp` (0 = joining).
  void OnAck(const std::string& name, const ros::Time& stamp);
  /// Back to step 0 at the world's start, at the loop's next turn.
  void RequestReset();

  const ros_msgs::StepClock& clock() const { return stamps_; }
  const sim::Simulator& simulator() const { return *sim_; }

 private:
  void Loop();
  void RunSteps();
  bool HoldForListeners();
  bool HoldForRemoteSubscribers(std::unique_lock<std::mutex>* lock, std::int64_t max_lag);
  void DrainRemoteSubscribers(std::unique_lock<std::mutex>* lock);
  void DrainListeners(std::unique_lock<std::mutex>* lock);
  int RemoteNodes();
  bool RemoteSubscribersSettled();
  void WaitForPipeline();
  void PublishStep();
  void LogKidnaps();

  const ros_params::SimulatorNodeConfig config_;
  std::unique_ptr<sim::Simulator> sim_;
  std::unique_ptr<sim::LockstepGate> gate_;
  std::unique_ptr<sim::StepListeners> listeners_;
  // Touched by the loop thread only (the ROS callbacks never do), so used without mutex_.
  std::unique_ptr<sim::RemoteSubscribers> remote_;
  RemoteLinks remote_links_;
  double pre_start_clock_s_ = 0.0;  // wall time /clock was last published before step 0
  double remote_scan_s_ = 0.0;      // wall time roscpp's remote links were last scanned
  ros_msgs::StepClock stamps_;
  std::unique_ptr<ros_msgs::SimulatorOutputs> outputs_;
  std::unique_ptr<ros_msgs::SimulatorStepMessages> step_msgs_;
  std::function<unsigned()> command_publishers_;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread loop_;
  std::atomic<bool> running_{false};
  bool reset_requested_ = false;
  Vec2 command_ = Vec2::Zero();
  Vec2 last_command_ = Vec2::Zero();
  std::int64_t command_step_ = 0;
  ros_msgs::SimulatorCounts counts_;
  std::vector<float> ranges_;
  std::vector<Vec2> observed_;
};

}  // namespace entropy_explorer::ros_sim
