#pragma once
/// @file
/// Landing-site check from the downward height sensor (thesis §3 "LIDAR-based height sensor",
/// §10.3 "Landing Site Detection"): is the ground under the vehicle flat and smooth enough to land
/// or roll on? The hybrid client calls it before executing a landing.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "burrow/core/angles.hpp"
#include "burrow/core/types.hpp"

namespace burrow::terrain {

/// Thresholds of checkLandingSite.
struct LandingParams {
  /// Fewest finite points to judge (the Terabee sensor gives 64), >= 3.
  std::uint32_t min_points{16};
  double max_slope_rad{deg2rad(10.0)};  ///< steepest acceptable ground [rad], in (0, pi/2)
  double max_roughness_m{0.02};         ///< std deviation of the points about their plane [m], > 0
  /// Largest distance of any point from the plane (a rock, an edge) [m], > 0.
  double max_deviation_m{0.05};
  /// Footprint spread below which the points are too collinear to define a plane [m], >= 0.
  double min_spread_m{0.02};

  /// @throws ConfigError naming the field and the bad value.
  void validate(std::string_view prefix = "landing") const;
};

/// Why a site was refused (the first failed check; `reason` lists all of them).
enum class LandingRefusal : std::uint8_t {
  None,
  TooFewPoints,
  Degenerate,
  TooSteep,
  TooRough,
  Obstacle
};

std::string_view toString(LandingRefusal refusal);

/// Outcome of checkLandingSite. Measured values are NaN when they could not be computed.
struct LandingVerdict {
  bool ok{false};
  LandingRefusal refusal{LandingRefusal::TooFewPoints};
  std::string reason;                  ///< empty when ok; otherwise "; "-separated failed checks
  std::size_t points_used{0};          ///< finite points
  double slope_rad{0.0};               ///< ground slope w.r.t. gravity [rad]
  double roughness_m{0.0};             ///< std deviation about the plane [m]
  double max_deviation_m{0.0};         ///< largest |distance| to the plane [m]
  double ground_distance_m{0.0};       ///< distance from the body origin to the plane [m]
  Vec3 normal_gravity{Vec3::UnitZ()};  ///< plane normal in the gravity-aligned frame, z >= 0
};

/// Judges the ground under the vehicle from the downward height sensor's cloud.
/// @param height_sensor_cloud_body points [m] in the body frame; non-finite points are skipped.
/// @param R_gravity_body body attitude (roll, pitch) mapping body to gravity-aligned axes, so
///        that the slope is measured against gravity; identity if the body is level.
/// @throws ConfigError if `params` is invalid.
/// Thread safe (pure function).
[[nodiscard]] LandingVerdict checkLandingSite(std::span<const Vec3f> height_sensor_cloud_body,
                                              const LandingParams& params,
                                              const Mat3& R_gravity_body = Mat3::Identity());

}  // namespace burrow::terrain
