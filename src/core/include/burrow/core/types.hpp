#pragma once
/// @file
/// Basic linear-algebra aliases used across burrow. Frames are named in variables (p_odom, T_body_sensor).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace burrow {

using Vec3 = Eigen::Vector3d;   ///< 3-vector, double precision [m, m/s, ...]
using Vec3f = Eigen::Vector3f;  ///< 3-vector, single precision (point clouds)
using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
/// Rigid transform. `T_a_b` maps coordinates expressed in frame b into frame a: p_a = T_a_b * p_b.
using Transform3 = Eigen::Isometry3d;

}  // namespace burrow
