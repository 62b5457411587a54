// The rolling controller of thesis §3.5.1 closed around the wheeled rigid body (RK4, 1 kHz).
#include "burrow/control/rolling_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "burrow/control/step_metrics.hpp"
#include "burrow/core/error.hpp"
#include "burrow/vehicle/ground.hpp"

namespace burrow::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 1e-3;

vehicle::RigidBodyOptions wheeled() {
  vehicle::RigidBodyOptions o;
  o.wheels = vehicle::WheelParams{};
  return o;
}

struct Loop {
  explicit Loop(const vehicle::GroundQuery& ground, RollingControllerParams params = {},
                double yaw = 0.0)
      : body(vehicle::MultirotorParams{}, wheeled()), controller(body.params(), params) {
    body.setGround(&ground);
    vehicle::RigidBodyState s;
    const vehicle::WheelParams w;
    s.position_m = Vec3(0.0, 0.0,
                        w.radius_m - body.params().mass_kg * body.params().gravity_mps2 /
                                         (2.0 * w.normal_stiffness_n_per_m));
    s.attitude = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
    body.reset(s);
  }
  RollingCommand step(const PositionTarget& target, double ff = 0.0) {
    const RollingCommand c = controller.update(target, body.state(), kDt, ff);
    body.setRotorCommands(c.rotor_speed_radps);
    body.step(kDt);
    return c;
  }
  [[nodiscard]] double yaw() const { return body.state().toState().yaw; }
  [[nodiscard]] double forwardSpeed() const {
    const double y = yaw();
    return body.state().velocity_mps.dot(Vec3(std::cos(y), std::sin(y), 0.0));
  }
  vehicle::RigidBody body;
  RollingController controller;
};

PositionTarget positionTarget(const Vec2& xy, double yaw = 0.0) {
  PositionTarget t;
  t.xy_control = ControlMode::Position;
  t.position = Vec3(xy.x(), xy.y(), 0.0);
  t.yaw = yaw;
  return t;
}

PositionTarget velocityTarget(double vx, double yaw_rate = 0.0) {
  PositionTarget t;
  t.xy_control = ControlMode::Velocity;
  t.xy_frame = Frame::GravityAlignedBody;
  t.velocity = Vec3(vx, 0.0, 0.0);
  t.yaw_rate = yaw_rate;
  return t;
}

TEST(RollingController, HoldsStillAtItsPosition) {
  const vehicle::PlaneGround ground;
  Loop loop(ground);
  for (int i = 0; i < 5000; ++i) {
    loop.step(positionTarget(Vec2::Zero()));
  }
  EXPECT_LT(loop.body.state().position_m.head<2>().norm(), 1e-3);
  EXPECT_NEAR(loop.yaw(), 0.0, 1e-3);
  EXPECT_TRUE(loop.body.onGround());
}

TEST(RollingController, VelocityStepOfTheTuningProcedure) {
  // Thesis §3.5.2: 0.5 m/s for 4 s, compare the distance with 2 m.
  const vehicle::PlaneGround ground;
  Loop loop(ground);
  std::vector<double> t;
  std::vector<double> v;
  double max_pitch = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const RollingCommand c = loop.step(velocityTarget(0.5));
    t.push_back(loop.body.state().stamp_s);
    v.push_back(loop.forwardSpeed());
    max_pitch = std::max(max_pitch, std::abs(c.pitch_rad));
  }
  const StepMetrics m = stepMetrics(t, v, 0.0, 0.5);
  const double distance = loop.body.state().position_m.x();
  std::printf(
      "[step metrics] rolling velocity 0.5 m/s: rise %.2f s, overshoot %.1f %%, "
      "settling %.2f s, steady-state error %.1f mm/s, distance %.2f m of 2 m, "
      "max pitch %.3f rad\n",
      m.rise_time_s, 100.0 * m.overshoot, m.settling_time_s, 1000.0 * m.steady_state_error,
      distance, max_pitch);
  EXPECT_LT(m.rise_time_s, 1.0);
  EXPECT_LT(m.overshoot, 0.15);
  EXPECT_LT(m.settling_time_s, 3.0);
  EXPECT_LT(m.steady_state_error, 0.01);
  EXPECT_GT(distance, 1.6);
  EXPECT_LT(distance, 2.0);
  EXPECT_NEAR(loop.body.state().position_m.y(), 0.0, 1e-3);
  EXPECT_TRUE(loop.body.onGround());
}

