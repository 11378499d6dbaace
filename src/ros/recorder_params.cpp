#include "entropy_explorer/ros/recorder_params.h"

#include <set>

#include "entropy_explorer/ros/params.h"

namespace entropy_explorer::ros_params {
namespace {

std::string StripSlash(const std::string& s) {
  return !s.empty() && s.front() == '/' ? s.substr(1) : s;
}

std::string RecordableNames() {
  std::string names;
  for (const RecordableTopic& t : RecordableTopics()) names += (names.empty() ? "" : ", ") + t.name;
  return names;
}

}  // namespace

const std::vector<RecordableTopic>& RecordableTopics() {
  static const std::vector<RecordableTopic> kTopics = {
      {"/clock", "rosgraph_msgs/Clock", true},
      {"/tf", "tf2_msgs/TFMessage", true},
      {"/tf_static", "tf2_msgs/TFMessage", true},
      {"scan", "sensor_msgs/LaserScan", true},
      {"beacons/observed", "entropy_explorer/BeaconObservations", true},
      {"odom", "nav_msgs/Odometry", true},
      {"ground_truth", "nav_msgs/Odometry", true},
      {"simulator/status", "entropy_explorer/SimulatorStatus", true},
      {"world/markers", "visualization_msgs/MarkerArray", true},
      {"pose", "geometry_msgs/PoseWithCovarianceStamped", true},
      {"particles", "geometry_msgs/PoseArray", true},
      {"beacons/map", "entropy_explorer/BeaconMap", true},
      {"localization/status", "entropy_explorer/LocalizationStatus", true},
      {"map", "nav_msgs/OccupancyGrid", true},
      {"mapping/step", "entropy_explorer/MapStep", true},
      {"exploration/goal", "geometry_msgs/PoseStamped", true},
      {"exploration/status", "entropy_explorer/ExplorationStatus", true},
      {"plan", "nav_msgs/Path", true},
      {"planner/status", "entropy_explorer/PlannerStatus", true},
      {"cmd_vel_stamped", "geometry_msgs/TwistStamped", true},
      {"cmd_vel", "geometry_msgs/Twist", true},
      {"controller/status", "entropy_explorer/ControllerStatus", false},
      {"metrics", "entropy_explorer/Metrics", true},
      {"map_entropy", "nav_msgs/OccupancyGrid", false},
      {"beacons/markers", "visualization_msgs/MarkerArray", false},
      {"octomap/occupied_cells", "visualization_msgs/MarkerArray", false},
      {"exploration/entropy", "nav_msgs/OccupancyGrid", false},
      {"exploration/gradient", "nav_msgs/OccupancyGrid", false},
      {"exploration/visit", "nav_msgs/OccupancyGrid", false},
      {"exploration/score", "nav_msgs/OccupancyGrid", false},
  };
  return kTopics;
}

std::vector<std::string> DefaultRecordedTopics() {
  std::vector<std::string> names;
  for (const RecordableTopic& t : RecordableTopics()) {
    if (t.by_default) names.push_back(t.name);
  }
  return names;
}

ValidationErrors RecorderConfig::Validate() const {
  ValidationErrors e;
  if (bag.empty()) e.push_back("bag is required (path of the bag to write)");
  if (topics.empty()) e.push_back("topics must name at least one topic");
  std::set<std::string> known, seen;
  for (const RecordableTopic& t : RecordableTopics()) known.insert(StripSlash(t.name));
  for (const std::string& topic : topics) {
    const std::string key = StripSlash(topic);
    if (known.count(key) == 0) {
      e.push_back("topics: '" + topic + "' is not recordable; the recordable topics are " +
                  RecordableNames());
    } else if (!seen.insert(key).second) {
      e.push_back("topics: '" + topic + "' is listed twice");
    }
  }
  if (compression != "lz4" && compression != "bz2" && compression != "none") {
    e.push_back("compression must be one of lz4, bz2, none; got '" + compression + "'");
  }
  if (chunk_size_kb < 1) e.push_back("chunk_size_kb must be >= 1, got " + std::to_string(chunk_size_kb));
  if (queue_size < 0) {
    e.push_back("queue_size must be >= 0 (0 = unbounded), got " + std::to_string(queue_size));
  }
  return e;
}

RecorderConfig LoadRecorderConfig(const ros::NodeHandle& pnh) {
  RecorderConfig c;
  ValidationErrors e;
  Read(pnh, "bag", &c.bag, &e);
  Read(pnh, "topics", &c.topics, &e);
  Read(pnh, "compression", &c.compression, &e);
  Read(pnh, "chunk_size_kb", &c.chunk_size_kb, &e);
  Read(pnh, "queue_size", &c.queue_size, &e);
  const ValidationErrors v = c.Validate();
  e.insert(e.end(), v.begin(), v.end());
  ThrowIfInvalid("recorder (" + pnh.getNamespace() + ")", e);
  return c;
}

}  // namespace entropy_explorer::ros_params
