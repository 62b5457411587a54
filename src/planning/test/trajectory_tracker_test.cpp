#include "burrow/planning/trajectory_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"

namespace burrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

State stateAt(double t, const Vec3& p, const Vec3& v, double yaw) {
  State s;
  s.stamp = t;
  s.position = p;
  s.velocity = v;
  s.yaw = yaw;
  return s;
}

/// A 2 m primitive from `start` turning left: the quintic from (p0, v0) to an endpoint
/// `angle_deg` to the left at 1 m/s, as the generator makes them.
TrackingReference leftTurn(const State& start, MobilityMode mode, Frame frame = Frame::Odometry,
                           double angle_deg = 60.0) {
  const double h = frame == Frame::Odometry ? start.yaw : 0.0;
  const Vec3 p0 = frame == Frame::Odometry ? start.position : Vec3::Zero();
  const Vec3 v0 = frame == Frame::Odometry ? start.velocity
                                           : Vec3(std::cos(-start.yaw) * start.velocity.x() -
                                                      std::sin(-start.yaw) * start.velocity.y(),
                                                  std::sin(-start.yaw) * start.velocity.x() +
                                                      std::cos(-start.yaw) * start.velocity.y(),
                                                  0.0);
  const double a = h + deg2rad(angle_deg);
  const Vec3 d(std::cos(a), std::sin(a), 0.0);
  TrackingReference ref;
  ref.trajectory =
      Trajectory3::fromBoundary(p0, v0, Vec3::Zero(), p0 + 2.0 * d, d, Vec3::Zero(), 2.0);
  ref.frame = frame;
  ref.start = start;
  ref.mode = mode;
  return ref;
}

TEST(TrajectoryTracker, OnTheReferenceCommandsItsVelocity) {
  const State start = stateAt(10.0, Vec3(1.0, 2.0, 1.5), Vec3(1.0, 0.0, 0.0), 0.0);
  const TrackingReference ref = leftTurn(start, MobilityMode::Aerial);
  for (const double tau : {0.0, 0.3, 1.1, 2.0}) {
    const State now =
        stateAt(10.0 + tau, ref.trajectory.position(tau), ref.trajectory.velocity(tau), 0.0);
    const PositionTarget t = trackTrajectory(ref, now, 10.0 + tau, TrackingParams{});
    EXPECT_EQ(t.xy_control, ControlMode::Velocity);
    EXPECT_EQ(t.z_control, ControlMode::Velocity);
    EXPECT_EQ(t.xy_frame, Frame::Odometry);
    EXPECT_EQ(t.mobility_mode, MobilityMode::Aerial);
    EXPECT_NEAR((t.velocity - ref.trajectory.velocity(tau)).norm(), 0.0, 1e-9) << tau;
    EXPECT_NEAR((t.position - ref.trajectory.position(tau)).norm(), 0.0, 1e-9) << tau;
  }
  // Past the end the reference holds its endpoint state.
  const PositionTarget late = trackTrajectory(ref, std::nullopt, 20.0, TrackingParams{});
  EXPECT_NEAR((late.position - ref.trajectory.position(2.0)).norm(), 0.0, 1e-9);
}

