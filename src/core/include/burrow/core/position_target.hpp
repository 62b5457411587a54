#pragma once
/// @file
/// The Position Target sent to the controller (thesis §6.2.6 "Timed Publisher").

#include "burrow/core/frames.hpp"
#include "burrow/core/modes.hpp"
#include "burrow/core/types.hpp"

namespace burrow {

/// Setpoint for the controller. Which fields are meaningful follows from the control modes:
/// position control uses `position`/`yaw`, velocity control uses `velocity`/`yaw_rate`.
struct PositionTarget {
  double stamp{0.0};                                ///< time the target was computed [s]
  MobilityMode mobility_mode{MobilityMode::Ground};
  ControlMode xy_control{ControlMode::Position};    ///< control mode in the x-y plane
  ControlMode z_control{ControlMode::Position};     ///< control mode along z
  Frame xy_frame{Frame::Odometry};                  ///< Odometry or GravityAlignedBody
  ZFrame z_frame{ZFrame::Odometry};                 ///< reference of position.z / velocity.z
  Vec3 position{Vec3::Zero()};  ///< desired position [m] (x, y in xy_frame; z in z_frame)
  Vec3 velocity{Vec3::Zero()};  ///< desired velocity [m/s] (x, y in xy_frame; z in z_frame)
  double yaw{0.0};              ///< desired heading [rad] in xy_frame
  double yaw_rate{0.0};         ///< desired yaw rate [rad/s]
};

}  // namespace burrow
