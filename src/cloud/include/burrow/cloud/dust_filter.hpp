#pragma once
/// @file
/// Dust filter (thesis §6.3.2): along each laser ring, dust returns show a much larger range
/// variance than walls. In dual-return mode the strongest return (dust) and the last return
/// (the wall behind it) are both present; the filter drops the dust and keeps the wall.
///
/// Algorithm (per ring, points ordered by azimuth):
/// 1. Dual return: a Strongest and a Last return at the same azimuth form one firing. The Last
///    return is always kept. The Strongest one is *suspect* when it is nearer than the Last by
///    more than dual_min_separation_m (the beam went through something to reach the wall).
/// 2. Two sequences per ring: the nearest return of each firing and the farthest one (identical
///    in single-return mode). Over a window of 2 * half_window + 1 consecutive returns, the
///    range variance is taken about a least-squares line range(azimuth), not about the mean:
///    a wall seen at a grazing angle has a steep but smooth range profile and must not look
///    like dust.
/// 3. A point within max_dust_range_m is dust when
///    - it is a suspect Strongest return and the window centred on it (nearest sequence) has a
///      variance above variance_threshold_m2, or
///    - otherwise, when *every* window of its sequence that contains it has a variance above the
///      threshold (an erosion: a wall point next to a dust cloud still has a clean window on its
///      other side and survives, as do the edges of solid objects at least one window wide).
///    Single and Both returns are judged on the farthest sequence, so a wall seen between dust
///    hits stays when the wall behind the dust is visible in the Last returns.
/// Limitations: objects narrower than one window (2 * half_window + 1 returns) within
/// max_dust_range_m and with a range contrast to their background look like dust. Rings are
/// not wrapped around +-pi. Non-finite points are ignored (kept, and not used in windows).
/// On the dust-free real VLP-16 sweep in test/data (cluttered, 94 % of returns within 8 m) the
/// defaults remove about 4.6 % of the points, at depth edges of clutter: enable it in dust only.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "burrow/core/point_cloud.hpp"

namespace burrow {

/// Parameters of DustFilter.
struct DustFilterParams {
  bool enabled{false};
  std::uint32_t half_window{3};        ///< neighbours on each side along the ring, [1, 1000]
  double variance_threshold_m2{0.02};  ///< local range variance above which a point is dust [m^2]
  double max_dust_range_m{8.0};        ///< points beyond this range are never treated as dust [m]
  bool dual_return{true};              ///< prefer the last return when a firing has two
  double dual_min_separation_m{0.3};   ///< strongest nearer than last by this much => suspect [m]
  /// A suspect (strongest nearer than last) is dust when at least this fraction of the firings
  /// within half_window along its ring are suspects too; > 1 disables the rule.
  double dual_neighbour_fraction{0.5};
  /// Second pass along each ring: a point (other than the last return of a split firing) whose
  /// half_window neighbours on each side were flagged as dust in at least this fraction is dust
  /// too; it catches the low-variance rims of dense dust clouds. > 1 disables the pass.
  double majority_fraction{0.6};
  /// @throws ConfigError on bad values.
  void validate() const;
};

/// Removes dust in place from a sensor-frame cloud (ranges are measured from the origin).
/// Uses `ring` and `return_type` of each point. Not thread safe (scratch buffers); no
/// allocation once the buffers have grown to the largest cloud seen.
class DustFilter {
 public:
  /// @throws ConfigError if params are invalid.
  explicit DustFilter(DustFilterParams params = {});
  /// Filters `points` in place, keeping the order of the survivors; returns the number removed.
  /// A disabled filter returns 0 and leaves `points` untouched.
  std::size_t apply(std::vector<Point>& points);
  [[nodiscard]] const DustFilterParams& params() const { return params_; }

 private:
  // Residual variance of every window of seq_ (indices into the cloud), stored per point.
  void scoreSequence();

  DustFilterParams params_;
  std::vector<std::uint32_t> order_;  // finite points by (ring, azimuth)
  std::vector<std::uint32_t> ring_start_;
  std::vector<float> range_;
  std::vector<float> azimuth_;
  std::vector<std::uint8_t> remove_;  // per point flags (see dust_filter.cpp)
  std::vector<float> centred_var_;    // per point
  std::vector<float> eroded_var_;     // per point
  std::vector<std::uint32_t> seq_;    // one sequence of the current ring
  std::vector<std::uint8_t> majority_;  // second-pass flags along seq_
  std::vector<float> seq_azimuth_;    // azimuth_ and range_ gathered along seq_
  std::vector<float> seq_range_;
  std::vector<float> window_var_;  // per window of seq_
  std::vector<std::pair<float, std::uint32_t>> sort_scratch_;
};

}  // namespace burrow
