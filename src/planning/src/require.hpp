#pragma once
// Parameter checks shared by the planners' validate() functions.

#include <cmath>
#include <string>

#include "burrow/core/error.hpp"

namespace burrow::detail {

/// @throws ConfigError "<field> <rule> (got <value>)" when !ok.
inline void require(bool ok, const std::string& field, double value, const char* rule) {
  if (!ok) {
    throw ConfigError(field + " " + rule + " (got " + std::to_string(value) + ")");
  }
}

inline bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace burrow::detail