TEST(TrajectoryTracker, CorrectsThePositionErrorWhenPlanningInOdometry) {
  const State start = stateAt(0.0, Vec3::Zero(), Vec3(1.0, 0.0, 0.0), 0.0);
  const TrackingReference ref = leftTurn(start, MobilityMode::Aerial);
  TrackingParams p;
  p.position_gain_1_s = 2.0;
  const double tau = 0.5;
  State now = stateAt(tau, ref.trajectory.position(tau) + Vec3(0.0, 0.1, -0.05),
                      ref.trajectory.velocity(tau), 0.0);
  PositionTarget t = trackTrajectory(ref, now, tau, p);
  const Vec3 expected = ref.trajectory.velocity(tau) + 2.0 * Vec3(0.0, -0.1, 0.05);
  EXPECT_NEAR((t.velocity - expected).norm(), 0.0, 1e-9);
  // The state is carried forward to the query time: 0.02 s later along its own velocity.
  t = trackTrajectory(ref, now, tau + 0.02, p);
  const Vec3 carried = now.position + now.velocity * 0.02;
  EXPECT_NEAR((t.velocity - (ref.trajectory.velocity(tau + 0.02) +
                             2.0 * (ref.trajectory.position(tau + 0.02) - carried)))
                  .norm(),
              0.0, 1e-9);
  // A state older than max_state_age_s, or none at all: feed-forward only.
  t = trackTrajectory(ref, now, tau + 0.5, p);
  EXPECT_NEAR((t.velocity - ref.trajectory.velocity(tau + 0.5)).norm(), 0.0, 1e-9);
  t = trackTrajectory(ref, std::nullopt, tau, p);
  EXPECT_NEAR((t.velocity - ref.trajectory.velocity(tau)).norm(), 0.0, 1e-9);
}

/// Closed loop at 100 Hz: a holonomic point (flying) or a unicycle (rolling) integrating the
/// commands, started on the reference. Returns the largest distance from the reference curve.
double closedLoopError(MobilityMode mode, double position_noise_m) {
  const State start = stateAt(0.0, Vec3::Zero(), Vec3(1.0, 0.0, 0.0), 0.0);
  // Rolling, 45 deg: the quintic's tangent then turns at most 1.6 rad/s, within the yaw limit.
  const TrackingReference ref =
      leftTurn(start, mode, Frame::Odometry, mode == MobilityMode::Ground ? 45.0 : 60.0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, position_noise_m);
  Vec3 p = start.position;
  double yaw = start.yaw;
  Vec3 v = start.velocity;
  double worst = 0.0;
  const double dt = 0.01;
  for (int k = 0; k < 200; ++k) {
    const double t = k * dt;
    State now = stateAt(t, p + Vec3(noise(rng), noise(rng), 0.0), v, yaw);
    const PositionTarget c = trackTrajectory(ref, now, t, TrackingParams{});
    if (mode == MobilityMode::Aerial) {
      v = c.velocity;
    } else {
      const Vec3 h(std::cos(yaw), std::sin(yaw), 0.0);
      yaw = wrapAngle(yaw + c.yaw_rate * dt);
      v = c.velocity.dot(h) * Vec3(std::cos(yaw), std::sin(yaw), 0.0);
    }
    p += v * dt;
    worst = std::max(worst, (p - ref.trajectory.position(t + dt)).norm());
  }
  return worst;
}

TEST(TrajectoryTracker, ClosedLoopStaysOnTheCheckedCurve) {
  // The appendix's position control flies the chord to the endpoint, which on this 60 deg turn
  // lies up to 0.34 m from the curve. Tracking stays within centimetres of it.
  EXPECT_LT(closedLoopError(MobilityMode::Aerial, 0.0), 0.01);
  EXPECT_LT(closedLoopError(MobilityMode::Ground, 0.0), 0.05);
  // With 2 cm of odometry noise per sample the error stays small (the gain filters it).
  EXPECT_LT(closedLoopError(MobilityMode::Aerial, 0.02), 0.06);
  EXPECT_LT(closedLoopError(MobilityMode::Ground, 0.02), 0.08);
}

TEST(TrajectoryTracker, RollingNeverDrivesBackwards) {
  // The reference leads straight behind the vehicle: no forward speed, turn towards it.
  const State start = stateAt(0.0, Vec3::Zero(), Vec3::Zero(), 0.0);
  TrackingReference ref;
  ref.trajectory =
      Trajectory3::fromBoundary(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3(-2.0, 0.1, 0.0),
                                Vec3(-1.0, 0.0, 0.0), Vec3::Zero(), 2.0);
  ref.start = start;
  ref.mode = MobilityMode::Ground;
  const PositionTarget t = trackTrajectory(ref, start, 0.5, TrackingParams{});
  EXPECT_DOUBLE_EQ(t.velocity.norm(), 0.0);
  EXPECT_NEAR(std::abs(t.yaw_rate), TrackingParams{}.max_yaw_rate_rad_s, 1e-12);
  EXPECT_EQ(t.velocity.z(), 0.0);
}

