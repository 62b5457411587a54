// Oracles are the appendix "Simulator State Calculation Algorithms" equations, evaluated by hand
// in each test (with the typos corrected as documented in docs/vehicle.md).
#include "burrow/vehicle/kinematic_vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"

namespace burrow::sim {
namespace {

constexpr double kTol = 1e-12;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

KinematicParams testParams() {
  KinematicParams p;
  p.horizon_s = 1.0;
  p.max_yaw_rate_rad_s = 1.0;
  p.max_vertical_speed_mps = 0.5;
  p.max_speed_mps = 1.5;
  p.wheel_radius_m = 0.2;
  return p;
}

State startState(double x = 1.0, double y = 2.0, double z = 1.0, double yaw = 0.3) {
  State s;
  s.stamp = 10.0;
  s.position = Vec3{x, y, z};
  s.yaw = yaw;
  return s;
}

KinematicVehicle makeVehicle(MobilityMode mode, const State& s = startState(),
                             KinematicParams p = testParams()) {
  KinematicVehicle v(p);
  v.reset(s, mode);
  return v;
}

PositionTarget target(MobilityMode mode, ControlMode xy, Frame frame,
                      ControlMode z = ControlMode::Position, ZFrame z_frame = ZFrame::Odometry) {
  PositionTarget t;
  t.mobility_mode = mode;
  t.xy_control = xy;
  t.z_control = z;
  t.xy_frame = frame;
  t.z_frame = z_frame;
  return t;
}

// ---------------------------------------------------------------- ground mode

TEST(KinematicVehicleGround, StraightLineSpeedFromPositionControl) {
  auto v = makeVehicle(MobilityMode::Ground, startState(0.0, 0.0, 0.2, 0.0));
  auto t = target(MobilityMode::Ground, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1.0, 0.0, 0.0};
  t.yaw = 0.0;
  VehicleInputs in;
  const double dt = 0.1;
  v.step(t, in, dt);
  // v_xd = (x_d - x_L) / T = 1 m/s, v_xb = v_xd cos(0) = 1 m/s.
  EXPECT_NEAR(v.state().position.x(), 0.1, kTol);
  EXPECT_NEAR(v.state().position.y(), 0.0, kTol);
  EXPECT_NEAR(v.state().velocity.x(), 1.0, kTol);
  EXPECT_NEAR(v.state().stamp, 10.1, kTol);
  // Second step: x_L = 0.1, v = 0.9 m/s (proportional approach).
  v.step(t, in, dt);
  EXPECT_NEAR(v.state().position.x(), 0.1 + 0.9 * dt, kTol);
  EXPECT_NEAR(v.state().acceleration.x(), (0.9 - 1.0) / dt, 1e-9);
}

TEST(KinematicVehicleGround, PositionControlEquations) {
  auto v = makeVehicle(MobilityMode::Ground);
  auto t = target(MobilityMode::Ground, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1.5, 2.4, 7.0};  // z is ignored when rolling
  t.yaw = 0.5;
  VehicleInputs in;
  in.ground_height_m = 0.7;
  const double dt = 0.1;
  v.step(t, in, dt);
  const double psi_l = 0.3;
  const double v_xd = (1.5 - 1.0) / 1.0;
  const double v_yd = (2.4 - 2.0) / 1.0;
  const double v_xb = v_xd * std::cos(psi_l) + v_yd * std::sin(psi_l);
  const double psi = 0.5;  // delta_psi = psi_d - psi_L, applied in one step
  EXPECT_NEAR(v.state().yaw, psi, kTol);
  EXPECT_NEAR(v.state().position.x(), 1.0 + v_xb * std::cos(psi) * dt, kTol);
  EXPECT_NEAR(v.state().position.y(), 2.0 + v_xb * std::sin(psi) * dt, kTol);
  EXPECT_NEAR(v.state().position.z(), 0.7 + 0.2, kTol);  // ground + r_wheel
  EXPECT_NEAR(v.state().yaw_rate, (psi - psi_l) / dt, 1e-9);
  EXPECT_EQ(v.state().roll, 0.0);
  EXPECT_EQ(v.state().pitch, 0.0);
  EXPECT_EQ(v.mode(), MobilityMode::Ground);
}

TEST(KinematicVehicleGround, HeadingJumpsToTargetInOneStep) {
  auto v = makeVehicle(MobilityMode::Ground);
  auto t = target(MobilityMode::Ground, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1.0, 2.0, 0.0};
  t.yaw = 2.0;
  v.step(t, {}, 0.01);
  EXPECT_NEAR(v.state().yaw, 2.0, kTol);
}

TEST(KinematicVehicleGround, HeadingJumpTakesShortestArcAcrossPi) {
  auto v = makeVehicle(MobilityMode::Ground, startState(1.0, 2.0, 0.2, 3.0));
  auto t = target(MobilityMode::Ground, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1.0, 2.0, 0.0};
  t.yaw = -3.0;
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, -3.0, kTol);
  // Shortest arc: +0.283 rad through pi, not -6 rad.
  EXPECT_NEAR(v.state().yaw_rate, (2.0 * std::numbers::pi - 6.0) / 0.1, 1e-9);
}

TEST(KinematicVehicleGround, YawRateLimitedWhenEnabled) {
  auto p = testParams();
  p.limit_ground_yaw_rate = true;
  auto v = makeVehicle(MobilityMode::Ground, startState(1.0, 2.0, 0.2, 3.0), p);
  auto t = target(MobilityMode::Ground, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1.0, 2.0, 0.0};
  t.yaw = -3.0;
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 3.1, kTol);  // +max_yaw_rate * dt, towards -3 through pi
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, wrapAngle(3.2), kTol);
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, -3.0, kTol);  // stops at psi_d
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, -3.0, kTol);

  auto rate = target(MobilityMode::Ground, ControlMode::Velocity, Frame::GravityAlignedBody);
  rate.yaw_rate = -5.0;
  v.step(rate, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, -3.1, kTol);
}

