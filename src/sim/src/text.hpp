#pragma once
// Internal: minimal "{}" formatting (g++ 12 has no <format>).

#include <sstream>
#include <string>
#include <string_view>

namespace burrow::sim::detail {

inline void formatTo(std::ostringstream& out, std::string_view pattern) { out << pattern; }

template <class T, class... Rest>
void formatTo(std::ostringstream& out, std::string_view pattern, const T& value,
              const Rest&... rest) {
  const auto pos = pattern.find("{}");
  if (pos == std::string_view::npos) {
    out << pattern;
    return;
  }
  out << pattern.substr(0, pos) << value;
  formatTo(out, pattern.substr(pos + 2), rest...);
}

/// Replaces each "{}" of `pattern` by the next argument, streamed with operator<<.
template <class... Args>
std::string format(std::string_view pattern, const Args&... args) {
  std::ostringstream out;
  formatTo(out, pattern, args...);
  return out.str();
}

}  // namespace burrow::sim::detail
