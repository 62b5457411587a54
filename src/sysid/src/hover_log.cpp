#include "burrow/sysid/hover_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <istream>
#include <optional>
#include <ostream>

namespace burrow::sysid {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) {
      return fields;
    }
    start = comma + 1;
  }
}

std::optional<double> parseNumber(std::string_view text) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
  }
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || ptr != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

bool skipped(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace

std::expected<HoverLog, std::string> parseHoverLogCsv(std::istream& in, std::string_view source,
                                                      const HoverLogColumns& columns) {
  const auto error = [&](std::size_t line, const std::string& what) {
    return std::unexpected(fmt::format("{}:{}: {}", source, line, what));
  };
  if (!(columns.time_scale > 0.0) || !std::isfinite(columns.time_scale)) {
    return std::unexpected(
        fmt::format("{}: time scale must be > 0 and finite (got {})", source, columns.time_scale));
  }
  std::string line;
  std::size_t line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (!skipped(line)) {
      have_header = true;
      break;
    }
  }
  if (!have_header) {
    return std::unexpected(fmt::format(
        "{}: empty: expected a header line naming the columns {}, {}, {} (and optionally {})",
        source, columns.time, columns.thrust, columns.altitude, columns.vertical_velocity));
  }
  const std::vector<std::string_view> header = split(line);
  const auto find = [&](const std::string& name) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) {
        return i;
      }
    }
    return std::nullopt;
  };
  struct Column {
    const std::string* name;
    std::optional<std::size_t> index;
  };
  Column time{&columns.time, find(columns.time)};
  Column thrust{&columns.thrust, find(columns.thrust)};
  Column altitude{&columns.altitude, find(columns.altitude)};
  Column vz{&columns.vertical_velocity, find(columns.vertical_velocity)};
  for (const Column* c : {&time, &thrust, &altitude}) {
    if (!c->index) {
      return error(line_number, fmt::format("header: no column '{}' (the header is '{}')", *c->name,
                                            trim(line)));
    }
  }
  HoverLog log;
  log.source = std::string(source);
  log.has_vertical_velocity = vz.index.has_value();
  std::size_t needed = std::max({*time.index, *thrust.index, *altitude.index}) + 1;
  if (vz.index) {
    needed = std::max(needed, *vz.index + 1);
  }
  const std::size_t header_line = line_number;
  while (std::getline(in, line)) {
    ++line_number;
    if (skipped(line)) {
      continue;
    }
    const std::vector<std::string_view> fields = split(line);
    if (fields.size() < needed) {
      return error(line_number,
                   fmt::format("expected at least {} fields as the header says, got {}", needed,
                               fields.size()));
    }
    const auto value = [&](const Column& c) -> std::expected<double, std::string> {
      const std::string_view text = fields[*c.index];
      if (const auto v = parseNumber(text)) {
        return *v;
      }
      return std::unexpected(fmt::format("{}:{}: column '{}': expected a finite number (got '{}')",
                                         source, line_number, *c.name, text));
    };
    HoverSample s;
    for (const auto& [column, target] :
         {std::pair{&time, &s.time_s}, std::pair{&thrust, &s.thrust_command},
          std::pair{&altitude, &s.altitude_m}}) {
      auto v = value(*column);
      if (!v) {
        return std::unexpected(v.error());
      }
      *target = *v;
    }
    if (vz.index) {
      auto v = value(vz);
      if (!v) {
        return std::unexpected(v.error());
      }
      s.vertical_velocity_mps = *v;
    }
    s.time_s *= columns.time_scale;
    if (!(s.thrust_command >= 0.0 && s.thrust_command <= 1.0)) {
      return error(line_number, fmt::format("column '{}': a normalised thrust command must be in "
                                            "[0, 1] (got '{}')",
                                            columns.thrust, fields[*thrust.index]));
    }
    if (!log.samples.empty() && !(s.time_s > log.samples.back().time_s)) {
      return error(line_number,
                   fmt::format("column '{}': time must increase (got '{}' after {} s)",
                               columns.time, fields[*time.index], log.samples.back().time_s));
    }
    log.samples.push_back(s);
  }
  if (log.samples.empty()) {
    return error(header_line, "no samples after the header");
  }
  return log;
}

std::expected<HoverLog, std::string> readHoverLogCsv(const std::filesystem::path& path,
                                                     const HoverLogColumns& columns) {
  std::ifstream in(path);
  if (!in) {
    return std::unexpected(fmt::format("{}: cannot open the file", path.string()));
  }
  return parseHoverLogCsv(in, path.string(), columns);
}

void writeHoverLogCsv(std::ostream& out, const HoverLog& log) {
  out << "time_s,thrust,altitude_m" << (log.has_vertical_velocity ? ",vz_mps" : "") << "\n";
  for (const HoverSample& s : log.samples) {
    out << fmt::format("{:.4f},{:.5f},{:.4f}", s.time_s, s.thrust_command, s.altitude_m);
    if (log.has_vertical_velocity) {
      out << fmt::format(",{:.4f}", s.vertical_velocity_mps);
    }
    out << "\n";
  }
}

}  // namespace burrow::sysid
