#include "burrow/core/transform.hpp"

#include <cmath>
#include <numbers>

#include "burrow/core/state.hpp"

namespace burrow {

Mat3 rotationFromRollPitchYaw(const RollPitchYaw& rpy) {
  return (Eigen::AngleAxisd(rpy.yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.roll, Vec3::UnitX()))
      .toRotationMatrix();
}

RollPitchYaw rollPitchYawFromRotation(const Mat3& r) {
  RollPitchYaw rpy;
  const double sp = -r(2, 0);
  if (std::abs(sp) >= 1.0 - 1e-12) {
    rpy.pitch = std::copysign(std::numbers::pi / 2.0, sp);
    rpy.roll = 0.0;
    rpy.yaw = std::atan2(-r(0, 1), r(1, 1));
    return rpy;
  }
  rpy.pitch = std::asin(sp);
  rpy.roll = std::atan2(r(2, 1), r(2, 2));
  rpy.yaw = std::atan2(r(1, 0), r(0, 0));
  return rpy;
}

Transform3 makeTransform(const RollPitchYaw& rpy, const Vec3& translation) {
  Transform3 t = Transform3::Identity();
  t.linear() = rotationFromRollPitchYaw(rpy);
  t.translation() = translation;
  return t;
}

Transform3 makeYawTransform(double yaw, const Vec3& translation) {
  return makeTransform({0.0, 0.0, yaw}, translation);
}

Transform3 State::odomFromBody() const { return makeTransform({roll, pitch, yaw}, position); }

Transform3 State::odomFromGravityAlignedBody() const { return makeYawTransform(yaw, position); }

Vec3 State::velocityInGravityAlignedBody() const {
  return Eigen::AngleAxisd(-yaw, Vec3::UnitZ()) * velocity;
}

Vec3 State::accelerationInGravityAlignedBody() const {
  return Eigen::AngleAxisd(-yaw, Vec3::UnitZ()) * acceleration;
}

bool State::isFinite() const {
  return std::isfinite(stamp) && position.allFinite() && velocity.allFinite() &&
         acceleration.allFinite() && std::isfinite(roll) && std::isfinite(pitch) &&
         std::isfinite(yaw) && std::isfinite(yaw_rate);
}

}  // namespace burrow
