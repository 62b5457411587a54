#pragma once
/// @file
/// Vehicle state as estimated by odometry.

#include "burrow/core/transform.hpp"
#include "burrow/core/types.hpp"

namespace burrow {

/// Vehicle state at one instant. Position, velocity and acceleration are the body origin's,
/// expressed in the odometry frame.
struct State {
  double stamp{0.0};            ///< time [s]
  Vec3 position{Vec3::Zero()};  ///< body origin in the odometry frame [m]
  Vec3 velocity{Vec3::Zero()};  ///< odometry frame [m/s]
  Vec3 acceleration{Vec3::Zero()};  ///< odometry frame [m/s^2]
  double roll{0.0};             ///< [rad], Z-Y'-X'' convention (transform.hpp)
  double pitch{0.0};            ///< [rad]
  double yaw{0.0};              ///< heading in the odometry frame [rad]
  double yaw_rate{0.0};         ///< [rad/s]

  /// T_odom_body from position and roll/pitch/yaw.
  [[nodiscard]] Transform3 odomFromBody() const;
  /// T_odom_gravity-aligned-body: position and yaw only.
  [[nodiscard]] Transform3 odomFromGravityAlignedBody() const;
  /// Velocity expressed in the gravity-aligned body frame [m/s].
  [[nodiscard]] Vec3 velocityInGravityAlignedBody() const;
  /// Acceleration expressed in the gravity-aligned body frame [m/s^2].
  [[nodiscard]] Vec3 accelerationInGravityAlignedBody() const;
  /// True when every field is finite.
  [[nodiscard]] bool isFinite() const;
};

}  // namespace burrow
