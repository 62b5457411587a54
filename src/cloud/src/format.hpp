#pragma once
// Message helpers for ConfigError: "<field> must be <rule> (got <value>)".

#include <sstream>
#include <string>
#include <string_view>

#include "burrow/core/error.hpp"

namespace burrow::detail {

template <typename T>
std::string formatValue(const T& value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

template <typename T>
[[noreturn]] void throwBadField(std::string_view field, std::string_view rule, const T& value) {
  std::string message(field);
  message += " must be ";
  message += rule;
  message += " (got ";
  message += formatValue(value);
  message += ")";
  throw ConfigError(message);
}

}  // namespace burrow::detail
