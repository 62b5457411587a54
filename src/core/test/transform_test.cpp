#include "burrow/core/transform.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "burrow/core/angles.hpp"
#include "burrow/core/state.hpp"

namespace burrow {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Transform, ElementaryRotationsFollowTheRightHandRule) {
  const Vec3 x = Vec3::UnitX();
  // Positive yaw turns +x towards +y.
  EXPECT_TRUE((rotationFromRollPitchYaw({0, 0, kPi / 2}) * x).isApprox(Vec3::UnitY(), 1e-12));
  // Positive pitch turns +x towards -z (nose down).
  EXPECT_TRUE((rotationFromRollPitchYaw({0, kPi / 2, 0}) * x).isApprox(-Vec3::UnitZ(), 1e-12));
  // Positive roll turns +y towards +z.
  EXPECT_TRUE((rotationFromRollPitchYaw({kPi / 2, 0, 0}) * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));
}

TEST(Transform, CompositionOrderIsYawPitchRoll) {
  const RollPitchYaw rpy{0.1, -0.2, 0.3};
  const Mat3 expected = (Eigen::AngleAxisd(rpy.yaw, Vec3::UnitZ()) *
                         Eigen::AngleAxisd(rpy.pitch, Vec3::UnitY()) *
                         Eigen::AngleAxisd(rpy.roll, Vec3::UnitX()))
                            .toRotationMatrix();
  EXPECT_TRUE(rotationFromRollPitchYaw(rpy).isApprox(expected, 1e-12));
}

class RoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(RoundTrip, RollPitchYawSurvivesMatrixAndBack) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(GetParam()));
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> pitch(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int i = 0; i < 500; ++i) {
    const RollPitchYaw rpy{ang(rng), pitch(rng), ang(rng)};
    const RollPitchYaw back = rollPitchYawFromRotation(rotationFromRollPitchYaw(rpy));
    EXPECT_NEAR(angleDifference(back.roll, rpy.roll), 0.0, 1e-9);
    EXPECT_NEAR(back.pitch, rpy.pitch, 1e-9);
    EXPECT_NEAR(angleDifference(back.yaw, rpy.yaw), 0.0, 1e-9);
  }
}

TEST_P(RoundTrip, TransformInverseIsIdentity) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(GetParam()) + 100);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> pos(-50.0, 50.0);
  for (int i = 0; i < 200; ++i) {
    const Transform3 T = makeTransform({ang(rng), ang(rng) / 2, ang(rng)}, Vec3(pos(rng), pos(rng), pos(rng)));
    const Vec3 p(pos(rng), pos(rng), pos(rng));
    EXPECT_TRUE((T.inverse() * (T * p)).isApprox(p, 1e-9));
    EXPECT_TRUE((T * T.inverse()).matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-9));
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RoundTrip, ::testing::Values(1, 2, 3));

TEST(Transform, NearIdentityAndSingularity) {
  const RollPitchYaw tiny{1e-9, -1e-9, 1e-9};
  const RollPitchYaw back = rollPitchYawFromRotation(rotationFromRollPitchYaw(tiny));
  EXPECT_NEAR(back.roll, tiny.roll, 1e-12);
  EXPECT_NEAR(back.yaw, tiny.yaw, 1e-12);
  // At pitch = 90 deg the decomposition is not unique; the rotation must still be reproduced.
  const Mat3 r = rotationFromRollPitchYaw({0.4, kPi / 2, 0.2});
  EXPECT_TRUE(rotationFromRollPitchYaw(rollPitchYawFromRotation(r)).isApprox(r, 1e-9));
}

TEST(State, FramesAndBodyVelocity) {
  State s;
  s.position = Vec3(1, 2, 3);
  s.yaw = kPi / 2;
  s.velocity = Vec3(0, 1, 0);  // moving along +y in odom = forward in the body
  EXPECT_TRUE(s.velocityInGravityAlignedBody().isApprox(Vec3(1, 0, 0), 1e-12));
  EXPECT_TRUE((s.odomFromBody() * Vec3(1, 0, 0)).isApprox(Vec3(1, 3, 3), 1e-12));
  EXPECT_TRUE(s.isFinite());
  s.roll = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s.isFinite());
}

TEST(Angles, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(angleDifference(kPi - 0.1, -kPi + 0.1), -0.2, 1e-12);
}

}  // namespace
}  // namespace burrow