TEST(KinematicVehicleGround, VelocityControlOdometryFrameUsesSinForY) {
  auto v = makeVehicle(MobilityMode::Ground);
  auto t = target(MobilityMode::Ground, ControlMode::Velocity, Frame::Odometry);
  t.velocity = Vec3{0.6, 0.2, 0.0};
  t.yaw_rate = 0.5;
  const double dt = 0.1;
  v.step(t, {}, dt);
  const double psi_l = 0.3;
  const double v_xb = 0.6 * std::cos(psi_l) + 0.2 * std::sin(psi_l);
  const double psi = psi_l + 0.5 * dt;  // delta_psi = psi_dot_d * dt
  EXPECT_NEAR(v.state().yaw, psi, kTol);
  EXPECT_NEAR(v.state().position.x(), 1.0 + v_xb * std::cos(psi) * dt, kTol);
  EXPECT_NEAR(v.state().position.y(), 2.0 + v_xb * std::sin(psi) * dt, kTol);
  // The appendix's literal y = y_L + x_b cos(psi) would be different.
  EXPECT_GT(std::abs(v.state().position.y() - (2.0 + v_xb * std::cos(psi) * dt)), 1e-3);
  EXPECT_NEAR(v.state().yaw_rate, 0.5, 1e-9);
}

TEST(KinematicVehicleGround, VelocityControlBodyFrameIsNonHolonomic) {
  auto v = makeVehicle(MobilityMode::Ground);
  auto t = target(MobilityMode::Ground, ControlMode::Velocity, Frame::GravityAlignedBody);
  t.velocity = Vec3{0.8, 0.5, 0.0};  // lateral velocity cannot be followed when rolling
  t.yaw_rate = -0.4;
  const double dt = 0.05;
  v.step(t, {}, dt);
  const double psi = 0.3 - 0.4 * dt;
  EXPECT_NEAR(v.state().position.x(), 1.0 + 0.8 * std::cos(psi) * dt, kTol);
  EXPECT_NEAR(v.state().position.y(), 2.0 + 0.8 * std::sin(psi) * dt, kTol);
  // No motion along the body y axis.
  const Vec3 d = v.state().position - Vec3{1.0, 2.0, v.state().position.z()};
  EXPECT_NEAR(-std::sin(psi) * d.x() + std::cos(psi) * d.y(), 0.0, kTol);
}

TEST(KinematicVehicleGround, ForwardSpeedIsClamped) {
  auto v = makeVehicle(MobilityMode::Ground, startState(0.0, 0.0, 0.2, 0.0));
  auto t = target(MobilityMode::Ground, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{10.0, 0.0, 0.0};  // (x_d - x_L) / T = 10 m/s
  t.yaw = 0.0;
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().velocity.x(), 1.5, kTol);
  auto back = target(MobilityMode::Ground, ControlMode::Velocity, Frame::GravityAlignedBody);
  back.velocity = Vec3{-4.0, 0.0, 0.0};
  v.step(back, {}, 0.1);
  EXPECT_NEAR(v.state().velocity.x(), -1.5, kTol);
}

