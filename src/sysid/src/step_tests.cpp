#include "burrow/sysid/step_tests.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "burrow/control/dynamic_vehicle.hpp"
#include "burrow/core/angles.hpp"
#include "burrow/core/validation.hpp"

namespace burrow::sysid {
namespace {

/// Heading test: driving time before the step [s].
constexpr double kRunUp_s = 2.0;

double pitchOf(const vehicle::RigidBodyState& s) {
  const Mat3 r = s.attitude.toRotationMatrix();
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const Vec3 b3 = r.col(2);
  return std::atan2(b3.dot(Vec3(std::cos(yaw), std::sin(yaw), 0.0)), b3.z());
}

bool upright(const vehicle::RigidBodyState& s) {
  return s.isFinite() && (s.attitude * Vec3::UnitZ()).z() > 0.5;
}

/// Metrics, ITAE and the completion flag from the samples.
void finish(StepResult& r, const StepTestSetup& setup) {
  if (!r.completed) {
    return;
  }
  r.metrics = control::stepMetrics(r.time_s, r.response, r.initial, r.final, setup.metrics);
  const double step = std::abs(r.final - r.initial);
  double itae = 0.0;
  for (std::size_t i = 1; i < r.time_s.size(); ++i) {
    const double dt = r.time_s[i] - r.time_s[i - 1];
    itae += r.time_s[i] * std::abs(r.final - r.response[i]) * dt;
  }
  const double t_end = r.time_s.empty() ? 1.0 : r.time_s.back();
  r.itae = itae / (step * 0.5 * t_end * t_end);
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < r.time_s.size(); ++i) {
    if (r.time_s[i] >= 0.5 * t_end) {
      sum += (r.final - r.response[i]) * (r.final - r.response[i]);
      ++count;
    }
  }
  r.late_rms_error = count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

StepResult runPitch(const StepTest& test, const control::RollingControllerParams& gains,
                    const StepTestSetup& setup) {
  StepResult r;
  r.test = test;
  vehicle::RigidBody body(setup.multirotor, vehicle::RigidBodyOptions{});
  control::RollingController controller(setup.multirotor, gains);
  vehicle::RigidBodyState start;
  start.position_m = Vec3(0.0, 0.0, 1.0);  // on a stand: pinned at the axle
  start.rotor_speed_radps = vehicle::RotorVector::Constant(
      setup.multirotor.hoverRotorSpeedRadps() * std::sqrt(gains.thrust_fraction_of_weight));
  body.reset(start);
  const double h = setup.physics_step_s;
  const int per_sample = std::max(1, static_cast<int>(std::lround(setup.sample_period_s / h)));
  const long steps = std::lround(test.duration_s / h);
  r.initial = 0.0;
  r.final = test.step;
  r.completed = true;
  r.time_s.push_back(0.0);
  r.response.push_back(pitchOf(body.state()));
  for (long k = 1; k <= steps; ++k) {
    const control::RollingCommand c = controller.updatePitch(test.step, body.state(), h);
    body.setRotorCommands(c.rotor_speed_radps);
    body.step(h);
    vehicle::RigidBodyState s = body.state();
    s.position_m = start.position_m;
    s.velocity_mps.setZero();
    body.reset(s);
    if (!upright(s)) {
      r.completed = false;
      r.failure = "the body tipped beyond 60 deg or went non-finite";
      break;
    }
    r.max_abs_pitch_rad = std::max(r.max_abs_pitch_rad, std::abs(pitchOf(s)));
    if (k % per_sample == 0) {
      r.time_s.push_back(static_cast<double>(k) * h);
      r.response.push_back(pitchOf(s));
    }
  }
  finish(r, setup);
  return r;
}

StepResult runRolling(const StepTest& test, control::RollingControllerParams gains,
                      const StepTestSetup& setup) {
  StepResult r;
  r.test = test;
  if (test.kind == StepTestKind::Heading) {
    gains.max_speed_mps = std::min(gains.max_speed_mps, test.forward_speed_mps);
  }
  control::DynamicVehicleParams p;
  p.multirotor = setup.multirotor;
  p.wheels = wheelsOn(test.floor, setup.wheels);
  p.rolling = gains;
  p.physics_step_s = setup.physics_step_s;
  const double reach =
      std::abs(test.step) + 2.0 * gains.max_speed_mps * (test.duration_s + kRunUp_s);
  const double travel = test.kind == StepTestKind::Position ? std::abs(test.step) + 1.0 : reach;
  const auto ground =
      makeGround(test.floor, Vec2(-2.0, -travel - 1.0), Vec2(travel + 2.0, travel + 1.0));
  control::DynamicVehicle vehicle(p, ground.get());
  State start;
  const double sag = p.multirotor.mass_kg * p.multirotor.gravity_mps2 *
                     (1.0 - gains.thrust_fraction_of_weight) /
                     (2.0 * p.wheels.normal_stiffness_n_per_m);
  start.position = Vec3(0.0, 0.0, p.wheels.radius_m - sag + test.floor.bump_height_m);
  vehicle.reset(start, MobilityMode::Ground);
  const double dt = setup.sample_period_s;

  PositionTarget hold;
  hold.mobility_mode = MobilityMode::Ground;
  hold.xy_control = ControlMode::Position;
  hold.position = start.position;
  hold.yaw = 0.0;
  const long settle_steps = std::lround(setup.settle_s / dt);
  for (long k = 0; k < settle_steps; ++k) {
    vehicle.step(hold, sim::VehicleInputs{}, dt);
  }
  if (test.kind == StepTestKind::Heading) {
    // The heading is held while moving forward (§3.5.2): get up to speed first, heading held.
    PositionTarget drive;
    drive.mobility_mode = MobilityMode::Ground;
    drive.xy_control = ControlMode::Velocity;
    drive.xy_frame = Frame::GravityAlignedBody;
    drive.velocity = Vec3(test.forward_speed_mps, 0.0, 0.0);
    const long drive_steps = std::lround(kRunUp_s / dt);
    for (long k = 0; k < drive_steps; ++k) {
      vehicle.step(drive, sim::VehicleInputs{}, dt);
    }
  }
  const State s0 = vehicle.state();
  PositionTarget target;
  target.mobility_mode = MobilityMode::Ground;
  const auto forwardSpeed = [](const State& s) {
    return s.velocity.dot(Vec3(std::cos(s.yaw), std::sin(s.yaw), 0.0));
  };
  const auto value = [&](const State& s) {
    switch (test.kind) {
      case StepTestKind::Velocity:
        return forwardSpeed(s);
      case StepTestKind::Heading:
        return s0.yaw + angleDifference(s.yaw, s0.yaw);
      default:
        return (s.position - s0.position).dot(Vec3(std::cos(s0.yaw), std::sin(s0.yaw), 0.0));
    }
  };
  const Vec3 ahead(std::cos(s0.yaw), std::sin(s0.yaw), 0.0);
  switch (test.kind) {
    case StepTestKind::Velocity:
      target.xy_control = ControlMode::Velocity;
      target.xy_frame = Frame::GravityAlignedBody;
      target.velocity = Vec3(test.step, 0.0, 0.0);
      r.initial = forwardSpeed(s0);
      r.final = test.step;
      break;
    case StepTestKind::Heading: {
      // A target far away at the new bearing: the heading setpoint steps, the speed is limited.
      const double bearing = s0.yaw + test.step;
      target.xy_control = ControlMode::Position;
      target.position = s0.position + 1000.0 * Vec3(std::cos(bearing), std::sin(bearing), 0.0);
      target.yaw = bearing;
      r.initial = s0.yaw;
      r.final = bearing;
      break;
    }
    default:
      target.xy_control = ControlMode::Position;
      target.position = s0.position + test.step * ahead;
      target.yaw = s0.yaw;
      r.initial = 0.0;
      r.final = test.step;
      break;
  }
  r.completed = true;
  r.time_s.push_back(0.0);
  r.response.push_back(value(s0));
  const long steps = std::lround(test.duration_s / dt);
  for (long k = 1; k <= steps; ++k) {
    vehicle.step(target, sim::VehicleInputs{}, dt);
    const State& s = vehicle.state();
    if (!upright(vehicle.body().state())) {
      r.completed = false;
      r.failure = "the body tipped beyond 60 deg or went non-finite";
      break;
    }
    r.max_abs_pitch_rad = std::max(r.max_abs_pitch_rad, std::abs(pitchOf(vehicle.body().state())));
    r.time_s.push_back(static_cast<double>(k) * dt);
    r.response.push_back(value(s));
  }
  if (r.completed && test.kind == StepTestKind::Velocity) {
    r.distance_m = (vehicle.state().position - s0.position).dot(ahead);
  }
  finish(r, setup);
  return r;
}

}  // namespace

std::string_view toString(StepTestKind kind) {
  switch (kind) {
    case StepTestKind::Pitch:
      return "pitch";
    case StepTestKind::Velocity:
      return "velocity";
    case StepTestKind::Heading:
      return "heading";
    case StepTestKind::Position:
      return "position";
  }
  return "unknown";
}

void StepTest::validate() const {
  const std::string prefix = "StepTest(" + name + ")";
  if (!(step != 0.0) || !std::isfinite(step)) {
    validation::fail(prefix, "step", "finite and != 0", step);
  }
  validation::requirePositive(prefix, "duration_s", duration_s);
  validation::requirePositive(prefix, "forward_speed_mps", forward_speed_mps);
  floor.validate();
}

void StepTestSetup::validate() const {
  constexpr std::string_view kPrefix = "StepTestSetup";
  multirotor.validate("StepTestSetup.multirotor");
  wheels.validate("StepTestSetup.wheels");
  if (!(physics_step_s > 0.0 && physics_step_s <= 0.002)) {
    validation::fail(kPrefix, "physics_step_s", "in (0, 0.002]", physics_step_s);
  }
  if (!(sample_period_s >= physics_step_s) || !std::isfinite(sample_period_s)) {
    validation::fail(kPrefix, "sample_period_s", ">= physics_step_s and finite", sample_period_s);
  }
  validation::requireNonNegative(kPrefix, "settle_s", settle_s);
  metrics.validate();
}

std::vector<StepTest> tuningProcedure() {
  std::vector<StepTest> tests;
  const auto add = [&](std::string name, StepTestKind kind, double step, double duration,
                       Floor floor = flatFloor()) {
    StepTest t;
    t.name = std::move(name);
    t.kind = kind;
    t.step = step;
    t.duration_s = duration;
    t.floor = std::move(floor);
    tests.push_back(std::move(t));
  };
  add("pitch_forward", StepTestKind::Pitch, 0.2, 2.0);
  add("pitch_back", StepTestKind::Pitch, -0.2, 2.0);
  add("velocity_0.5", StepTestKind::Velocity, 0.5, 4.0);
  add("heading_flat", StepTestKind::Heading, 0.3, 6.0, flatFloor());
  add("heading_dirt", StepTestKind::Heading, 0.3, 6.0, dirtFloor());
  add("heading_gravel", StepTestKind::Heading, 0.3, 6.0, gravelFloor());
  add("position_0.5", StepTestKind::Position, 0.5, 10.0);
  add("position_1", StepTestKind::Position, 1.0, 10.0);
  add("position_2", StepTestKind::Position, 2.0, 12.0);
  return tests;
}

StepResult runStepTest(const StepTest& test, const control::RollingControllerParams& gains,
                       const StepTestSetup& setup) {
  test.validate();
  setup.validate();
  gains.validate();
  return test.kind == StepTestKind::Pitch ? runPitch(test, gains, setup)
                                          : runRolling(test, gains, setup);
}

std::vector<StepResult> runStepTests(const std::vector<StepTest>& tests,
                                     const control::RollingControllerParams& gains,
                                     const StepTestSetup& setup) {
  std::vector<StepResult> results;
  results.reserve(tests.size());
  for (const StepTest& t : tests) {
    results.push_back(runStepTest(t, gains, setup));
  }
  return results;
}

}  // namespace burrow::sysid
