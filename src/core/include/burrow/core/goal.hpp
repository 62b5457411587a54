#pragma once
/// @file
/// Goal for the local planner (thesis §6.2 "Goal Callback", §7.2.3).

#include "burrow/core/frames.hpp"
#include "burrow/core/types.hpp"

namespace burrow {

/// A goal point. In the body frame it moves with the vehicle: (1, 0, 0) is wall following.
struct Goal {
  Frame frame{Frame::GravityAlignedBody};  ///< Odometry or GravityAlignedBody
  Vec3 position{1.0, 0.0, 0.0};            ///< [m] in `frame`

  /// Wall following: a goal 1 m ahead in the gravity-aligned body frame.
  static Goal wallFollowing() { return Goal{}; }
  static Goal inOdometry(const Vec3& p_odom) { return Goal{Frame::Odometry, p_odom}; }
};

}  // namespace burrow
