#pragma once
/// @file
/// A vertical reference with its frame (thesis appendix "Mobility Service Algorithms": goals with
/// x and y in one frame and z in another, e.g. "z in the ground frame").

#include <string_view>

#include "burrow/core/frames.hpp"
#include "burrow/core/modes.hpp"
#include "burrow/planning/planner.hpp"

namespace burrow {

/// Desired z of the vehicle and how to reach it.
///
/// - `control == Position`: reach and hold `value_m` in `frame`.
/// - `control == Velocity`: move at `velocity_mps` (+ up) until `value_m` in `frame` is reached;
///   `value_m` is the limit of the motion (e.g. the ground for landing).
struct ZReference {
  ZFrame frame{ZFrame::Odometry};  ///< reference of `value_m`
  double value_m{0.0};             ///< [m] in `frame` (ZFrame documents the sign of each frame)
  ControlMode control{ControlMode::Position};
  double velocity_mps{0.0};  ///< vertical velocity [m/s], + up; meaningful for Velocity control

  friend bool operator==(const ZReference&, const ZReference&) = default;
};

/// Converts a z reference to an absolute z in the odometry frame [m].
///
/// Ground: `z_odom - bottom + value`; Ceiling: `z_odom + top - value`; Body: `z_odom + value`;
/// Odometry: `value`. When the clearance a frame needs is unknown, the current height `z_odom` is
/// returned (hold), never an invented ground or ceiling.
/// @param z_odom current z of the body origin in the odometry frame [m]
/// @param clearance latest top and bottom clearance [m]
[[nodiscard]] double zInOdometry(const ZReference& z, double z_odom, const Clearance& clearance);

}  // namespace burrow
