#pragma once

#include <ros/callback_queue.h>
#include <ros/message_event.h>
#include <ros/node_handle.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "entropy_explorer/ros/recorder_params.h"

namespace entropy_explorer::ros_recorder {

/// A topic to record: its name as configured and its type from RecordableTopics() (empty when
/// the name is not recordable).
struct TopicToRecord {
  std::string name;
  std::string type;
};

/// `topics` (names from RecordableTopics(), with or without a leading '/') in the order to
/// subscribe them: simulator/status last, since the simulator waits for a listener on it before
/// step 0, which then means every other subscription of the recorder exists too.
std::vector<TopicToRecord> SubscriptionOrder(const std::vector<std::string>& topics);

/// The name a bag has while it is written: `bag + ".active"`.
std::string ActiveBagPath(const std::string& bag);

/// The message's own time: its header stamp, the clock, the first transform or marker; zero
/// for a message that carries none (cmd_vel).
template <class M>
ros::Time OwnStamp(const M& m) {
  if constexpr (std::is_same_v<M, rosgraph_msgs::Clock>) {
    return m.clock;
  } else if constexpr (std::is_same_v<M, tf2_msgs::TFMessage>) {
    return m.transforms.empty() ? ros::Time() : m.transforms.front().header.stamp;
  } else if constexpr (std::is_same_v<M, visualization_msgs::MarkerArray>) {
    return m.markers.empty() ? ros::Time() : m.markers.front().header.stamp;
  } else if constexpr (ros::message_traits::HasHeader<M>::value) {
    return m.header.stamp;
  } else {
    return ros::Time();
  }
}

/// What BagRecorder::Close() did.
struct BagCloseReport {
  std::string error;  ///< empty when the bag was closed and renamed to its final name
  std::uint64_t written = 0;
  std::uint64_t failed = 0;  ///< writes rosbag refused
  std::size_t topics = 0;    ///< topics with at least one message
  double size_mb = 0.0;      ///< of the closed bag
};

/// A bag recorded from typed subscriptions in the same process: each message is written as the
/// publisher's shared pointer (no copy) at its own stamp (a message without one at the latest
/// stamp written so far), with the publisher's connection header (callerid, latching, so
/// playback latches the map). The bag is ActiveBagPath(bag) until Close() renames it.
/// Subscriptions queue their messages on the caller's callback queue; Write() runs on the one
/// thread that serves it, and Close() after that thread stopped. Not thread-safe otherwise.
class BagRecorder {
 public:
  /// Called on a refused write with the topic, the failures so far and rosbag's reason.
  using WriteErrorFn =
      std::function<void(const std::string& topic, std::uint64_t failed, const std::string& what)>;

  /// Opens ActiveBagPath(config.bag) for writing with config's compression and chunk size;
  /// throws rosbag::BagException when it cannot.
  BagRecorder(const ros_params::RecorderConfig& config, WriteErrorFn on_write_error);

  /// True when a message of type `type` can be recorded (a subscriber exists for it).
  static bool CanSubscribe(const std::string& type);

  /// Subscribes `topic` on `nh` with config.queue_size (0 = unbounded), its callbacks on
  /// `queue`; the bag's topic is the resolved name. False when its type has no subscriber.
  bool Subscribe(ros::NodeHandle& nh, const TopicToRecord& topic, ros::CallbackQueue* queue);
  /// Shuts every subscription down.
  void ShutdownSubscriptions();

  /// Writes one message of `topic` (ignored once closed).
  template <class M>
  void Write(const std::string& topic, const ros::MessageEvent<M const>& event);

  /// Closes the bag and renames it to config.bag; nullopt when it was already closed.
  std::optional<BagCloseReport> Close();

  const std::string& active_path() const { return active_path_; }

 private:
  using SubscribeFn = ros::Subscriber (BagRecorder::*)(ros::NodeHandle&, const std::string&,
                                                       ros::CallbackQueue*);
  /// The subscriber of each recordable message type.
  static const std::map<std::string, SubscribeFn>& SubscribersByType();
  template <class M>
  ros::Subscriber SubscribeAs(ros::NodeHandle& nh, const std::string& name,
                              ros::CallbackQueue* queue);
  template <class M>
  static boost::shared_ptr<ros::M_string> ConnectionHeader(const ros::MessageEvent<M const>& e);

  std::string bag_path_;
  std::string active_path_;
  std::uint32_t queue_size_ = 0;
  WriteErrorFn on_write_error_;
  rosbag::Bag bag_;
  bool open_ = false;
  std::vector<ros::Subscriber> subs_;
  ros::Time latest_;
  std::map<std::string, boost::shared_ptr<ros::M_string>> headers_;
  std::uint64_t written_ = 0;
  std::uint64_t failed_ = 0;
};

template <class M>
void BagRecorder::Write(const std::string& topic, const ros::MessageEvent<M const>& event) {
  if (!open_) return;
  const boost::shared_ptr<M const> msg = event.getConstMessage();
  ros::Time time = OwnStamp(*msg);
  if (time.isZero()) {
    time = latest_;
  } else if (time > latest_) {
    latest_ = time;
  }
  if (time < ros::TIME_MIN) time = ros::TIME_MIN;
  boost::shared_ptr<ros::M_string>& header = headers_[topic];
  if (!header) header = ConnectionHeader<M>(event);
  try {
    bag_.write(topic, time, msg, header);
    ++written_;
  } catch (const rosbag::BagException& e) {
    ++failed_;
    if (on_write_error_) on_write_error_(topic, failed_, e.what());
  }
}

// The type fields the bag needs are added to the publisher's header.
template <class M>
boost::shared_ptr<ros::M_string> BagRecorder::ConnectionHeader(
    const ros::MessageEvent<M const>& e) {
  auto header = boost::make_shared<ros::M_string>();
  if (e.getConnectionHeaderPtr()) *header = *e.getConnectionHeaderPtr();
  (*header)["type"] = ros::message_traits::datatype<M>();
  (*header)["md5sum"] = ros::message_traits::md5sum<M>();
  (*header)["message_definition"] = ros::message_traits::definition<M>();
  if (header->count("callerid") == 0) (*header)["callerid"] = e.getPublisherName();
  return header;
}

}  // namespace entropy_explorer::ros_recorder
