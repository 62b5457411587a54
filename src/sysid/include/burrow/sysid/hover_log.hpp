#pragma once
/// @file
/// A hover log for the thrust rating of thesis §3.5.2: time, the normalised collective thrust
/// command and the altitude (optionally the vertical velocity), read from CSV. A ROS bag is
/// exported to this CSV first (docs/vehicle.md "System identification").

#include <expected>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace burrow::sysid {

/// One row of a hover log.
struct HoverSample {
  double time_s{0.0};          ///< strictly increasing [s]
  double thrust_command{0.0};  ///< collective thrust command, normalised to [0, 1] of the maximum
  double altitude_m{0.0};      ///< height of the vehicle, any fixed datum, z up [m]
  /// Vertical velocity, z up [m/s]; NaN when the log has no such column.
  double vertical_velocity_mps{std::numeric_limits<double>::quiet_NaN()};
};

/// A parsed hover log.
struct HoverLog {
  std::vector<HoverSample> samples;
  bool has_vertical_velocity{false};  ///< the log gave vertical_velocity_mps
  std::string source;                 ///< file name (or the name given to parseHoverLogCsv)
};

/// Column names of the CSV header (matched exactly after trimming spaces) and the time unit.
struct HoverLogColumns {
  std::string time{"time_s"};
  std::string thrust{"thrust"};
  std::string altitude{"altitude_m"};
  /// Optional: used when the header has it; otherwise the velocity is derived from the altitude.
  std::string vertical_velocity{"vz_mps"};
  /// The time column times this is seconds, > 0 (1e-9 for the nanoseconds of `rostopic echo -p`).
  double time_scale{1.0};
};

/// Parses a hover log: a header line naming the columns, then one comma-separated row per sample.
/// Blank lines and lines starting with '#' are skipped; other columns are ignored.
/// @return the log, or a message naming `source`, the line, the column and the bad value, e.g.
///         "hover.csv:7: column 'thrust': expected a finite number (got 'nan')". Errors: no
///         header, a required column missing, a row with too few fields, a non-number or
///         non-finite value, a thrust command outside [0, 1], time not increasing, no rows.
[[nodiscard]] std::expected<HoverLog, std::string> parseHoverLogCsv(
    std::istream& in, std::string_view source, const HoverLogColumns& columns = {});

/// Reads and parses `path` (see parseHoverLogCsv); a file that cannot be opened is an error.
[[nodiscard]] std::expected<HoverLog, std::string> readHoverLogCsv(
    const std::filesystem::path& path, const HoverLogColumns& columns = {});

/// Writes `log` as CSV with the default column names (vz_mps only if the log has it).
void writeHoverLogCsv(std::ostream& out, const HoverLog& log);

}  // namespace burrow::sysid
