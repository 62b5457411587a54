#pragma once
/// @file
/// The thrust rating from a hover log (thesis §3.5.2, eq. thrust_rating1-2): TR = F_T / T_max,
/// the fraction of the maximum thrust that holds the vehicle at a steady altitude. With a thrust
/// command linear in thrust (normalised to [0, 1] of T_max) TR is the command at hover. The
/// thesis reads it off the plot of a manual flight (0.63 at 1 m, 12-15 s); here the hover
/// segments are found automatically and the command is averaged over them, corrected for the
/// residual vertical acceleration (u = TR (1 + a / g)), with a confidence interval from block
/// means. Level hover is assumed (the log has no attitude; a tilt theta adds 1 / cos theta).

#include <cstddef>
#include <expected>
#include <string>
#include <vector>

#include "burrow/sysid/hover_log.hpp"

namespace burrow::sysid {

/// How hover is recognised and the confidence computed.
struct ThrustRatingOptions {
  /// A sample hovers when |v_z| <= this [m/s], > 0.
  double max_vertical_speed_mps{0.05};
  /// ... and it is at least this high above the lowest altitude of the log (the ground: sitting
  /// on it, v_z = 0 at a command below hover) [m], >= 0.
  double min_height_m{0.3};
  /// Hover segments shorter than this are dropped [s], > 0.
  double min_segment_s{1.0};
  /// Without a v_z column, v_z is the slope of a least-squares line through the altitude over a
  /// centred window of this length [s], > 0.
  double velocity_window_s{0.5};
  /// Confidence: the hover samples are cut into blocks of this length (longer than the
  /// correlation time of the pilot's corrections); the spread of the block means gives the
  /// standard error [s], > 0.
  double block_s{0.5};
  double gravity_mps2{9.81};  ///< [m/s^2], > 0

  /// @throws ConfigError naming the field and the value.
  void validate() const;
};

/// One stretch of steady hover.
struct HoverSegment {
  std::size_t begin{0};  ///< first sample index
  std::size_t end{0};    ///< one past the last
  double start_s{0.0};
  double end_s{0.0};
  double mean_thrust_command{0.0};     ///< raw mean command [0, 1]
  double mean_altitude_m{0.0};         ///< [m]
  double mean_acceleration_mps2{0.0};  ///< slope of v_z over the segment [m/s^2]
  double thrust_rating{0.0};           ///< mean command / (1 + a / g)
};

/// The estimate and how sure it is.
struct ThrustRatingEstimate {
  double thrust_rating{0.0};   ///< hover command = T_hover / T_max, in (0, 1)
  double standard_error{0.0};  ///< of thrust_rating, from the block means
  double ci95_low{0.0};        ///< 95 % confidence interval (Student t over the blocks)
  double ci95_high{0.0};
  double command_std_dev{0.0};  ///< spread of the hover samples' commands (not of the estimate)
  double hover_time_s{0.0};     ///< total length of the segments [s]
  std::size_t hover_samples{0};
  std::size_t blocks{0};
  std::vector<HoverSegment> segments;
  /// v_z per sample as used (the log's, or derived from the altitude) [m/s].
  std::vector<double> vertical_velocity_mps;
  /// Per sample: inside a kept hover segment.
  std::vector<bool> hovering;
};

/// Finds the hover segments of `log` and estimates the thrust rating.
/// @return the estimate, or a message naming the log: too few samples or too short to find a
///         segment, no hover segment (with the longest steady stretch found), or an estimate
///         outside (0, 1).
/// @throws ConfigError if `options` is invalid.
[[nodiscard]] std::expected<ThrustRatingEstimate, std::string> estimateThrustRating(
    const HoverLog& log, const ThrustRatingOptions& options = {});

}  // namespace burrow::sysid
