// Recorder nodelet: off the lockstep ring, writes the run's topics into a bag from inside the
// manager. Typed subscriptions get every message as the publisher's shared pointer (no copy, no
// TCP), into unbounded queues, so a lockstep run loses nothing however fast it goes. Each
// message is written at its own stamp (sim time), so the bag's time is the run's time.
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <sys/stat.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <pluginlib/class_list_macros.hpp>
#include <thread>
#include <type_traits>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/ExplorationStatus.h"
#include "entropy_explorer/LocalizationStatus.h"
#include "entropy_explorer/MapStep.h"
#include "entropy_explorer/Metrics.h"
#include "entropy_explorer/PlannerStatus.h"
#include "entropy_explorer/SimulatorStatus.h"
#include "entropy_explorer/ros/recorder_params.h"

namespace entropy_explorer {
namespace {

// The message's own time: its header stamp, the clock, the first transform or marker; zero
// for a message that carries none (cmd_vel).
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

}  // namespace

class RecorderNodelet : public nodelet::Nodelet {
 public:
  // The manager unloads its nodelets after ros::shutdown(): every message published before
  // that is already in queue_ (intra-process delivery enqueues at publish time), so draining
  // it here puts the run's last step in the bag before the bag is closed.
  ~RecorderNodelet() override { Close(); }

 private:
  using SubscribeFn = ros::Subscriber (RecorderNodelet::*)(const std::string&);

