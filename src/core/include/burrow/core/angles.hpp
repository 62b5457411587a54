#pragma once
/// @file
/// Angle helpers [rad].

#include <cmath>
#include <numbers>

namespace burrow {

/// Wraps an angle to (-pi, pi] [rad]. Non-finite input is returned unchanged.
inline double wrapAngle(double angle) {
  if (!std::isfinite(angle)) {
    return angle;
  }
  angle = std::remainder(angle, 2.0 * std::numbers::pi);
  if (angle <= -std::numbers::pi) {
    angle += 2.0 * std::numbers::pi;
  }
  return angle;
}

/// Signed shortest difference a - b wrapped to (-pi, pi] [rad].
inline double angleDifference(double a, double b) { return wrapAngle(a - b); }

inline constexpr double deg2rad(double deg) { return deg * std::numbers::pi / 180.0; }
inline constexpr double rad2deg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace burrow