TEST(TrajectoryTracker, BodyFrameRotatesTheReferenceByTheYawTurnedSinceThePlan) {
  // Planned in the gravity-aligned body frame at yaw 0.3; the vehicle has since turned to 0.5.
  const State start =
      stateAt(0.0, Vec3(5.0, 5.0, 1.0), Vec3(std::cos(0.3), std::sin(0.3), 0.0), 0.3);
  const TrackingReference ref = leftTurn(start, MobilityMode::Aerial, Frame::GravityAlignedBody);
  const State now = stateAt(0.4, Vec3(99.0, 99.0, 1.0), Vec3::Zero(), 0.5);  // position unused
  const PositionTarget t = trackTrajectory(ref, now, 0.4, TrackingParams{});
  EXPECT_EQ(t.xy_frame, Frame::GravityAlignedBody);
  const Vec3 v_b0 = ref.trajectory.velocity(0.4);
  const double c = std::cos(-0.2);
  const double s = std::sin(-0.2);
  EXPECT_NEAR(t.velocity.x(), c * v_b0.x() - s * v_b0.y(), 1e-9);
  EXPECT_NEAR(t.velocity.y(), s * v_b0.x() + c * v_b0.y(), 1e-9);
  // The reported position is the reference in the odometry frame.
  const Vec3 p_b0 = ref.trajectory.position(0.4);
  EXPECT_NEAR(t.position.x(), 5.0 + std::cos(0.3) * p_b0.x() - std::sin(0.3) * p_b0.y(), 1e-9);
}

TEST(TrajectoryTracker, FlyingTurnsTheHeadingTowardsTheTangentAhead) {
  const State start = stateAt(0.0, Vec3::Zero(), Vec3(1.0, 0.0, 0.0), 0.0);
  const TrackingReference ref = leftTurn(start, MobilityMode::Aerial);
  const PositionTarget t = trackTrajectory(ref, start, 0.0, TrackingParams{});
  EXPECT_GT(t.yaw_rate, 0.0);  // the curve turns left
  const Vec3 ahead = ref.trajectory.velocity(0.5);
  EXPECT_NEAR(t.yaw, std::atan2(ahead.y(), ahead.x()), 1e-9);
}

TEST(TrajectoryTracker, NonFiniteInputsGiveAFiniteCommand) {
  const State start = stateAt(0.0, Vec3::Zero(), Vec3(1.0, 0.0, 0.0), 0.0);
  const TrackingReference ref = leftTurn(start, MobilityMode::Ground);
  State bad = start;
  bad.position.x() = kNaN;
  for (const double stamp : {kNaN, 0.5, std::numeric_limits<double>::infinity()}) {
    const PositionTarget t = trackTrajectory(ref, bad, stamp, TrackingParams{});
    EXPECT_TRUE(t.velocity.allFinite());
    EXPECT_TRUE(std::isfinite(t.yaw_rate));
    EXPECT_TRUE(std::isfinite(t.yaw));
  }
}

TEST(TrajectoryTracker, InvalidParametersNameTheKey) {
  TrackingParams p;
  p.position_gain_1_s = -1.0;
  try {
    p.validate();
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("local_planner.tracking.position_gain_1_s"),
              std::string::npos)
        << e.what();
  }
  p = TrackingParams{};
  p.max_state_age_s = kNaN;
  EXPECT_THROW(p.validate(), ConfigError);
  p = TrackingParams{};
  p.max_yaw_rate_rad_s = 0.0;
  EXPECT_THROW(p.validate(), ConfigError);
  EXPECT_NO_THROW(TrackingParams{}.validate());
}

}  // namespace
}  // namespace burrow
