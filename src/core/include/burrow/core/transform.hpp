#pragma once
/// @file
/// Rigid transforms from roll, pitch and yaw (thesis eq. 6.1-6.2).
///
/// Convention: intrinsic Z-Y'-X'' (yaw, then pitch, then roll), the aerospace / ROS `tf` convention:
///   R_odom_body = Rz(yaw) * Ry(pitch) * Rx(roll),
/// with the standard right-handed elementary rotations (positive angles rotate counter-clockwise
/// about the axis). Positive pitch therefore points the nose *down* (x toward -z) and positive
/// roll lowers the left side. The thesis prints the product in the other order and with the sign
/// of the pitch matrix flipped; see docs/architecture.md ("Frames and conventions").

#include "burrow/core/types.hpp"

namespace burrow {

/// Roll, pitch, yaw [rad] in the Z-Y'-X'' convention above.
struct RollPitchYaw {
  double roll{0.0};
  double pitch{0.0};
  double yaw{0.0};
};

/// Rotation matrix R = Rz(yaw) * Ry(pitch) * Rx(roll).
Mat3 rotationFromRollPitchYaw(const RollPitchYaw& rpy);

/// Inverse of rotationFromRollPitchYaw. Pitch is returned in [-pi/2, pi/2]; at the singularity
/// (|pitch| = pi/2) roll is set to 0 and the rotation about z goes into yaw.
RollPitchYaw rollPitchYawFromRotation(const Mat3& rotation);

/// Affine transform of eq. 6.1: rotation from roll/pitch/yaw, then translation [m].
Transform3 makeTransform(const RollPitchYaw& rpy, const Vec3& translation);

/// Rotation about z only (gravity-aligned frames).
Transform3 makeYawTransform(double yaw, const Vec3& translation);

}  // namespace burrow
