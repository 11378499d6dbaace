#include "entropy_explorer/ros/params.h"

#include <cmath>

namespace entropy_explorer::ros_params {

void Read(const ros::NodeHandle& nh, const std::string& name, std::uint64_t* value,
          ValidationErrors* errors) {
  if (!nh.hasParam(name)) return;
  int as_int = 0;
  double as_double = 0.0;
  std::string as_string;
  if (nh.getParam(name, as_int)) {
    if (as_int < 0) {
      errors->push_back("parameter '" + nh.resolveName(name) + "' must be >= 0");
      return;
    }
    *value = static_cast<std::uint64_t>(as_int);
  } else if (nh.getParam(name, as_double) && std::isfinite(as_double) && as_double >= 0 &&
             as_double == std::floor(as_double)) {
    *value = static_cast<std::uint64_t>(as_double);
  } else if (nh.getParam(name, as_string)) {
    try {
      size_t used = 0;
      *value = std::stoull(as_string, &used);
      if (used != as_string.size()) throw std::invalid_argument(as_string);
    } catch (const std::exception&) {
      errors->push_back("parameter '" + nh.resolveName(name) + "' is not a non-negative integer");
    }
  } else {
    errors->push_back("parameter '" + nh.resolveName(name) + "' is not a non-negative integer");
  }
}

void Read(const ros::NodeHandle& nh, const std::string& name, float* value,
          ValidationErrors* errors) {
  double d = *value;
  Read<double>(nh, name, &d, errors);
  *value = static_cast<float>(d);
}

void ThrowIfInvalid(const std::string& what, const ValidationErrors& errors) {
  if (errors.empty()) return;
  std::string message = "invalid " + what + " configuration:";
  for (const auto& e : errors) message += "\n  - " + e;
  throw ConfigError(message);
}

}  // namespace entropy_explorer::ros_params
