#include "entropy_explorer/core/mapping/map_loader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <exception>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace entropy_explorer::mapping {
namespace {

MapLoadResult Fail(const std::string& message) {
  MapLoadResult r;
  r.error = message;
  return r;
}

std::string Directory(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// Reads a finite double; false (with a message) when absent-and-required or not a number.
bool ReadNumber(const YAML::Node& root, const std::string& key, const std::string& file,
                bool required, double* value, std::string* error) {
  const YAML::Node n = root[key];
  if (!n) {
    if (required) *error = file + ": missing key '" + key + "'";
    return !required;
  }
  try {
    *value = n.as<double>();
  } catch (const YAML::Exception&) {
    *error = file + ": '" + key + "' is not a number";
    return false;
  }
  if (!std::isfinite(*value)) {
    *error = file + ": '" + key + "' is not finite";
    return false;
  }
  return true;
}

}  // namespace

MapLoadResult LoadMapPgmYaml(const std::string& yaml_path) {
  {
    std::ifstream probe(yaml_path);
    if (!probe) return Fail(yaml_path + ": cannot open the map YAML");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    return Fail(yaml_path + ": not valid YAML (" + e.what() + ")");
  }
  if (!root.IsMap()) return Fail(yaml_path + ": not a map_server YAML (a mapping of keys)");

  std::string image;
  if (!root["image"]) return Fail(yaml_path + ": missing key 'image'");
  try {
    image = root["image"].as<std::string>();
  } catch (const YAML::Exception&) {
    return Fail(yaml_path + ": 'image' is not a file name");
  }
  std::string error;
  double resolution = 0.0, negate = 0.0, occupied = 0.65, free = 0.196;
  if (!ReadNumber(root, "resolution", yaml_path, true, &resolution, &error) ||
      !ReadNumber(root, "negate", yaml_path, false, &negate, &error) ||
      !ReadNumber(root, "occupied_thresh", yaml_path, false, &occupied, &error) ||
      !ReadNumber(root, "free_thresh", yaml_path, false, &free, &error)) {
    return Fail(error);
  }
  if (resolution <= 0.0) return Fail(yaml_path + ": 'resolution' must be > 0");
  if (negate != 0.0 && negate != 1.0) return Fail(yaml_path + ": 'negate' must be 0 or 1");
  if (!(free >= 0.0 && free <= occupied && occupied <= 1.0)) {
    return Fail(yaml_path + ": need 0 <= free_thresh <= occupied_thresh <= 1");
  }
  const YAML::Node origin = root["origin"];
  if (!origin) return Fail(yaml_path + ": missing key 'origin'");
  double ox = 0.0, oy = 0.0, yaw = 0.0;
  if (!origin.IsSequence() || origin.size() < 2 || origin.size() > 3) {
    return Fail(yaml_path + ": 'origin' must be [x, y, yaw] numbers");
  }
  try {
    ox = origin[0].as<double>();
    oy = origin[1].as<double>();
    if (origin.size() == 3) yaw = origin[2].as<double>();
  } catch (const YAML::Exception&) {
    return Fail(yaml_path + ": 'origin' must be [x, y, yaw] numbers");
  }
  if (!std::isfinite(ox) || !std::isfinite(oy)) return Fail(yaml_path + ": 'origin' is not finite");
  if (yaw != 0.0) return Fail(yaml_path + ": 'origin' yaw must be 0 (rotated maps unsupported)");

  const std::string image_path =
      image.empty() || image[0] == '/' ? image : Directory(yaml_path) + image;
  cv::Mat pixels;
  try {
    pixels = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
    pixels = cv::Mat();
  }
  if (pixels.empty())
    return Fail(image_path + ": cannot read the map image (named by " + yaml_path + ")");

  LoadedMap map;
  map.info.width = pixels.cols;
  map.info.height = pixels.rows;
  map.info.resolution_m = resolution;
  map.info.origin = Vec2(ox, oy);
  const size_t n = static_cast<size_t>(map.info.NumCells());
  map.probability.assign(n, 0.5f);
  map.known.assign(n, 0);
  for (int row = 0; row < pixels.rows; ++row) {
    const int y = pixels.rows - 1 - row;  // image row 0 is the top of the map
    const unsigned char* line = pixels.ptr<unsigned char>(row);
    for (int x = 0; x < pixels.cols; ++x) {
      const double v = line[x];
      const double p = negate != 0.0 ? v / 255.0 : (255.0 - v) / 255.0;
      const size_t i = static_cast<size_t>(y) * map.info.width + x;
      if (p > occupied) {
        map.probability[i] = 1.0f;
        map.known[i] = 1;
      } else if (p < free) {
        map.probability[i] = 0.0f;
        map.known[i] = 1;
      }
    }
  }
  MapLoadResult r;
  r.map = std::move(map);
  return r;
}

}  // namespace entropy_explorer::mapping