TEST(KinematicVehicleGround, BodyFramePositionIsADisplacement) {
  auto a = makeVehicle(MobilityMode::Ground);
  auto b = makeVehicle(MobilityMode::Ground);
  auto body = target(MobilityMode::Ground, ControlMode::Position, Frame::GravityAlignedBody);
  body.position = Vec3{1.0, 0.5, 0.0};
  body.yaw = 0.2;
  auto odom = target(MobilityMode::Ground, ControlMode::Position, Frame::Odometry);
  const double psi = 0.3;
  odom.position = Vec3{1.0 + std::cos(psi) - 0.5 * std::sin(psi),
                       2.0 + std::sin(psi) + 0.5 * std::cos(psi), 0.0};
  odom.yaw = psi + 0.2;
  a.step(body, {}, 0.1);
  b.step(odom, {}, 0.1);
  EXPECT_NEAR((a.state().position - b.state().position).norm(), 0.0, 1e-12);
  EXPECT_NEAR(a.state().yaw, b.state().yaw, 1e-12);
}

// ---------------------------------------------------------------- aerial x-y and yaw

TEST(KinematicVehicleAerial, OdometryPositionControl) {
  auto v = makeVehicle(MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1.8, 1.4, 1.0};
  t.yaw = 0.3;
  const double dt = 0.2;
  v.step(t, {}, dt);
  EXPECT_NEAR(v.state().position.x(), 1.0 + (1.8 - 1.0) / 1.0 * dt, kTol);
  EXPECT_NEAR(v.state().position.y(), 2.0 + (1.4 - 2.0) / 1.0 * dt, kTol);
  EXPECT_NEAR(v.state().position.z(), 1.0, kTol);
  EXPECT_NEAR(v.state().velocity.x(), 0.8, 1e-9);
  EXPECT_NEAR(v.state().velocity.y(), -0.6, 1e-9);
  EXPECT_EQ(v.mode(), MobilityMode::Aerial);
}

TEST(KinematicVehicleAerial, LongStepDoesNotOvershoot) {
  auto v = makeVehicle(MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1.5, 2.5, 1.0};
  t.yaw = 0.3;
  v.step(t, {}, 3.0);  // dt > T: T_eff = dt
  EXPECT_NEAR(v.state().position.x(), 1.5, kTol);
  EXPECT_NEAR(v.state().position.y(), 2.5, kTol);
}

TEST(KinematicVehicleAerial, OdometryVelocityControl) {
  auto v = makeVehicle(MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Velocity, Frame::Odometry);
  t.velocity = Vec3{0.4, -0.9, 0.0};
  t.yaw_rate = 0.0;
  const double dt = 0.1;
  v.step(t, {}, dt);
  EXPECT_NEAR(v.state().position.x(), 1.0 + 0.4 * dt, kTol);
  EXPECT_NEAR(v.state().position.y(), 2.0 - 0.9 * dt, kTol);
  EXPECT_NEAR(v.state().yaw, 0.3, kTol);
}

TEST(KinematicVehicleAerial, BodyVelocityRotatedByYaw) {
  auto v = makeVehicle(MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Velocity, Frame::GravityAlignedBody,
                  ControlMode::Velocity, ZFrame::Body);
  t.velocity = Vec3{0.7, 0.4, 0.0};
  t.yaw_rate = 0.5;
  const double dt = 0.1;
  v.step(t, {}, dt);
  const double psi_l = 0.3;  // rotation by the latest yaw, before the yaw update
  EXPECT_NEAR(v.state().position.x(), 1.0 + (0.7 * std::cos(psi_l) - 0.4 * std::sin(psi_l)) * dt,
              kTol);
  EXPECT_NEAR(v.state().position.y(), 2.0 + (0.7 * std::sin(psi_l) + 0.4 * std::cos(psi_l)) * dt,
              kTol);
  EXPECT_NEAR(v.state().position.z(), 1.0, kTol);  // not r_wheel (appendix typo)
  EXPECT_NEAR(v.state().yaw, psi_l + 0.5 * dt, kTol);
}