TEST(RollingController, PositionStepAheadSettles) {
  const vehicle::PlaneGround ground;
  Loop loop(ground);
  std::vector<double> t;
  std::vector<double> x;
  for (int i = 0; i < 12000; ++i) {
    loop.step(positionTarget(Vec2(2.0, 0.0)));
    t.push_back(loop.body.state().stamp_s);
    x.push_back(loop.body.state().position_m.x());
  }
  const StepMetrics m = stepMetrics(t, x, 0.0, 2.0);
  std::printf(
      "[step metrics] rolling position 2 m: rise %.2f s, overshoot %.1f %%, settling "
      "%.2f s, steady-state error %.1f mm\n",
      m.rise_time_s, 100.0 * m.overshoot, m.settling_time_s, 1000.0 * m.steady_state_error);
  EXPECT_LT(m.overshoot, 0.1);
  EXPECT_LT(m.settling_time_s, 10.0);
  EXPECT_LT(m.steady_state_error, 0.01);
}

TEST(RollingController, TurnsTowardsATargetToTheSideAndReachesIt) {
  const vehicle::PlaneGround ground;
  Loop loop(ground);
  for (int i = 0; i < 15000; ++i) {
    loop.step(positionTarget(Vec2(0.0, 2.0), std::numbers::pi / 2.0));
  }
  // Inside the heading deadband only the error along the heading is corrected (non-holonomic).
  EXPECT_LT((loop.body.state().position_m.head<2>() - Vec2(0.0, 2.0)).norm(),
            RollingControllerParams{}.heading_deadband_m);
  EXPECT_NEAR(loop.yaw(), std::numbers::pi / 2.0, 0.1);
}

TEST(RollingController, FollowsAYawRateOnACircle) {
  const vehicle::PlaneGround ground;
  Loop loop(ground);
  for (int i = 0; i < 8000; ++i) {
    loop.step(velocityTarget(0.5, 0.25));
  }
  // Steady: forward 0.5 m/s, turning at 0.25 rad/s (radius 2 m), no side slip.
  EXPECT_NEAR(loop.forwardSpeed(), 0.5, 0.02);
  const Vec3 w = loop.body.state().attitude * loop.body.state().angular_velocity_radps;
  EXPECT_NEAR(w.z(), 0.25, 0.02);
  const double y = loop.yaw();
  const double lateral = loop.body.state().velocity_mps.dot(Vec3(-std::sin(y), std::cos(y), 0));
  EXPECT_LT(std::abs(lateral), 0.01);
}

TEST(RollingController, IntegratorCarriesAnUphillRamp) {
  const double a = 5.0 * std::numbers::pi / 180.0;
  const vehicle::PlaneGround ramp = vehicle::PlaneGround::slope(a);
  Loop loop(ramp);
  for (int i = 0; i < 8000; ++i) {
    loop.step(velocityTarget(0.5));
  }
  // The speed along the slope: g (sin a + C_rr cos a) is carried by the integrator.
  EXPECT_NEAR(loop.body.state().velocity_mps.norm(), 0.5, 0.01);
  EXPECT_GT(loop.controller.velocityIntegral(), 0.8 * 9.81 * std::sin(a));
}

TEST(RollingController, AntiWindupHoldsTheIntegralWhileThePitchSaturates) {
  const vehicle::PlaneGround ground;
  RollingControllerParams p;
  p.max_pitch_rad = 0.05;  // a weak push: the 1.5 m/s setpoint saturates the pitch for seconds
  Loop loop(ground, p);
  double max_pitch = 0.0;
  bool saw_limit = false;
  for (int i = 0; i < 3000; ++i) {
    const RollingCommand c = loop.step(velocityTarget(1.5));
    saw_limit = saw_limit || c.pitch_limited;
    max_pitch = std::max(max_pitch, std::abs(c.pitch_setpoint_rad));
  }
  EXPECT_TRUE(saw_limit);
  EXPECT_LE(max_pitch, 0.05 + 1e-12);
  // Without conditional integration it would have wound up to the limit in these 3 s.
  EXPECT_LT(std::abs(loop.controller.velocityIntegral()), 0.5);
  EXPECT_LE(std::abs(loop.controller.velocityIntegral()), p.velocity_integral_limit_mps2);
}

