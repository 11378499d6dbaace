#pragma once

#include <ros/node_handle.h>

#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer::ros_params {

/// Thrown when a configuration fails validation; what() lists every problem, one per line.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads `name` into `*value` when it is set; leaves the in-class default otherwise. A value of
/// the wrong type is an error (collected in `errors`), never silently ignored.
template <typename T>
void Read(const ros::NodeHandle& nh, const std::string& name, T* value, ValidationErrors* errors) {
  if (!nh.hasParam(name)) return;
  if (!nh.getParam(name, *value)) {
    errors->push_back("parameter '" + nh.resolveName(name) + "' has the wrong type");
  }
}

/// Specialisation helpers for types the parameter server does not carry directly.
void Read(const ros::NodeHandle& nh, const std::string& name, std::uint64_t* value,
          ValidationErrors* errors);
void Read(const ros::NodeHandle& nh, const std::string& name, float* value,
          ValidationErrors* errors);

/// Throws ConfigError naming `what` and listing `errors` when there are any.
void ThrowIfInvalid(const std::string& what, const ValidationErrors& errors);

}  // namespace entropy_explorer::ros_params
