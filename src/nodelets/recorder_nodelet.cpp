// Recorder nodelet: off the lockstep ring, writes the run's topics into a bag from inside the
// manager. Typed subscriptions get every message as the publisher's shared pointer (no copy, no
// TCP), into unbounded queues, so a lockstep run loses nothing however fast it goes. Each
// message is written at its own stamp (sim time), so the bag's time is the run's time.
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/exceptions.h>

#include <atomic>
#include <memory>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <stdexcept>
#include <thread>

#include "entropy_explorer/ros/bag_recorder.h"
#include "entropy_explorer/ros/recorder_params.h"

namespace entropy_explorer {

class RecorderNodelet : public nodelet::Nodelet {
 public:
  // The manager unloads its nodelets after ros::shutdown(): every message published before
  // that is already in queue_ (intra-process delivery enqueues at publish time), so draining
  // it here puts the run's last step in the bag before the bag is closed.
  ~RecorderNodelet() override { Close(); }

 private:
  void onInit() override {
    try {
      config_ = ros_params::LoadRecorderConfig(getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    try {
      bag_ = std::make_unique<ros_recorder::BagRecorder>(
          config_, [this](const std::string& topic, std::uint64_t failed, const std::string& what) {
            NODELET_ERROR_THROTTLE(1.0, "recorder: writing %s failed (%lu so far): %s",
                                   topic.c_str(), static_cast<unsigned long>(failed), what.c_str());
          });
    } catch (const rosbag::BagException& e) {
      NODELET_FATAL("recorder: cannot write the bag '%s': %s",
                    ros_recorder::ActiveBagPath(config_.bag).c_str(), e.what());
      throw;
    }
    for (const ros_recorder::TopicToRecord& topic :
         ros_recorder::SubscriptionOrder(config_.topics)) {
      if (bag_->Subscribe(getNodeHandle(), topic, &queue_)) continue;
      NODELET_FATAL("recorder: no subscriber for topic '%s' of type '%s'", topic.name.c_str(),
                    topic.type.c_str());
      throw std::logic_error("recorder: RecordableTopics() lists a type it cannot subscribe to");
    }
    running_ = true;
    writer_ = std::thread([this] {
      while (running_) queue_.callAvailable(ros::WallDuration(0.05));
    });
    NODELET_INFO("recorder: %zu topics (%s) to %s", config_.topics.size(),
                 config_.compression.c_str(), config_.bag.c_str());
  }

  void Close() {
    running_ = false;
    if (writer_.joinable()) writer_.join();
    if (!bag_) return;
    // Bounded: a nodelet unloaded while the run goes on keeps receiving.
    for (int i = 0; i < 100 && !queue_.isEmpty(); ++i) queue_.callAvailable();
    bag_->ShutdownSubscriptions();
    const std::optional<ros_recorder::BagCloseReport> report = bag_->Close();
    if (!report) return;
    if (!report->error.empty()) {
      NODELET_ERROR("recorder: %s", report->error.c_str());
      return;
    }
    NODELET_INFO("recorder: %s closed: %lu messages on %zu topics, %.1f MB, %lu write failures",
                 config_.bag.c_str(), static_cast<unsigned long>(report->written), report->topics,
                 report->size_mb, static_cast<unsigned long>(report->failed));
  }

  ros_params::RecorderConfig config_;
  ros::CallbackQueue queue_;
  // After queue_: its subscriptions are destroyed before the queue they use.
  std::unique_ptr<ros_recorder::BagRecorder> bag_;
  std::atomic<bool> running_{false};
  std::thread writer_;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::RecorderNodelet, nodelet::Nodelet)