TEST(RollingController, MomentsAreRotatedByThePitch) {
  const vehicle::MultirotorParams vp;
  RollingController c(vp);
  vehicle::RigidBodyState s;
  const double theta = 0.3;
  s.attitude = Quat(Eigen::AngleAxisd(theta, Vec3::UnitY()));
  PositionTarget t = velocityTarget(0.0);
  // A pure yaw-rate demand: ^r M_z = J_z k_d psi_dot_d, about the vertical.
  t.yaw_rate = 1.0;
  const RollingCommand cmd = c.update(t, s, kDt);
  const RollingControllerParams p;
  const double m_z =
      vp.inertia_kgm2.z() * (p.yaw_d_gain_per_s * 1.0 + p.yaw_p_gain_per_s2 * 1.0 * kDt);
  EXPECT_NEAR(cmd.moment_nm.z(), std::cos(theta) * m_z, 1e-9);
  EXPECT_NEAR(cmd.moment_nm.x(), -std::sin(theta) * m_z, 1e-9);
  EXPECT_NEAR(cmd.pitch_rad, theta, 1e-12);
  EXPECT_NEAR(cmd.collective_thrust_n, 0.5 * vp.mass_kg * vp.gravity_mps2, 1e-12);
}

TEST(RollingController, PitchFollowsTheAccelerationMixer) {
  const vehicle::MultirotorParams vp;
  RollingControllerParams p;
  p.velocity_i_gain_per_s2 = 0.0;
  RollingController c(vp, p);
  const vehicle::RigidBodyState s;
  const RollingCommand cmd = c.update(velocityTarget(0.4), s, kDt);
  const double a = p.velocity_gain_per_s * 0.4;
  EXPECT_NEAR(cmd.pitch_setpoint_rad,
              std::asin(vp.mass_kg * a / (0.5 * vp.mass_kg * vp.gravity_mps2)), 1e-12);
  EXPECT_NEAR(cmd.acceleration_mps2, a, 1e-12);
  EXPECT_FALSE(cmd.pitch_limited);
}

