#include "entropy_explorer/ros/bag_input.h"

#include <rosbag/view.h>
#include <sys/stat.h>
#include <tf2_msgs/TFMessage.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <set>

namespace entropy_explorer::ros_mapping {

std::string StripSlash(const std::string& s) {
  return !s.empty() && s.front() == '/' ? s.substr(1) : s;
}

std::string OpenBag(const std::string& path, rosbag::Bag* bag) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return path + ": no such bag file";
  try {
    bag->open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    return path + ": cannot read the bag: " + e.what();
  }
  return "";
}

std::string FindScanTopic(const rosbag::Bag& bag, const std::string& bag_path,
                          const std::string& wanted_topic, std::string* error) {
  const std::string wanted = StripSlash(wanted_topic);
  std::set<std::string> scan_topics;
  std::string found, wrong_type;
  rosbag::View everything(bag);
  for (const rosbag::ConnectionInfo* c : everything.getConnections()) {
    const bool is_scan = c->datatype == "sensor_msgs/LaserScan";
    if (is_scan) scan_topics.insert(c->topic);
    if (StripSlash(c->topic) == wanted) {
      if (is_scan) {
        found = c->topic;
      } else {
        wrong_type = c->datatype;
      }
    }
  }
  if (found.empty()) {
    std::string listed;
    for (const std::string& t : scan_topics) listed += (listed.empty() ? "" : ", ") + t;
    std::string message = "no sensor_msgs/LaserScan messages on topic '" + wanted_topic +
                          "' in " + bag_path;
    if (!wrong_type.empty()) message += " (the topic has type " + wrong_type + ")";
    message += "; LaserScan topics in the bag: " + (listed.empty() ? "none" : listed);
    if (error) *error = message;
  }
  return found;
}

double BagDuration(const rosbag::Bag& bag) {
  rosbag::View everything(bag);
  if (everything.size() == 0) return 0.0;
  return std::max(0.0, (everything.getEndTime() - everything.getBeginTime()).toSec());
}

std::unique_ptr<tf2::BufferCore> LoadBagTf(const rosbag::Bag& bag, std::size_t* loaded) {
  auto tf = std::make_unique<tf2::BufferCore>(
      ros::Duration(std::max(10.0, BagDuration(bag) + 10.0)));
  std::size_t n = 0;
  rosbag::View tf_view(bag, rosbag::TopicQuery({"/tf", "/tf_static", "tf", "tf_static"}));
  for (const rosbag::MessageInstance& m : tf_view) {
    const tf2_msgs::TFMessage::ConstPtr msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    const bool is_static = StripSlash(m.getTopic()) == "tf_static";
    for (const geometry_msgs::TransformStamped& t : msg->transforms) {
      if (tf->setTransform(t, "bag", is_static)) ++n;
    }
  }
  if (loaded) *loaded = n;
  return tf;
}

std::string FormatScanCounts(const std::string& topic, std::size_t total, std::size_t used,
                             const std::map<std::string, std::size_t>& skipped,
                             std::size_t tf_transforms) {
  if (total == 0) return "";
  std::size_t n = 0;
  for (const auto& [why, count] : skipped) n += count;
  std::ostringstream s;
  s << "scans on " << topic << ": " << total << ", used " << used << ", skipped " << n << "\n";
  for (const auto& [why, count] : skipped) s << "  skipped " << count << ": " << why << "\n";
  s << "tf transforms loaded: " << tf_transforms << "\n";
  return s.str();
}

int ParseBagToolArgs(int argc, char** argv, const std::string& tool, const std::string& usage,
                     const BagToolArgs& spec, std::string* bag_path) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << usage;
      return 0;
    }
    if (arg.rfind("--", 0) != 0) {
      if (!bag_path->empty()) {
        std::cerr << tool << ": more than one bag given ('" << *bag_path << "', '" << arg
                  << "')\n";
        return 2;
      }
      *bag_path = arg;
      continue;
    }
    const auto text = spec.text.find(arg);
    const auto number = spec.numbers.find(arg);
    if (text == spec.text.end() && number == spec.numbers.end()) {
      std::cerr << tool << ": unknown option " << arg << "\n" << usage;
      return 2;
    }
    if (i + 1 >= argc) {
      std::cerr << tool << ": " << arg << " needs a value\n" << usage;
      return 2;
    }
    const std::string value = argv[++i];
    if (text != spec.text.end()) {
      *text->second = value;
      continue;
    }
    char* end = nullptr;
    const double parsed = std::strtod(value.c_str(), &end);
    if (value.empty() || end == nullptr || *end != '\0') {
      std::cerr << tool << ": " << arg << " needs a number, got '" << value << "'\n";
      return 2;
    }
    *number->second = parsed;
  }
  const auto out = spec.text.find("--out");
  if (bag_path->empty() || out == spec.text.end() || out->second->empty()) {
    std::cerr << tool << ": " << (bag_path->empty() ? "no bag given" : "--out is required")
              << "\n" << usage;
    return 2;
  }
  return -1;
}

std::function<void(std::size_t, std::size_t)> StderrProgress(const std::string& tool) {
  const bool tty = isatty(fileno(stderr)) != 0;
  auto last_decile = std::make_shared<int>(-1);
  return [tool, tty, last_decile](std::size_t done, std::size_t total) {
    const double percent = total ? 100.0 * done / total : 100.0;
    if (tty) {
      const int bar = static_cast<int>(percent / 5);
      std::fprintf(stderr, "\r%s: [%-20.*s] %zu / %zu scans (%3.0f %%)", tool.c_str(), bar,
                   "####################", done, total, percent);
      if (done == total) std::fputc('\n', stderr);
    } else if (static_cast<int>(percent / 10) != *last_decile) {
      *last_decile = static_cast<int>(percent / 10);
      std::fprintf(stderr, "%s: %zu / %zu scans (%3.0f %%)\n", tool.c_str(), done, total, percent);
    }
  };
}

}  // namespace entropy_explorer::ros_mapping
