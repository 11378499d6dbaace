#pragma once

#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <xmlrpcpp/XmlRpcValue.h>

#include "entropy_explorer/core/sim/remote_subscribers.h"

namespace entropy_explorer::ros_sim {

/// This process's links to subscribers outside it, from roscpp's own bookkeeping, and what
/// those subscribers say they have read (getBusStats of the slave API that every ROS node
/// serves, roscpp and rospy alike). Feeds sim::RemoteSubscribers. Not thread-safe.
class RemoteLinks {
 public:
  /// Messages queued so far per remote link, on the topics this process alone publishes (on a
  /// topic with other publishers a subscriber's count mixes in their messages), but /clock
  /// (every node on sim time subscribes to it, with a queue of 1). Asks the master
  /// who publishes what only when the set of remote links changed.
  std::vector<sim::RemoteLinkCount> Sent();
  /// `node`'s counts per topic (messages read, messages dropped). False, with `*error` saying
  /// why, when the node is unknown to the master or gives no valid answer within `timeout_s`
  /// wall seconds.
  bool Ask(const std::string& node, double timeout_s, std::vector<sim::RemoteLinkCount>* received,
           std::string* error);
  /// Nodes outside this process subscribed to a topic Sent() lists (counted by the last Sent()).
  std::size_t nodes() const { return nodes_; }
  /// Wall time at which Sent() last saw the set of remote links change (0: never).
  double links_changed_s() const { return links_changed_s_; }

 private:
  void RefreshSolePublishedTopics();

  std::set<std::string> sole_topics_;                        // topics only this node publishes
  std::set<std::pair<std::string, std::string>> links_seen_;  // (node, topic) at the last refresh
  std::map<std::string, std::string> uris_;                  // node -> its XML-RPC URI
  std::size_t nodes_ = 0;
  double links_changed_s_ = 0.0;
};

/// Parses a getBusStats answer into `node`'s counts per subscribed topic: roscpp answers
/// [publish, subscribe, services], rospy [1, "", [publish, subscribe, services]]; a subscribe
/// entry is [topic, [[connection, bytes, messages, drops, connected], ...]] (rospy reports
/// drops as -1: unknown, read as 0). False, with `*error` naming what is wrong, for any other
/// shape.
bool ParseBusStats(const std::string& node, XmlRpc::XmlRpcValue& answer,
                   std::vector<sim::RemoteLinkCount>* received, std::string* error);

}  // namespace entropy_explorer::ros_sim
