#include "entropy_explorer/ros/pipeline_startup.h"

#include <ros/ros.h>
#include <ros/topic_manager.h>

#include <algorithm>

namespace entropy_explorer::ros_ring {

std::vector<std::string> UnconnectedLocalTopics() {
  const ros::TopicManagerPtr& topics = ros::TopicManager::instance();
  std::vector<std::string> advertised, subscribed, pending;
  topics->getAdvertisedTopics(advertised);
  topics->getSubscribedTopics(subscribed);
  std::sort(advertised.begin(), advertised.end());
  for (const std::string& topic : subscribed) {
    if (std::binary_search(advertised.begin(), advertised.end(), topic) &&
        topics->getNumPublishers(topic) == 0) {
      pending.push_back(topic);
    }
  }
  return pending;
}

std::vector<std::string> WaitForPipeline(const std::function<bool()>& ready,
                                         const std::function<bool()>& keep_waiting,
                                         double timeout_s, double settle_s) {
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (keep_waiting() && ros::WallTime::now() < give_up && !ready()) {
    ros::WallDuration(0.01).sleep();
  }
  if (ready() && settle_s > 0.0) ros::WallDuration(settle_s).sleep();
  std::vector<std::string> pending = UnconnectedLocalTopics();
  while (keep_waiting() && ros::WallTime::now() < give_up && !pending.empty()) {
    ros::WallDuration(0.01).sleep();
    pending = UnconnectedLocalTopics();
  }
  return pending;
}

}  // namespace entropy_explorer::ros_ring
