#pragma once

#include <rosbag/bag.h>
#include <tf2/buffer_core.h>

#include <cstddef>
#include <memory>
#include <string>

namespace entropy_explorer::ros_mapping {

/// `s` without one leading '/' (bags name topics either way).
std::string StripSlash(const std::string& s);

/// Opens `path` for reading. Returns "" on success, else the message: no such bag file, or
/// rosbag's reason it cannot be read.
std::string OpenBag(const std::string& path, rosbag::Bag* bag);

/// The bag's name of the sensor_msgs/LaserScan topic `wanted` (with or without a leading '/'),
/// or "" with `error` saying why: the topic has another type, or is absent (the LaserScan
/// topics the bag has are listed).
std::string FindScanTopic(const rosbag::Bag& bag, const std::string& bag_path,
                          const std::string& wanted, std::string* error);

/// Every /tf and /tf_static transform of the bag in one buffer whose cache spans the whole
/// bag, so that a pose can be interpolated at any stamp; `loaded` counts the transforms.
std::unique_ptr<tf2::BufferCore> LoadBagTf(const rosbag::Bag& bag, std::size_t* loaded);

/// Seconds from the bag's first to its last message (0 for an empty bag).
double BagDuration(const rosbag::Bag& bag);

}  // namespace entropy_explorer::ros_mapping
