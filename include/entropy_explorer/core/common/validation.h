#pragma once

#include <cmath>
#include <sstream>
#include <string>

namespace entropy_explorer {

/// One entry of a ValidationErrors list: "<field> = <value> must be <requirement>", the value
/// written with operator<< (e.g. "max_range_m = -1 must be finite and > 0").
template <typename T>
std::string Describe(const std::string& field, const T& value, const std::string& requirement) {
  std::ostringstream out;
  out << field << " = " << value << " must be " << requirement;
  return out.str();
}

/// True when `value` is finite and at least `lowest` (the common "finite and >= x" check).
inline bool FiniteAtLeast(double value, double lowest) {
  return std::isfinite(value) && value >= lowest;
}

}  // namespace entropy_explorer