TEST(KinematicVehicleAerial, HorizontalSpeedClampedKeepingDirection) {
  auto v = makeVehicle(MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Velocity, Frame::Odometry);
  t.velocity = Vec3{3.0, 4.0, 0.0};
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().velocity.x(), 0.9, 1e-9);
  EXPECT_NEAR(v.state().velocity.y(), 1.2, 1e-9);
}

TEST(KinematicVehicleAerial, YawRateLimitedAndStopsAtTarget) {
  auto v = makeVehicle(MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1.0, 2.0, 1.0};
  t.yaw = 0.55;  // positive change requested
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 0.4, kTol);  // psi_L + dt * psi_dot_o
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 0.5, kTol);
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 0.55, kTol);  // psi > psi_d -> psi = psi_d
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 0.55, kTol);
  EXPECT_NEAR(v.state().yaw_rate, 0.0, kTol);
  t.yaw = 0.4;  // negative change requested
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 0.45, kTol);
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 0.4, kTol);
}

TEST(KinematicVehicleAerial, YawWrapsAroundPi) {
  auto v = makeVehicle(MobilityMode::Aerial, startState(1.0, 2.0, 1.0, 3.0));
  auto t = target(MobilityMode::Aerial, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1.0, 2.0, 1.0};
  t.yaw = -3.0;  // shortest arc is +0.283 rad through pi
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 3.1, kTol);
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 3.2 - 2.0 * std::numbers::pi, kTol);
  EXPECT_NEAR(v.state().yaw_rate, 1.0, 1e-9);
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, -3.0, kTol);
  EXPECT_GT(v.state().yaw_rate, 0.0);
  EXPECT_LT(v.state().yaw_rate, 1.0);
}

TEST(KinematicVehicleAerial, VelocityControlIntegratesClampedYawRate) {
  auto v = makeVehicle(MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Velocity, Frame::Odometry);
  t.yaw_rate = 0.5;
  t.yaw = -2.0;  // ignored: velocity control uses the yaw rate
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 0.35, kTol);
  t.yaw_rate = -5.0;
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 0.25, kTol);  // clamped to max_yaw_rate
  // No usable yaw rate: the appendix behaviour, move towards psi_d.
  t.yaw_rate = kNaN;
  t.yaw = 1.0;
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().yaw, 0.35, kTol);
}

// ---------------------------------------------------------------- aerial z

KinematicVehicle aerialAt(double z) {
  return makeVehicle(MobilityMode::Aerial, startState(1.0, 2.0, z));
}

PositionTarget holdXy(ControlMode z_control, ZFrame z_frame) {
  auto t = target(MobilityMode::Aerial, ControlMode::Position, Frame::Odometry, z_control, z_frame);
  t.position = Vec3{1.0, 2.0, 0.0};
  t.yaw = 0.3;
  return t;
}

TEST(KinematicVehicleZ, BodyFrameVelocityUsesDisplacementOverHorizon) {
  auto v = aerialAt(1.0);
  auto t = holdXy(ControlMode::Velocity, ZFrame::Body);
  t.position.z() = 0.4;  // z_d
  t.velocity.z() = 9.0;  // not used in the body frame (appendix)
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.0 + 0.4 / 1.0 * 0.1, kTol);
}

TEST(KinematicVehicleZ, BodyFramePositionMovesTowardsDisplacement) {
  auto v = aerialAt(1.0);
  auto t = holdXy(ControlMode::Position, ZFrame::Body);
  t.position.z() = -0.03;
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().position.z(), 0.97, kTol);
  t.position.z() = 1.0;
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().position.z(), 0.97 + 0.05, kTol);
}

TEST(KinematicVehicleZ, OdometryPositionRateLimitedAndClamped) {
  auto v = aerialAt(1.0);
  auto t = holdXy(ControlMode::Position, ZFrame::Odometry);
  t.position.z() = 2.0;  // positive change
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.05, kTol);  // z_L + dt * z_dot_o
  EXPECT_NEAR(v.state().velocity.z(), 0.5, 1e-9);
  t.position.z() = 1.07;
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.07, kTol);  // z > z_d -> z = z_d
  t.position.z() = 0.0;                             // negative change
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.02, kTol);
}

