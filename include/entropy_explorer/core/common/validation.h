#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/types.h"

namespace entropy_explorer {

/// One entry of a ValidationErrors list: "<field> = <value> must be <requirement>", the value
/// written with operator<< (e.g. "max_range_m = -1 must be finite and > 0").
template <typename T>
std::string Describe(const std::string& field, const T& value, const std::string& requirement) {
  std::ostringstream out;
  out << field << " = " << value << " must be " << requirement;
  return out.str();
}

/// A number as error messages write it: 6 significant digits (printf's %g), and "nan", "inf",
/// "-inf".
inline std::string Num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out << v;
  return out.str();
}

/// True when `value` is finite and at least `lowest` (the common "finite and >= x" check).
inline bool FiniteAtLeast(double value, double lowest) {
  return std::isfinite(value) && value >= lowest;
}

/// Throws std::invalid_argument with `heading` followed by every error on its own indented line
/// when `errors` is not empty (the broken-contract path of constructors and loaders).
inline void ThrowIfErrors(const ValidationErrors& errors, const std::string& heading) {
  if (errors.empty()) return;
  std::string message = heading;
  for (const std::string& e : errors) message += "\n  " + e;
  throw std::invalid_argument(message);
}

/// `config` itself when config.Validate() finds nothing, else throws as ThrowIfErrors with the
/// heading "invalid <name>:" (for member initialisers).
template <typename Config>
const Config& Validated(const Config& config, const std::string& name) {
  ThrowIfErrors(config.Validate(), "invalid " + name + ":");
  return config;
}

}  // namespace entropy_explorer
