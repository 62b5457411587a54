#include "burrow/sysid/thrust_rating.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "burrow/core/validation.hpp"

namespace burrow::sysid {
namespace {

/// Slope of the least-squares line through (x[i], y[i]), i in [begin, end); 0 if degenerate.
template <typename X, typename Y>
double slope(std::size_t begin, std::size_t end, X x, Y y) {
  const double n = static_cast<double>(end - begin);
  double sx = 0.0;
  double sy = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    sx += x(i);
    sy += y(i);
  }
  const double mx = sx / n;
  const double my = sy / n;
  double sxx = 0.0;
  double sxy = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    sxx += (x(i) - mx) * (x(i) - mx);
    sxy += (x(i) - mx) * (y(i) - my);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

/// Two-sided 97.5 % quantile of Student's t with `dof` degrees of freedom.
double studentT975(std::size_t dof) {
  static constexpr std::array<double, 30> kTable{
      12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
      2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
      2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof == 0) {
    return std::numeric_limits<double>::infinity();
  }
  return dof <= kTable.size() ? kTable[dof - 1] : 1.96;
}

}  // namespace

void ThrustRatingOptions::validate() const {
  constexpr std::string_view kPrefix = "ThrustRatingOptions";
  validation::requirePositive(kPrefix, "max_vertical_speed_mps", max_vertical_speed_mps);
  validation::requireNonNegative(kPrefix, "min_height_m", min_height_m);
  validation::requirePositive(kPrefix, "min_segment_s", min_segment_s);
  validation::requirePositive(kPrefix, "velocity_window_s", velocity_window_s);
  validation::requirePositive(kPrefix, "block_s", block_s);
  validation::requirePositive(kPrefix, "gravity_mps2", gravity_mps2);
}

std::expected<ThrustRatingEstimate, std::string> estimateThrustRating(
    const HoverLog& log, const ThrustRatingOptions& options) {
  options.validate();
  const auto& s = log.samples;
  const std::size_t n = s.size();
  constexpr std::size_t kMinSamples = 10;
  const double duration = n > 0 ? s.back().time_s - s.front().time_s : 0.0;
  if (n < kMinSamples || duration < options.min_segment_s) {
    return std::unexpected(fmt::format(
        "{}: too short for a thrust rating: {} samples over {:.3g} s (need at least {} samples "
        "and one hover segment of {:.3g} s)",
        log.source, n, duration, kMinSamples, options.min_segment_s));
  }

  ThrustRatingEstimate e;
  e.vertical_velocity_mps.resize(n);
  if (log.has_vertical_velocity) {
    for (std::size_t i = 0; i < n; ++i) {
      e.vertical_velocity_mps[i] = s[i].vertical_velocity_mps;
    }
  } else {
    // Centred least-squares slope of the altitude (one-sided near the ends).
    const double half = 0.5 * options.velocity_window_s;
    std::size_t lo = 0;
    std::size_t hi = 0;
    for (std::size_t i = 0; i < n; ++i) {
      while (s[i].time_s - s[lo].time_s > half) {
        ++lo;
      }
      while (hi < n && s[hi].time_s - s[i].time_s <= half) {
        ++hi;
      }
      e.vertical_velocity_mps[i] = hi - lo >= 2
                                       ? slope(
                                             lo, hi, [&](std::size_t k) { return s[k].time_s; },
                                             [&](std::size_t k) { return s[k].altitude_m; })
                                       : 0.0;
    }
  }
  double ground = s[0].altitude_m;
  for (const auto& x : s) {
    ground = std::min(ground, x.altitude_m);
  }
  // Gaps: a sample more than 5 median periods after its predecessor starts a new stretch.
  std::vector<double> periods;
  for (std::size_t i = 1; i < n; ++i) {
    periods.push_back(s[i].time_s - s[i - 1].time_s);
  }
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
  const double max_gap = 5.0 * periods[periods.size() / 2];

  const auto steady = [&](std::size_t i) {
    return std::abs(e.vertical_velocity_mps[i]) <= options.max_vertical_speed_mps &&
           s[i].altitude_m - ground >= options.min_height_m;
  };
  e.hovering.assign(n, false);
  double longest = 0.0;
  for (std::size_t i = 0; i < n;) {
    if (!steady(i)) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < n && steady(j) && s[j].time_s - s[j - 1].time_s <= max_gap) {
      ++j;
    }
    const double length = s[j - 1].time_s - s[i].time_s;
    longest = std::max(longest, length);
    if (length >= options.min_segment_s && j - i >= 3) {
      HoverSegment g;
      g.begin = i;
      g.end = j;
      g.start_s = s[i].time_s;
      g.end_s = s[j - 1].time_s;
      double su = 0.0;
      double sz = 0.0;
      for (std::size_t k = i; k < j; ++k) {
        su += s[k].thrust_command;
        sz += s[k].altitude_m;
        e.hovering[k] = true;
      }
      g.mean_thrust_command = su / static_cast<double>(j - i);
      g.mean_altitude_m = sz / static_cast<double>(j - i);
      g.mean_acceleration_mps2 = slope(
          i, j, [&](std::size_t k) { return s[k].time_s; },
          [&](std::size_t k) { return e.vertical_velocity_mps[k]; });
      g.thrust_rating =
          g.mean_thrust_command / (1.0 + g.mean_acceleration_mps2 / options.gravity_mps2);
      e.segments.push_back(g);
    }
    i = j;
  }
  if (e.segments.empty()) {
    return std::unexpected(fmt::format(
        "{}: no hover segment: no stretch of at least {:.3g} s with |v_z| <= {:.3g} m/s at "
        "least {:.3g} m above the lowest altitude (the longest steady stretch: {:.3g} s)",
        log.source, options.min_segment_s, options.max_vertical_speed_mps, options.min_height_m,
        longest));
  }

