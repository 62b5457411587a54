#pragma once
/// @file
/// Error type for configuration and input problems.

#include <stdexcept>
#include <string>

namespace burrow {

/// Thrown for bad configuration or parameters. The message names the file, key and bad value
/// where they are known.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace burrow