TEST(KinematicVehicleZ, VelocityControlInOdometryGroundCeiling) {
  for (const ZFrame frame : {ZFrame::Odometry, ZFrame::Ground, ZFrame::Ceiling}) {
    auto v = aerialAt(1.0);
    auto t = holdXy(ControlMode::Velocity, frame);
    t.velocity.z() = -0.3;
    t.position.z() = 5.0;  // ignored
    VehicleInputs in;
    in.bottom_clearance_m = 0.8;
    in.top_clearance_m = 1.0;
    v.step(t, in, 0.1);
    EXPECT_NEAR(v.state().position.z(), 1.0 - 0.3 * 0.1, kTol) << toString(frame);
  }
}

TEST(KinematicVehicleZ, GroundFramePositionFromBottomClearance) {
  auto v = aerialAt(1.0);
  auto t = holdXy(ControlMode::Position, ZFrame::Ground);
  t.position.z() = 1.5;
  VehicleInputs in;
  in.bottom_clearance_m = 0.8;  // z_ground = z - d_bc = 0.2, goal z_d + z_ground = 1.7
  in.ground_height_m = -100.0;  // not used when the clearance is known
  v.step(t, in, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.05, kTol);
  t.position.z() = 0.82;  // goal 1.02 (clearance measured from the new z: 1.05 - 0.85 = 0.2)
  in.bottom_clearance_m = 0.85;
  v.step(t, in, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.02, kTol);
}

TEST(KinematicVehicleZ, GroundFramePositionFallsBackToGroundHeight) {
  auto v = aerialAt(1.0);
  auto t = holdXy(ControlMode::Position, ZFrame::Ground);
  t.position.z() = 0.6;
  VehicleInputs in;
  in.ground_height_m = 0.5;  // goal 1.1
  v.step(t, in, 0.4);
  EXPECT_NEAR(v.state().position.z(), 1.1, kTol);
  in.bottom_clearance_m = kNaN;  // a non-finite clearance counts as unknown
  in.ground_height_m = 0.0;      // goal 0.6: move down by 0.5 * 0.4
  v.step(t, in, 0.4);
  EXPECT_NEAR(v.state().position.z(), 0.9, kTol);
}

TEST(KinematicVehicleZ, CeilingFramePositionFromTopClearance) {
  auto v = aerialAt(1.0);
  auto t = holdXy(ControlMode::Position, ZFrame::Ceiling);
  t.position.z() = 0.5;
  VehicleInputs in;
  in.top_clearance_m = 1.0;  // z_ceiling = z + d_tc = 2.0, goal z_ceiling - z_d = 1.5
  v.step(t, in, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.05, kTol);
  in.top_clearance_m = 0.95;  // same ceiling
  t.position.z() = 0.98;      // goal 1.02
  v.step(t, in, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.02, kTol);
  t.position.z() = 0.5;  // goal 1.5; the literal "z_ceiling = z_d" would descend to 0.5
  in.top_clearance_m = 0.98;
  v.step(t, in, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.07, kTol);
}

TEST(KinematicVehicleZ, CeilingFrameWithoutClearanceHolds) {
  auto v = aerialAt(1.0);
  auto t = holdXy(ControlMode::Position, ZFrame::Ceiling);
  t.position.z() = 0.5;
  v.step(t, {}, 0.1);
  EXPECT_NEAR(v.state().position.z(), 1.0, kTol);
}

// ---------------------------------------------------------------- modes, robustness, params

TEST(KinematicVehicle, LandingSnapsToGroundAndTakeOffKeepsHeight) {
  auto v = makeVehicle(MobilityMode::Aerial, startState(1.0, 2.0, 1.5));
  auto t = target(MobilityMode::Ground, ControlMode::Velocity, Frame::GravityAlignedBody);
  VehicleInputs in;
  in.ground_height_m = 0.3;
  v.step(t, in, 0.1);
  EXPECT_EQ(v.mode(), MobilityMode::Ground);
  EXPECT_NEAR(v.state().position.z(), 0.5, kTol);
  t.mobility_mode = MobilityMode::Aerial;
  t.z_control = ControlMode::Velocity;
  t.z_frame = ZFrame::Odometry;
  t.velocity.z() = 0.2;
  v.step(t, in, 0.1);
  EXPECT_EQ(v.mode(), MobilityMode::Aerial);
  EXPECT_NEAR(v.state().position.z(), 0.52, kTol);
}

