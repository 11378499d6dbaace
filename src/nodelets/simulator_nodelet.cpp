// Simulator nodelet: owns sim time, steps the plant in lockstep with the pipeline (SPEC section 5)
// and publishes /clock, tf, odom, ground_truth, scan, beacons/observed and simulator/status. The
// step loop (ros_sim::SimulatorLoop) runs on its own thread; this nodelet loads the world and
// the faults and hands it the commands, the listeners' acks and the reset service.
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/Header.h>
#include <std_srvs/Trigger.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <string>

#include "entropy_explorer/ros/simulator_loop.h"
#include "entropy_explorer/ros/simulator_params.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer {

class SimulatorNodelet : public nodelet::Nodelet {
 public:
  ~SimulatorNodelet() override {
    if (loop_) loop_->Stop();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::unique_ptr<sim::Simulator> sim;
    try {
      config_ = ros_params::LoadSimulatorNodeConfig(pnh);
      world::World world = ros_params::LoadWorldOrThrow(config_.world_file);
      sim::FaultSchedule faults =
          ros_params::LoadFaultsOrThrow(config_.faults_file, world, config_.sim.robot_radius_m);
      sim = std::make_unique<sim::Simulator>(std::move(world), config_.sim, std::move(faults));
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    loop_ = std::make_unique<ros_sim::SimulatorLoop>(config_, std::move(sim), nh, [this] {
      return cmd_sub_.getNumPublishers() + cmd_stamped_sub_.getNumPublishers();
    });
    cmd_sub_ = nh.subscribe("cmd_vel", 10, &SimulatorNodelet::OnTwist, this);
    cmd_stamped_sub_ = nh.subscribe("cmd_vel_stamped", 10, &SimulatorNodelet::OnTwistStamped, this);
    ack_sub_ = nh.subscribe("simulator/step_ack", ros_topics::kPerStepQueue,
                            &SimulatorNodelet::OnStepAck, this);
    reset_srv_ = pnh.advertiseService("reset", &SimulatorNodelet::OnReset, this);
    const sim::Simulator& s = loop_->simulator();
    NODELET_INFO("simulator: world '%s' (%s), seed %lu, dt %.3f s, %s, real_time_factor %.2f",
                 s.world().name.c_str(), config_.world_file.c_str(),
                 static_cast<unsigned long>(config_.sim.seed), config_.sim.dt_s,
                 config_.lockstep ? "lockstep" : "free-running", config_.real_time_factor);
    if (!s.faults().empty()) {
      NODELET_INFO("simulator: %zu faults from %s", s.faults().faults().size(),
                   config_.faults_file.c_str());
    }
    loop_->Start();
  }

  void OnTwist(const geometry_msgs::Twist::ConstPtr& msg) {
    // Plain Twist answers the current step only when no stamped controller is connected.
    const bool as_answer = cmd_stamped_sub_.getNumPublishers() == 0;
    loop_->Accept(Vec2(msg->linear.x, msg->linear.y), as_answer ? -1 : -2);
  }
  void OnTwistStamped(const geometry_msgs::TwistStamped::ConstPtr& msg) {
    loop_->Accept(Vec2(msg->twist.linear.x, msg->twist.linear.y),
                  loop_->clock().StepOf(msg->header.stamp));
  }

  // A listener's ack (SPEC section 5): header.stamp = the newest step whose messages it has all
  // taken in (0 = none yet: it is joining), header.frame_id = its name, unique per publisher.
  void OnStepAck(const ros::MessageEvent<const std_msgs::Header>& event) {
    const std_msgs::Header& ack = *event.getConstMessage();
    loop_->OnAck(event.getPublisherName() + "/" + ack.frame_id, ack.stamp);
  }

  bool OnReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    loop_->RequestReset();
    res.success = true;
    res.message = "simulator reset to step 0 at the world's start";
    return true;
  }

  ros_params::SimulatorNodeConfig config_;
  std::unique_ptr<ros_sim::SimulatorLoop> loop_;
  ros::Subscriber cmd_sub_, cmd_stamped_sub_, ack_sub_;
  ros::ServiceServer reset_srv_;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::SimulatorNodelet, nodelet::Nodelet)