  // Duration-weighted mean of the corrected commands; block means for the confidence.
  double weighted = 0.0;
  double sum_u = 0.0;
  double sum_u2 = 0.0;
  std::vector<double> blocks;
  for (const HoverSegment& g : e.segments) {
    const double scale = 1.0 / (1.0 + g.mean_acceleration_mps2 / options.gravity_mps2);
    const double length = g.end_s - g.start_s;
    weighted += length * g.thrust_rating;
    e.hover_time_s += length;
    e.hover_samples += g.end - g.begin;
    std::size_t k = g.begin;
    while (k < g.end) {
      double block_sum = 0.0;
      std::size_t count = 0;
      const double block_start = s[k].time_s;
      while (k < g.end && s[k].time_s - block_start < options.block_s) {
        block_sum += scale * s[k].thrust_command;
        sum_u += s[k].thrust_command;
        sum_u2 += s[k].thrust_command * s[k].thrust_command;
        ++count;
        ++k;
      }
      blocks.push_back(block_sum / static_cast<double>(count));
    }
  }
  e.thrust_rating = weighted / e.hover_time_s;
  const double m = static_cast<double>(e.hover_samples);
  e.command_std_dev = std::sqrt(std::max(0.0, sum_u2 / m - (sum_u / m) * (sum_u / m)));
  e.blocks = blocks.size();
  double block_mean = 0.0;
  for (const double b : blocks) {
    block_mean += b;
  }
  block_mean /= static_cast<double>(blocks.size());
  double var = 0.0;
  for (const double b : blocks) {
    var += (b - block_mean) * (b - block_mean);
  }
  const std::size_t dof = blocks.size() - 1;
  e.standard_error =
      dof > 0 ? std::sqrt(var / static_cast<double>(dof) / static_cast<double>(blocks.size()))
              : std::numeric_limits<double>::infinity();
  const double half_width = studentT975(dof) * e.standard_error;
  e.ci95_low = e.thrust_rating - half_width;
  e.ci95_high = e.thrust_rating + half_width;
  if (!(e.thrust_rating > 0.0 && e.thrust_rating < 1.0)) {
    return std::unexpected(fmt::format(
        "{}: the hover command {:.4g} is outside (0, 1): is the thrust column normalised?",
        log.source, e.thrust_rating));
  }
  return e;
}

}  // namespace burrow::sysid
