#pragma once

#include <yaml-cpp/yaml.h>

namespace entropy_explorer {

/// What a YAML node is, as loader error messages say it ("expected a number, got a list").
inline const char* YamlTypeName(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined node";
  }
}

}  // namespace entropy_explorer
