#pragma once

#include <rosbag/bag.h>
#include <tf2/buffer_core.h>

#include <cstddef>
#include <functional>
#include <map>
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

/// The offline tools' report lines on a bag's scans: "scans on T: N, used U, skipped S", one
/// line per skip reason, and the tf transforms loaded ("" when no scan was seen).
std::string FormatScanCounts(const std::string& topic, std::size_t total, std::size_t used,
                             const std::map<std::string, std::size_t>& skipped,
                             std::size_t tf_transforms);

/// The command line of the offline bag tools: one positional BAG, `--name VALUE` options whose
/// values go to strings or (checked) numbers, `-h` / `--help`, and `--out` required.
struct BagToolArgs {
  std::map<std::string, std::string*> text;
  std::map<std::string, double*> numbers;
};

/// Parses argv into `spec`'s targets and `bag_path`. Returns -1 when the tool should go on,
/// else its exit status: 0 after printing `usage` for --help, 2 (with the reason and the usage on
/// stderr) for an unknown option, a missing or non-numeric value, a second bag, no bag, or no
/// value for `--out` (which `spec.text` must hold).
int ParseBagToolArgs(int argc, char** argv, const std::string& tool, const std::string& usage,
                     const BagToolArgs& spec, std::string* bag_path);

/// A progress callback for the offline tools: on a terminal one updating line with a bar, else a
/// line per 10 %, on stderr, prefixed with `tool`.
std::function<void(std::size_t, std::size_t)> StderrProgress(const std::string& tool);

}  // namespace entropy_explorer::ros_mapping
