#include "entropy_explorer/core/sim/remote_subscribers.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace entropy_explorer::sim {

ValidationErrors RemoteSubscriberConfig::Validate() const {
  ValidationErrors errors;
  if (max_lag_messages < 1) {
    errors.push_back("remote_subscribers/max_lag_messages must be >= 1, got " +
                     std::to_string(max_lag_messages));
  }
  if (!std::isfinite(timeout_s) || timeout_s <= 0.0) {
    errors.push_back("remote_subscribers/timeout_s must be > 0, got " +
                     std::to_string(timeout_s));
  }
  return errors;
}

RemoteSubscribers::RemoteSubscribers(const RemoteSubscriberConfig& config) : config_(config) {}

void RemoteSubscribers::OnSent(const std::vector<RemoteLinkCount>& sent) {
  std::map<std::string, std::set<std::string>> listed;
  for (const RemoteLinkCount& s : sent) {
    Link& link = nodes_[s.node].links[s.topic];
    // A link that came up again counts from 0 on both sides.
    if (s.messages < link.sent) link = Link{};
    link.sent = s.messages;
    listed[s.node].insert(s.topic);
  }
  for (auto it = nodes_.begin(); it != nodes_.end();) {
    const auto l = listed.find(it->first);
    if (l == listed.end()) {
      it = nodes_.erase(it);
      continue;
    }
    auto& links = it->second.links;
    for (auto link = links.begin(); link != links.end();) {
      link = l->second.count(link->first) ? std::next(link) : links.erase(link);
    }
    ++it;
  }
}

bool RemoteSubscribers::Behind(const Node& node, std::int64_t max_lag) const {
  return std::any_of(node.links.begin(), node.links.end(), [max_lag](const auto& l) {
    return l.second.sent - l.second.read > max_lag;
  });
}

std::vector<std::string> RemoteSubscribers::NodesToAsk(double wall_s, std::int64_t max_lag) {
  std::vector<std::string> ask;
  if (!config_.pace) return ask;
  for (auto& [name, node] : nodes_) {
    if (!Behind(node, max_lag)) continue;
    if (node.ignored && wall_s - node.asked_s < config_.timeout_s) continue;
    node.asked_s = wall_s;
    ask.push_back(name);
  }
  return ask;
}

std::vector<RemoteLinkCount> RemoteSubscribers::OnReceived(
    const std::string& name, const std::vector<RemoteLinkCount>& received) {
  std::vector<RemoteLinkCount> newly_dropped;
  const auto it = nodes_.find(name);
  if (it == nodes_.end()) return newly_dropped;
  Node& node = it->second;
  for (auto& [topic, link] : node.links) {
    const auto r = std::find_if(received.begin(), received.end(),
                                [&topic = topic](const RemoteLinkCount& c) { return c.topic == topic; });
    if (r == received.end()) {
      link.read = link.sent;
      continue;
    }
    link.read = std::min(r->messages, link.sent);
    if (r->dropped > link.dropped) {
      newly_dropped.push_back({name, topic, 0, r->dropped - link.dropped});
      dropped_total_ += r->dropped - link.dropped;
    }
    link.dropped = std::max(link.dropped, r->dropped);
  }
  if (node.ignored && !Behind(node, config_.max_lag_messages)) node.ignored = false;
  return newly_dropped;
}

void RemoteSubscribers::OnNoAnswer(const std::string& name, double wall_s) {
  const auto it = nodes_.find(name);
  if (it == nodes_.end()) return;
  it->second.ignored = true;
  it->second.holding = false;
  it->second.asked_s = wall_s;
}

bool RemoteSubscribers::Holds(double wall_s, std::vector<std::string>* ignored) {
  if (!config_.pace) return false;
  bool holds = false;
  for (auto& [name, node] : nodes_) {
    if (node.ignored || !Behind(node, config_.max_lag_messages)) {
      node.holding = false;
      continue;
    }
    if (!node.holding) {
      node.holding = true;
      node.holding_since_s = wall_s;
    }
    if (wall_s - node.holding_since_s > config_.timeout_s) {
      node.ignored = true;
      node.holding = false;
      node.asked_s = wall_s;
      if (ignored) ignored->push_back(name);
      continue;
    }
    holds = true;
  }
  return holds;
}

std::int64_t RemoteSubscribers::max_lag() const {
  std::int64_t lag = 0;
  for (const auto& [name, node] : nodes_) {
    if (node.ignored) continue;
    for (const auto& [topic, link] : node.links) lag = std::max(lag, link.sent - link.read);
  }
  return lag;
}

}  // namespace entropy_explorer::sim
