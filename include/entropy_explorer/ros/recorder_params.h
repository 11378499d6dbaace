#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::ros_params {

/// A topic the recorder nodelet knows how to subscribe to (typed, zero-copy in the manager).
struct RecordableTopic {
  std::string name;  ///< as subscribed: relative names follow the nodelet's namespace and remaps
  std::string type;  ///< ROS message type, for the documentation and error messages
  bool by_default;   ///< in the default `topics` list
};

/// Every topic the recorder can record, in the order of the default list. The default list is
/// the run's complete record (sensors, estimates, map, plan, goal, statuses, metrics, tf,
/// clock); the others are RViz-only and are published only while someone subscribes, so
/// recording them costs the ring work.
const std::vector<RecordableTopic>& RecordableTopics();

/// The names of the RecordableTopics() with by_default set.
std::vector<std::string> DefaultRecordedTopics();

/// The recorder nodelet's private parameters.
struct RecorderConfig {
  std::string bag;  ///< ~bag, required: path of the bag; written as `bag + ".active"` until closed
  std::vector<std::string> topics = DefaultRecordedTopics();  ///< ~topics: names from RecordableTopics()
  std::string compression = "lz4";  ///< ~compression: lz4 | bz2 | none
  int chunk_size_kb = 768;          ///< ~chunk_size_kb: uncompressed chunk size (rosbag's default)
  /// ~queue_size of every subscription; 0 = unbounded, so nothing is ever dropped (memory grows
  /// while the disk falls behind).
  int queue_size = 0;

  ValidationErrors Validate() const;
};

/// Reads ~bag, ~topics, ~compression, ~chunk_size_kb, ~queue_size; throws ConfigError listing
/// every problem (an unknown topic names the recordable ones).
RecorderConfig LoadRecorderConfig(const ros::NodeHandle& pnh);

}  // namespace entropy_explorer::ros_params
