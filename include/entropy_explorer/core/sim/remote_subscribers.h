#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::sim {

/// Subscribers outside the nodelet manager that do not ack (`rosbag record`, `rostopic echo`,
/// RViz, a user's node). Their ROS client reads each link's messages into a subscription queue
/// of fixed length (100 for `rosbag record`) and drops the oldest when the queue is full, so an
/// unpaced simulator that outruns a starved subscriber loses its messages silently. Paced, the
/// simulator publishes the next step only while every such subscriber has read all but at most
/// `max_lag_messages` of the messages queued for it on each link.
struct RemoteSubscriberConfig {
  bool pace = true;            // wait for remote subscribers at all
  int max_lag_messages = 10;   // messages queued for a link but not yet read by its subscriber
  double timeout_s = 5.0;      // wall seconds one subscriber may hold the simulator; then ignored

  ValidationErrors Validate() const;
};

/// A message count on one link from this process to a subscribing node outside it.
struct RemoteLinkCount {
  std::string node;              // the subscriber's caller id, e.g. /record_1700000000
  std::string topic;             // resolved topic name
  std::int64_t messages = 0;     // sent: queued for the link; received: read from it
  std::int64_t dropped = 0;      // received only: dropped by the subscriber (queue full)
};

/// Tracks what this process has sent and what each remote subscriber says it has read, and
/// decides whether the next step must wait. Free of ROS and of clocks: the caller passes the
/// wall time, its own counts (OnSent) and the subscribers' answers (OnReceived). Not thread-safe.
class RemoteSubscribers {
 public:
  explicit RemoteSubscribers(const RemoteSubscriberConfig& config);

  /// The messages queued so far on every remote link. A node with no link listed is forgotten
  /// (it unsubscribed or left); a new (node, topic) starts as "nothing read yet".
  void OnSent(const std::vector<RemoteLinkCount>& sent);
  /// The nodes whose counts to ask for before the next step: every node with a link more than
  /// `max_lag_messages` behind as far as is known. An ignored node is asked again once per
  /// `timeout_s`, so it rejoins once it has caught up.
  std::vector<std::string> NodesToAsk(double wall_s) {
    return NodesToAsk(wall_s, config_.max_lag_messages);
  }
  /// The same with a limit of `max_lag` messages (0: every node with anything unread, to
  /// drain them at the end of a run).
  std::vector<std::string> NodesToAsk(double wall_s, std::int64_t max_lag);
  /// `node`'s counts per topic (topics it no longer reports count as fully read). Returns the
  /// messages it newly reports dropped, per topic (empty when none).
  std::vector<RemoteLinkCount> OnReceived(const std::string& node,
                                          const std::vector<RemoteLinkCount>& received);
  /// `node` gave no answer (gone, or not a ROS node that reports): it holds nothing until it
  /// answers again.
  void OnNoAnswer(const std::string& node, double wall_s);
  /// Whether the next step must wait for a node that is more than `max_lag_messages` behind on
  /// some link. A node that has held the simulator for longer than `timeout_s` is ignored from
  /// then on (its name is appended to `*ignored`) until it is seen caught up again.
  bool Holds(double wall_s, std::vector<std::string>* ignored);

  std::size_t size() const { return nodes_.size(); }
  /// Messages the remote subscribers have reported dropped, over the run.
  std::int64_t messages_dropped() const { return dropped_total_; }
  /// The largest lag (sent - read) over the links of nodes that are not ignored.
  std::int64_t max_lag() const;

 private:
  struct Link {
    std::int64_t sent = 0;
    std::int64_t read = 0;
    std::int64_t dropped = 0;
  };
  struct Node {
    std::map<std::string, Link> links;
    bool holding = false;
    double holding_since_s = 0.0;
    bool ignored = false;
    double asked_s = -1e300;
  };
  bool Behind(const Node& node, std::int64_t max_lag) const;

  RemoteSubscriberConfig config_;
  std::map<std::string, Node> nodes_;
  std::int64_t dropped_total_ = 0;
};

}  // namespace entropy_explorer::sim
