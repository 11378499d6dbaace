#include "entropy_explorer/ros/remote_links.h"

#include <ros/master.h>
#include <ros/network.h>
#include <ros/publication.h>
#include <ros/this_node.h>
#include <ros/time.h>
#include <ros/topic_manager.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

namespace entropy_explorer::ros_sim {
namespace {

using XmlRpc::XmlRpcValue;

bool IsArray(const XmlRpcValue& v, int min_size) {
  return v.getType() == XmlRpcValue::TypeArray && v.size() >= min_size;
}

std::int64_t IntOr(XmlRpcValue& v, std::int64_t fallback) {
  return v.getType() == XmlRpcValue::TypeInt ? static_cast<int>(v) : fallback;
}

// One XML-RPC call on a thread of its own, waited for at most timeout_s: a node that was
// stopped (SIGSTOP, a debugger) accepts the connection but never answers, and xmlrpcpp's
// blocking call has no timeout. A call that times out finishes (or not) on its own.
bool CallWithTimeout(const std::string& uri, const std::string& method, const XmlRpcValue& params,
                     double timeout_s, XmlRpcValue* result, std::string* error) {
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(uri, host, port)) {
    *error = "bad XML-RPC URI '" + uri + "'";
    return false;
  }
  struct Call {
    std::mutex mutex;
    std::condition_variable done_cv;
    bool done = false;
    bool ok = false;
    XmlRpcValue result;
  };
  auto call = std::make_shared<Call>();
  std::thread([call, host, port, method, params] {
    XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
    XmlRpcValue r;
    const bool ok = client.execute(method.c_str(), params, r) && !client.isFault();
    client.close();
    std::lock_guard<std::mutex> lock(call->mutex);
    call->ok = ok;
    call->result = r;
    call->done = true;
    call->done_cv.notify_all();
  }).detach();
  std::unique_lock<std::mutex> lock(call->mutex);
  if (!call->done_cv.wait_for(lock, std::chrono::duration<double>(timeout_s),
                              [&call] { return call->done; })) {
    *error = method + " to " + uri + " gave no answer within " + std::to_string(timeout_s) + " s";
    return false;
  }
  if (!call->ok) {
    *error = method + " to " + uri + " failed";
    return false;
  }
  *result = call->result;
  return true;
}

}  // namespace

bool ParseBusStats(const std::string& node, XmlRpcValue& answer,
                   std::vector<sim::RemoteLinkCount>* received, std::string* error) {
  received->clear();
  XmlRpcValue* stats = &answer;
  if (IsArray(answer, 3) && answer[0].getType() == XmlRpcValue::TypeInt) {
    if (static_cast<int>(answer[0]) != 1) {
      *error = "getBusStats of " + node + " answered code " +
               std::to_string(static_cast<int>(answer[0]));
      return false;
    }
    stats = &answer[2];
  }
  if (!IsArray(*stats, 2) || !IsArray((*stats)[1], 0)) {
    *error = "getBusStats of " + node + " is not [publish, subscribe, ...]";
    return false;
  }
  XmlRpcValue& subscribed = (*stats)[1];
  for (int i = 0; i < subscribed.size(); ++i) {
    XmlRpcValue& entry = subscribed[i];
    if (!IsArray(entry, 2) || entry[0].getType() != XmlRpcValue::TypeString ||
        !IsArray(entry[1], 0)) {
      *error = "getBusStats of " + node + ": subscribe entry " + std::to_string(i) +
               " is not [topic, connections]";
      return false;
    }
    sim::RemoteLinkCount c{node, static_cast<std::string>(entry[0]), 0, 0};
    XmlRpcValue& connections = entry[1];
    for (int k = 0; k < connections.size(); ++k) {
      if (!IsArray(connections[k], 4)) {
        *error = "getBusStats of " + node + ": a connection of " + c.topic +
                 " is not [id, bytes, messages, drops, ...]";
        return false;
      }
      c.messages += IntOr(connections[k][2], 0);
      c.dropped += std::max<std::int64_t>(0, IntOr(connections[k][3], 0));
    }
    received->push_back(c);
  }
  return true;
}

std::vector<sim::RemoteLinkCount> RemoteLinks::Sent() {
  std::vector<sim::RemoteLinkCount> sent;
  std::set<std::pair<std::string, std::string>> links;
  std::set<std::string> nodes;
  const std::string self = ros::this_node::getName();
  std::vector<std::string> topics;
  ros::TopicManager::instance()->getAdvertisedTopics(topics);
  for (const std::string& topic : topics) {
    // Every node on sim time subscribes to /clock with a queue of 1 and wants only the latest
    // (the nodelet loaders, RViz): not paced. A recorder of /clock records the per-step topics
    // sent with it, and is paced by those.
    if (topic == "/clock") continue;
    const ros::PublicationPtr pub = ros::TopicManager::instance()->lookupPublication(topic);
    if (!pub) continue;
    XmlRpcValue info;
    info.setSize(0);
    pub->getInfo(info);
    XmlRpcValue stats = pub->getStats();
    for (int i = 0; i < info.size(); ++i) {
      const std::string dest = info[i][1];
      const std::string transport = info[i][3];
      if (dest == self || transport == "INTRAPROCESS") continue;
      const int id = info[i][0];
      std::int64_t messages = 0;
      for (int k = 0; IsArray(stats, 2) && k < stats[1].size(); ++k) {
        if (IntOr(stats[1][k][0], -1) == id) messages = IntOr(stats[1][k][3], 0);
      }
      links.insert({dest, topic});
      sent.push_back({dest, topic, messages, 0});
    }
  }
  if (links != links_seen_) {
    links_seen_ = links;
    links_changed_s_ = ros::WallTime::now().toSec();
    RefreshSolePublishedTopics();
  }
  std::vector<sim::RemoteLinkCount> paced;
  for (const sim::RemoteLinkCount& s : sent) {
    if (!sole_topics_.count(s.topic)) continue;
    paced.push_back(s);
    nodes.insert(s.node);
  }
  nodes_ = nodes.size();
  return paced;
}

void RemoteLinks::RefreshSolePublishedTopics() {
  sole_topics_.clear();
  XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false) ||
      !IsArray(payload, 1)) {
    return;
  }
  XmlRpcValue& publishers = payload[0];
  for (int i = 0; i < publishers.size(); ++i) {
    if (!IsArray(publishers[i], 2) || !IsArray(publishers[i][1], 1)) continue;
    if (publishers[i][1].size() != 1) continue;
    if (static_cast<std::string>(publishers[i][1][0]) != ros::this_node::getName()) continue;
    sole_topics_.insert(static_cast<std::string>(publishers[i][0]));
  }
}

bool RemoteLinks::Ask(const std::string& node, double timeout_s,
                      std::vector<sim::RemoteLinkCount>* received, std::string* error) {
  auto uri = uris_.find(node);
  if (uri == uris_.end()) {
    XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = node;
    if (!ros::master::execute("lookupNode", args, result, payload, false) ||
        payload.getType() != XmlRpcValue::TypeString) {
      *error = "the master does not know node " + node;
      return false;
    }
    uri = uris_.emplace(node, static_cast<std::string>(payload)).first;
  }
  XmlRpcValue params, answer;
  params[0] = ros::this_node::getName();
  if (!CallWithTimeout(uri->second, "getBusStats", params, timeout_s, &answer, error)) {
    uris_.erase(uri);  // it may have come back under a new URI
    return false;
  }
  return ParseBusStats(node, answer, received, error);
}

}  // namespace entropy_explorer::ros_sim
