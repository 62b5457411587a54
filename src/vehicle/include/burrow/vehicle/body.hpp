#pragma once
/// @file
/// Geometry of the rollocopter-like body: collision volume, wheels and wheel sonars (thesis §6.3.1
/// "wheels are removed using a PCL Crop Box Filter", §9.2.2 "two sonar sensors, one at the base of
/// each wheel", eq. 9.1).
///
/// Body frame: origin at the IMU on the wheel axle, x forward, y left, z up. The two wheels are
/// discs in the x-z plane centred at (0, +-wheel_offset_y_m, 0).

#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "burrow/core/types.hpp"

namespace burrow::sim {

/// Axis-aligned box in the body frame: (min corner, max corner) [m].
using BodyBox = std::pair<Vec3, Vec3>;

/// Vehicle dimensions [m].
struct VehicleBody {
  double radius_m{0.35};         ///< collision sphere/cylinder radius around the body origin, > 0
  double half_height_m{0.15};    ///< half height of the collision cylinder, > 0
  double wheel_radius_m{0.2};    ///< > 0; the axle is at the body origin
  double wheel_width_m{0.05};    ///< > 0
  double wheel_offset_y_m{0.3};  ///< |y| of each wheel's mid-plane, > wheel_width_m / 2

  /// @throws ConfigError naming the field and its value.
  void validate(std::string_view prefix = "VehicleBody") const;

  /// Crop boxes around the wheels in the body frame (left wheel first), grown by `margin_m` on
  /// every side, for removing the wheels from the cloud.
  /// @param margin_m [m], >= 0 (negative values are treated as 0).
  [[nodiscard]] std::vector<BodyBox> wheelCropBoxes(double margin_m = 0.0) const;

  /// Sonar positions at the bottom of each wheel in the body frame (left first) [m]:
  /// (0, +-wheel_offset_y_m, -wheel_radius_m). They point down (-z).
  [[nodiscard]] std::vector<Vec3> sonarPositions() const;

  /// Bottom clearance of the body origin from the sonar ranges, thesis eq. 9.1:
  /// d_bc = min(d_s1, d_s2) + r_wheel [m]. Non-finite or negative ranges (no echo) are skipped;
  /// nullopt when none is usable.
  [[nodiscard]] std::optional<double> bottomClearanceFromSonar(
      std::span<const double> ranges_m) const;
};

}  // namespace burrow::sim