TEST(RollingController, NonFiniteStateIdlesTheRotorsAndSaysSo) {
  const vehicle::MultirotorParams vp;
  RollingController c(vp);
  vehicle::RigidBodyState s;
  s.velocity_mps.x() = kNaN;
  const RollingCommand cmd = c.update(velocityTarget(0.5), s, kDt);
  EXPECT_EQ(cmd.status, RollingStatus::NonFiniteState);
  EXPECT_TRUE(cmd.rotor_speed_radps.allFinite());
  EXPECT_NEAR(cmd.rotor_speed_radps.norm(), 0.0, 1e-9);
  EXPECT_NE(std::string(toString(cmd.status)).find("non-finite state"), std::string::npos);
  s = {};
  s.attitude = Quat(0.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(c.update(velocityTarget(0.5), s, kDt).status, RollingStatus::NonFiniteState);
}

TEST(RollingController, NonFiniteTargetStopsAndRecovers) {
  const vehicle::PlaneGround ground;
  Loop loop(ground);
  for (int i = 0; i < 3000; ++i) {
    loop.step(velocityTarget(0.8));
  }
  ASSERT_NEAR(loop.forwardSpeed(), 0.8, 0.05);
  PositionTarget bad = velocityTarget(kNaN);
  RollingCommand c;
  for (int i = 0; i < 3000; ++i) {
    c = loop.step(bad);
  }
  EXPECT_EQ(c.status, RollingStatus::NonFiniteTarget);
  EXPECT_TRUE(c.rotor_speed_radps.allFinite());
  EXPECT_NEAR(loop.forwardSpeed(), 0.0, 0.02);
  EXPECT_NEAR(loop.yaw(), 0.0, 0.01);
  EXPECT_EQ(loop.controller.update(positionTarget(Vec2(kNaN, 0.0)), loop.body.state(), kDt).status,
            RollingStatus::NonFiniteTarget);
  PositionTarget sensor = velocityTarget(0.5);
  sensor.xy_frame = Frame::Sensor;
  EXPECT_EQ(loop.controller.update(sensor, loop.body.state(), kDt).status,
            RollingStatus::UnsupportedFrame);
  EXPECT_EQ(loop.controller.update(velocityTarget(0.5), loop.body.state(), 0.0).status,
            RollingStatus::BadTimeStep);
  for (int i = 0; i < 3000; ++i) {
    c = loop.step(velocityTarget(0.5));
  }
  EXPECT_EQ(c.status, RollingStatus::Ok);
  EXPECT_NEAR(loop.forwardSpeed(), 0.5, 0.02);
}

TEST(RollingController, PitchLoopAloneOnAStandReachesTheSetpoint) {
  // The first test of the tuning procedure (§3.5.2): held steady, pitch commanded.
  vehicle::RigidBody body{vehicle::MultirotorParams{}, vehicle::RigidBodyOptions{}};
  RollingController controller(body.params());
  vehicle::RigidBodyState s;
  s.position_m = Vec3(0.0, 0.0, 1.0);
  body.reset(s);
  RollingCommand c;
  for (int i = 0; i < 6000; ++i) {
    c = controller.updatePitch(0.2, body.state(), kDt);
    body.setRotorCommands(c.rotor_speed_radps);
    body.step(kDt);
    vehicle::RigidBodyState held = body.state();
    held.position_m = s.position_m;
    held.velocity_mps.setZero();
    body.reset(held);
  }
  EXPECT_EQ(c.status, RollingStatus::Ok);
  // The integrator's slow pole (near -k_I / k_p) leaves a tail of a few mrad after 6 s.
  EXPECT_NEAR(c.pitch_rad, 0.2, 5e-3);
  EXPECT_DOUBLE_EQ(c.pitch_setpoint_rad, 0.2);
  EXPECT_NEAR(body.state().toState().yaw, 0.0, 1e-3);  // heading held
  EXPECT_NEAR(c.collective_thrust_n, 0.5 * 2.5 * 9.81, 1e-9);
  // Beyond the limit the setpoint is cut and says so; NaN commands level pitch.
  c = controller.updatePitch(2.0, body.state(), kDt);
  EXPECT_TRUE(c.pitch_limited);
  EXPECT_DOUBLE_EQ(c.pitch_setpoint_rad, RollingControllerParams{}.max_pitch_rad);
  c = controller.updatePitch(kNaN, body.state(), kDt);
  EXPECT_EQ(c.status, RollingStatus::NonFiniteTarget);
  EXPECT_DOUBLE_EQ(c.pitch_setpoint_rad, 0.0);
  c = controller.updatePitch(0.1, body.state(), 0.0);
  EXPECT_EQ(c.status, RollingStatus::BadTimeStep);
}

TEST(RollingControllerParams, BadGainsNameTheField) {
  const auto expectField = [](RollingControllerParams p, const std::string& field) {
    try {
      RollingController c(vehicle::MultirotorParams{}, p);
      ADD_FAILURE() << "no error for " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  RollingControllerParams p;
  p.position_gain_per_s = 0.0;
  expectField(p, "position_gain_per_s");
  p = {};
  p.yaw_d_gain_per_s = -1.0;
  expectField(p, "yaw_d_gain_per_s");
  p = {};
  p.pitch_i_gain_per_s3 =
      2.0 * p.pitch_p_gain_per_s2 * p.pitch_d_gain_per_s;  // > k_p k_d: unstable
  expectField(p, "pitch_i_gain_per_s3");
  p = {};
  p.max_pitch_rad = 2.0;
  expectField(p, "max_pitch_rad");
  p = {};
  p.thrust_fraction_of_weight = 1.0;
  expectField(p, "thrust_fraction_of_weight");
  p = {};
  p.velocity_gain_per_s = kNaN;
  expectField(p, "velocity_gain_per_s");
  vehicle::MultirotorParams vp;
  vp.mass_kg = -1.0;
  EXPECT_THROW(RollingController(vp, {}), ConfigError);
}

}  // namespace
}  // namespace burrow::control