TEST(KinematicVehicle, ResetClearsAttitudeAndNonFinite) {
  KinematicVehicle v(testParams());
  State s = startState();
  s.roll = 0.2;
  s.pitch = -0.1;
  s.velocity.x() = kNaN;
  s.yaw = 4.0;
  v.reset(s, MobilityMode::Aerial);
  EXPECT_EQ(v.state().roll, 0.0);
  EXPECT_EQ(v.state().pitch, 0.0);
  EXPECT_TRUE(v.state().isFinite());
  EXPECT_NEAR(v.state().yaw, wrapAngle(4.0), kTol);
  EXPECT_EQ(v.mode(), MobilityMode::Aerial);
}

TEST(KinematicVehicle, NonFiniteTargetsAreIgnored) {
  for (const MobilityMode mode : {MobilityMode::Ground, MobilityMode::Aerial}) {
    for (const ControlMode xy : {ControlMode::Position, ControlMode::Velocity}) {
      for (const double bad : {kNaN, kInf, -kInf}) {
        auto v = makeVehicle(mode);
        auto t = target(mode, xy, Frame::Odometry, xy, ZFrame::Odometry);
        t.position = Vec3{bad, 2.0, bad};
        t.velocity = Vec3{0.1, bad, bad};
        t.yaw = bad;
        t.yaw_rate = bad;
        VehicleInputs in;
        in.ground_height_m = 0.0;
        v.step(t, in, 0.1);
        EXPECT_TRUE(v.state().isFinite());
        EXPECT_NEAR(v.state().position.x(), 1.0, kTol);
        EXPECT_NEAR(v.state().position.y(), 2.0, kTol);
        EXPECT_NEAR(v.state().yaw, 0.3, kTol);
        if (mode == MobilityMode::Aerial) {
          EXPECT_NEAR(v.state().position.z(), 1.0, kTol);
        }
      }
    }
  }
}

TEST(KinematicVehicle, NonFiniteOrNonPositiveStepIsANoOp) {
  auto v = makeVehicle(MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Velocity, Frame::Odometry);
  t.velocity = Vec3{1.0, 0.0, 0.0};
  for (const double dt : {0.0, -0.1, kNaN, kInf}) {
    v.step(t, {}, dt);
    EXPECT_NEAR(v.state().position.x(), 1.0, kTol);
    EXPECT_NEAR(v.state().stamp, 10.0, kTol);
  }
}

TEST(KinematicVehicle, HugeTargetsNeverProduceNaN) {
  auto v = makeVehicle(MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Position, Frame::Odometry);
  t.position = Vec3{1e308, -1e308, 1e308};
  t.yaw = 1e308;
  VehicleInputs in;
  in.bottom_clearance_m = 1e308;
  v.step(t, in, 1e-300);
  EXPECT_TRUE(v.state().isFinite());
  t.z_frame = ZFrame::Ground;
  v.step(t, in, 0.1);
  EXPECT_TRUE(v.state().isFinite());
}

TEST(KinematicParams, InvalidValuesThrowNamingFieldAndValue) {
  const auto expectThrow = [](KinematicParams p, const std::string& field) {
    try {
      p.validate();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  auto p = testParams();
  p.horizon_s = -1.0;
  expectThrow(p, "KinematicParams.horizon_s");
  p = testParams();
  p.max_yaw_rate_rad_s = 0.0;
  expectThrow(p, "max_yaw_rate_rad_s");
  p = testParams();
  p.max_vertical_speed_mps = kNaN;
  expectThrow(p, "max_vertical_speed_mps");
  p = testParams();
  p.max_speed_mps = kInf;
  expectThrow(p, "max_speed_mps");
  p = testParams();
  p.wheel_radius_m = -0.2;
  expectThrow(p, "wheel_radius_m");
  p.horizon_s = -1.0;
  EXPECT_THROW(KinematicVehicle{p}, ConfigError);
  try {
    KinematicParams q;
    q.horizon_s = -1.5;
    q.validate();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("-1.5"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(KinematicParams{}.validate());
}

TEST(KinematicVehicle, PolymorphicThroughInterface) {
  KinematicVehicle concrete(testParams());
  VehicleModel& model = concrete;
  model.reset(startState(), MobilityMode::Aerial);
  auto t = target(MobilityMode::Aerial, ControlMode::Velocity, Frame::Odometry);
  t.velocity = Vec3{0.5, 0.0, 0.0};
  model.step(t, {}, 0.2);
  EXPECT_NEAR(model.state().position.x(), 1.1, kTol);
}

}  // namespace
}  // namespace burrow::sim
