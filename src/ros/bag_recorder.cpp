#include "entropy_explorer/ros/bag_recorder.h"

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/LaserScan.h>
#include <sys/stat.h>

#include <cstdio>
#include <utility>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/ControllerStatus.h"
#include "entropy_explorer/ExplorationStatus.h"
#include "entropy_explorer/LocalizationStatus.h"
#include "entropy_explorer/MapStep.h"
#include "entropy_explorer/Metrics.h"
#include "entropy_explorer/PlannerStatus.h"
#include "entropy_explorer/SimulatorStatus.h"

namespace entropy_explorer::ros_recorder {
namespace {

std::string StripSlash(const std::string& s) {
  return !s.empty() && s.front() == '/' ? s.substr(1) : s;
}

}  // namespace

std::vector<TopicToRecord> SubscriptionOrder(const std::vector<std::string>& topics) {
  std::map<std::string, std::string> type_of;
  for (const auto& t : ros_params::RecordableTopics()) type_of[StripSlash(t.name)] = t.type;
  std::vector<TopicToRecord> order;
  for (const std::string& t : topics) {
    if (StripSlash(t) != "simulator/status") order.push_back({t, type_of[StripSlash(t)]});
  }
  for (const std::string& t : topics) {
    if (StripSlash(t) == "simulator/status") order.push_back({t, type_of[StripSlash(t)]});
  }
  return order;
}

std::string ActiveBagPath(const std::string& bag) { return bag + ".active"; }

const std::map<std::string, BagRecorder::SubscribeFn>& BagRecorder::SubscribersByType() {
  static const std::map<std::string, SubscribeFn> kByType = {
      {"rosgraph_msgs/Clock", &BagRecorder::SubscribeAs<rosgraph_msgs::Clock>},
      {"tf2_msgs/TFMessage", &BagRecorder::SubscribeAs<tf2_msgs::TFMessage>},
      {"sensor_msgs/LaserScan", &BagRecorder::SubscribeAs<sensor_msgs::LaserScan>},
      {"nav_msgs/Odometry", &BagRecorder::SubscribeAs<nav_msgs::Odometry>},
      {"nav_msgs/OccupancyGrid", &BagRecorder::SubscribeAs<nav_msgs::OccupancyGrid>},
      {"nav_msgs/Path", &BagRecorder::SubscribeAs<nav_msgs::Path>},
      {"geometry_msgs/PoseWithCovarianceStamped",
       &BagRecorder::SubscribeAs<geometry_msgs::PoseWithCovarianceStamped>},
      {"geometry_msgs/PoseArray", &BagRecorder::SubscribeAs<geometry_msgs::PoseArray>},
      {"geometry_msgs/PoseStamped", &BagRecorder::SubscribeAs<geometry_msgs::PoseStamped>},
      {"geometry_msgs/TwistStamped", &BagRecorder::SubscribeAs<geometry_msgs::TwistStamped>},
      {"geometry_msgs/Twist", &BagRecorder::SubscribeAs<geometry_msgs::Twist>},
      {"visualization_msgs/MarkerArray",
       &BagRecorder::SubscribeAs<visualization_msgs::MarkerArray>},
      {"entropy_explorer/BeaconObservations", &BagRecorder::SubscribeAs<BeaconObservations>},
      {"entropy_explorer/BeaconMap", &BagRecorder::SubscribeAs<BeaconMap>},
      {"entropy_explorer/SimulatorStatus", &BagRecorder::SubscribeAs<SimulatorStatus>},
      {"entropy_explorer/LocalizationStatus", &BagRecorder::SubscribeAs<LocalizationStatus>},
      {"entropy_explorer/MapStep", &BagRecorder::SubscribeAs<MapStep>},
      {"entropy_explorer/ExplorationStatus", &BagRecorder::SubscribeAs<ExplorationStatus>},
      {"entropy_explorer/PlannerStatus", &BagRecorder::SubscribeAs<PlannerStatus>},
      {"entropy_explorer/ControllerStatus", &BagRecorder::SubscribeAs<ControllerStatus>},
      {"entropy_explorer/Metrics", &BagRecorder::SubscribeAs<Metrics>},
  };
  return kByType;
}

BagRecorder::BagRecorder(const ros_params::RecorderConfig& config, WriteErrorFn on_write_error)
    : bag_path_(config.bag),
      active_path_(ActiveBagPath(config.bag)),
      queue_size_(static_cast<std::uint32_t>(config.queue_size)),
      on_write_error_(std::move(on_write_error)) {
  bag_.open(active_path_, rosbag::bagmode::Write);
  bag_.setCompression(config.compression == "lz4"   ? rosbag::compression::LZ4
                      : config.compression == "bz2" ? rosbag::compression::BZ2
                                                    : rosbag::compression::Uncompressed);
  bag_.setChunkThreshold(static_cast<std::uint32_t>(config.chunk_size_kb) * 1024u);
  open_ = true;
}

bool BagRecorder::CanSubscribe(const std::string& type) {
  return SubscribersByType().count(type) > 0;
}

bool BagRecorder::Subscribe(ros::NodeHandle& nh, const TopicToRecord& topic,
                            ros::CallbackQueue* queue) {
  const auto fn = SubscribersByType().find(topic.type);
  if (fn == SubscribersByType().end()) return false;
  subs_.push_back((this->*(fn->second))(nh, topic.name, queue));
  return true;
}

template <class M>
ros::Subscriber BagRecorder::SubscribeAs(ros::NodeHandle& nh, const std::string& name,
                                         ros::CallbackQueue* queue) {
  const std::string topic = nh.resolveName(name);
  ros::SubscribeOptions ops;
  ops.template initByFullCallbackType<const ros::MessageEvent<M const>&>(
      name, queue_size_,
      [this, topic](const ros::MessageEvent<M const>& event) { Write(topic, event); });
  ops.callback_queue = queue;
  return nh.subscribe(ops);
}

void BagRecorder::ShutdownSubscriptions() {
  for (ros::Subscriber& s : subs_) s.shutdown();
}

std::optional<BagCloseReport> BagRecorder::Close() {
  if (!open_) return std::nullopt;
  open_ = false;
  BagCloseReport report;
  report.written = written_;
  report.failed = failed_;
  report.topics = headers_.size();
  try {
    bag_.close();
  } catch (const rosbag::BagException& e) {
    report.error = "closing " + active_path_ + " failed: " + e.what();
    return report;
  }
  if (std::rename(active_path_.c_str(), bag_path_.c_str()) != 0) {
    report.error = "could not rename " + active_path_ + " to " + bag_path_;
    return report;
  }
  struct stat st {};
  report.size_mb = stat(bag_path_.c_str(), &st) == 0 ? st.st_size / 1e6 : 0.0;
  return report;
}

}  // namespace entropy_explorer::ros_recorder