  void onInit() override {
    try {
      config_ = ros_params::LoadRecorderConfig(getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    active_path_ = config_.bag + ".active";
    try {
      bag_.open(active_path_, rosbag::bagmode::Write);
    } catch (const rosbag::BagException& e) {
      NODELET_FATAL("recorder: cannot write the bag '%s': %s", active_path_.c_str(), e.what());
      throw;
    }
    bag_.setCompression(config_.compression == "lz4"   ? rosbag::compression::LZ4
                        : config_.compression == "bz2" ? rosbag::compression::BZ2
                                                       : rosbag::compression::Uncompressed);
    bag_.setChunkThreshold(static_cast<std::uint32_t>(config_.chunk_size_kb) * 1024u);
    open_ = true;

    std::map<std::string, std::string> type_of;
    for (const auto& t : ros_params::RecordableTopics()) type_of[StripSlash(t.name)] = t.type;
    // simulator/status last: the simulator waits for a listener on it before step 0, which
    // then means every other subscription of the recorder exists too.
    std::vector<std::string> order;
    for (const std::string& t : config_.topics) {
      if (StripSlash(t) != "simulator/status") order.push_back(t);
    }
    for (const std::string& t : config_.topics) {
      if (StripSlash(t) == "simulator/status") order.push_back(t);
    }
    for (const std::string& topic : order) {
      const auto fn = Subscribers().find(type_of[StripSlash(topic)]);
      if (fn == Subscribers().end()) {
        NODELET_FATAL("recorder: no subscriber for topic '%s' of type '%s'", topic.c_str(),
                      type_of[StripSlash(topic)].c_str());
        throw std::logic_error("recorder: RecordableTopics() lists a type it cannot subscribe to");
      }
      subs_.push_back((this->*(fn->second))(topic));
    }
    running_ = true;
    writer_ = std::thread([this] {
      while (running_) queue_.callAvailable(ros::WallDuration(0.05));
    });
    NODELET_INFO("recorder: %zu topics (%s) to %s", config_.topics.size(),
                 config_.compression.c_str(), config_.bag.c_str());
  }

  static std::string StripSlash(const std::string& s) {
    return !s.empty() && s.front() == '/' ? s.substr(1) : s;
  }

  static const std::map<std::string, SubscribeFn>& Subscribers() {
    static const std::map<std::string, SubscribeFn> kByType = {
        {"rosgraph_msgs/Clock", &RecorderNodelet::Subscribe<rosgraph_msgs::Clock>},
        {"tf2_msgs/TFMessage", &RecorderNodelet::Subscribe<tf2_msgs::TFMessage>},
        {"sensor_msgs/LaserScan", &RecorderNodelet::Subscribe<sensor_msgs::LaserScan>},
        {"nav_msgs/Odometry", &RecorderNodelet::Subscribe<nav_msgs::Odometry>},
        {"nav_msgs/OccupancyGrid", &RecorderNodelet::Subscribe<nav_msgs::OccupancyGrid>},
        {"nav_msgs/Path", &RecorderNodelet::Subscribe<nav_msgs::Path>},
        {"geometry_msgs/PoseWithCovarianceStamped",
         &RecorderNodelet::Subscribe<geometry_msgs::PoseWithCovarianceStamped>},
        {"geometry_msgs/PoseArray", &RecorderNodelet::Subscribe<geometry_msgs::PoseArray>},
        {"geometry_msgs/PoseStamped", &RecorderNodelet::Subscribe<geometry_msgs::PoseStamped>},
        {"geometry_msgs/TwistStamped", &RecorderNodelet::Subscribe<geometry_msgs::TwistStamped>},
        {"geometry_msgs/Twist", &RecorderNodelet::Subscribe<geometry_msgs::Twist>},
        {"visualization_msgs/MarkerArray",
         &RecorderNodelet::Subscribe<visualization_msgs::MarkerArray>},
        {"entropy_explorer/BeaconObservations", &RecorderNodelet::Subscribe<BeaconObservations>},
        {"entropy_explorer/BeaconMap", &RecorderNodelet::Subscribe<BeaconMap>},
        {"entropy_explorer/SimulatorStatus", &RecorderNodelet::Subscribe<SimulatorStatus>},
        {"entropy_explorer/LocalizationStatus", &RecorderNodelet::Subscribe<LocalizationStatus>},
        {"entropy_explorer/MapStep", &RecorderNodelet::Subscribe<MapStep>},
        {"entropy_explorer/ExplorationStatus", &RecorderNodelet::Subscribe<ExplorationStatus>},
        {"entropy_explorer/PlannerStatus", &RecorderNodelet::Subscribe<PlannerStatus>},
        {"entropy_explorer/Metrics", &RecorderNodelet::Subscribe<Metrics>},
    };
    return kByType;
  }

  template <class M>
  ros::Subscriber Subscribe(const std::string& name) {
    ros::NodeHandle& nh = getNodeHandle();
    const std::string topic = nh.resolveName(name);
    ros::SubscribeOptions ops;
    ops.template initByFullCallbackType<const ros::MessageEvent<M const>&>(
        name, static_cast<std::uint32_t>(config_.queue_size),
        [this, topic](const ros::MessageEvent<M const>& event) { Write(topic, event); });
    ops.callback_queue = &queue_;
    return nh.subscribe(ops);
  }

  // Runs on writer_ only (or in Close() after it stopped).
  template <class M>
  void Write(const std::string& topic, const ros::MessageEvent<M const>& event) {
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
      NODELET_ERROR_THROTTLE(1.0, "recorder: writing %s failed (%lu so far): %s", topic.c_str(),
                             static_cast<unsigned long>(failed_), e.what());
    }
  }

  // The publisher's connection header (callerid, latching, so playback latches the map), with
  // the type fields the bag needs.
  template <class M>
  static boost::shared_ptr<ros::M_string> ConnectionHeader(const ros::MessageEvent<M const>& e) {
    auto header = boost::make_shared<ros::M_string>();
    if (e.getConnectionHeaderPtr()) *header = *e.getConnectionHeaderPtr();
    (*header)["type"] = ros::message_traits::datatype<M>();
    (*header)["md5sum"] = ros::message_traits::md5sum<M>();
    (*header)["message_definition"] = ros::message_traits::definition<M>();
    if (header->count("callerid") == 0) (*header)["callerid"] = e.getPublisherName();
    return header;
  }

  void Close() {
    running_ = false;
    if (writer_.joinable()) writer_.join();
    if (!open_) return;
    // Bounded: a nodelet unloaded while the run goes on keeps receiving.
    for (int i = 0; i < 100 && !queue_.isEmpty(); ++i) queue_.callAvailable();
    for (ros::Subscriber& s : subs_) s.shutdown();
    open_ = false;
    try {
      bag_.close();
    } catch (const rosbag::BagException& e) {
      NODELET_ERROR("recorder: closing %s failed: %s", active_path_.c_str(), e.what());
      return;
    }
    if (std::rename(active_path_.c_str(), config_.bag.c_str()) != 0) {
      NODELET_ERROR("recorder: could not rename %s to %s", active_path_.c_str(),
                    config_.bag.c_str());
      return;
    }
    struct stat st {};
    const double mb = stat(config_.bag.c_str(), &st) == 0 ? st.st_size / 1e6 : 0.0;
    NODELET_INFO("recorder: %s closed: %lu messages on %zu topics, %.1f MB, %lu write failures",
                 config_.bag.c_str(), static_cast<unsigned long>(written_), headers_.size(), mb,
                 static_cast<unsigned long>(failed_));
  }

  ros_params::RecorderConfig config_;
  std::string active_path_;
  rosbag::Bag bag_;
  bool open_ = false;
  ros::CallbackQueue queue_;
  std::vector<ros::Subscriber> subs_;
  std::atomic<bool> running_{false};
  std::thread writer_;
  // Owned by writer_ (then by Close()).
  ros::Time latest_;
  std::map<std::string, boost::shared_ptr<ros::M_string>> headers_;
  std::uint64_t written_ = 0;
  std::uint64_t failed_ = 0;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::RecorderNodelet, nodelet::Nodelet)
