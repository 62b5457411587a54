#pragma once
/// @file
/// The tuning procedure of thesis §3.5.2 as simulated step tests of the rolling controller
/// (§3.5.1), in the thesis's order, inner loop first:
/// 1. pitch: the vehicle held steady (its position pinned, free to rotate), pitch commanded
///    forward and back (RollingController::updatePitch);
/// 2. velocity: 0.5 m/s forward for 4 s on the flat floor, compared with the 2 m that asks for;
/// 3. heading: hold a heading while driving forward on flat, dirt and gravel-like floors
///    (floors.hpp): after 2 s at 0.5 m/s, a heading step towards a far target (speed limited);
/// 4. position: steps to a range of positions ahead.
/// Tests 2-4 run control::DynamicVehicle (the rolling controller on the wheeled rigid body, RK4,
/// 1 kHz). Each reports rise time, overshoot, settling time and steady-state error
/// (control::stepMetrics) and keeps the sampled response for the plots.

#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "burrow/control/rolling_controller.hpp"
#include "burrow/control/step_metrics.hpp"
#include "burrow/sysid/floors.hpp"
#include "burrow/vehicle/rigid_body.hpp"

namespace burrow::sysid {

/// Which loop a test exercises.
enum class StepTestKind {
  Pitch,     ///< response: the forward tilt [rad]
  Velocity,  ///< response: the forward speed [m/s]
  Heading,   ///< response: the yaw [rad]
  Position,  ///< response: the position along the initial heading [m]
};
[[nodiscard]] std::string_view toString(StepTestKind kind);

/// One step test.
struct StepTest {
  std::string name{"velocity_0.5"};
  StepTestKind kind{StepTestKind::Velocity};
  /// Size of the step: pitch [rad], forward speed [m/s], heading change [rad] (|step| <
  /// max_yaw_lead_rad keeps the setpoint a step), distance ahead [m]. != 0.
  double step{0.5};
  double duration_s{4.0};  ///< response recorded from the step on [s], > 0
  Floor floor{};
  /// Heading test: the forward speed limit while it drives towards the far target [m/s], > 0.
  double forward_speed_mps{0.5};

  /// @throws ConfigError naming the test, the field and the value.
  void validate() const;
};

/// The procedure of §3.5.2 in its order: pitch_forward (+0.2 rad), pitch_back (-0.2 rad),
/// velocity_0.5 (0.5 m/s, 4 s), heading_flat / heading_dirt / heading_gravel (0.3 rad at
/// 0.5 m/s, 6 s), position_0.5 / position_1 / position_2 [m] (10, 10, 12 s).
[[nodiscard]] std::vector<StepTest> tuningProcedure();

/// The vehicle and the simulation of the tests.
struct StepTestSetup {
  vehicle::MultirotorParams multirotor{};
  /// Wheel geometry and contact; rolling resistance and friction come from each test's floor.
  vehicle::WheelParams wheels{};
  double physics_step_s{0.001};   ///< in (0, 0.002] (DynamicVehicleParams)
  double sample_period_s{0.005};  ///< response sampling [s], >= physics_step_s
  /// Before the step the vehicle holds its start for this long on the floor (contact settles) [s].
  double settle_s{1.0};
  control::StepMetricsOptions metrics{};

  /// @throws ConfigError naming the field and the value.
  void validate() const;
};

/// Outcome of one test.
struct StepResult {
  StepTest test;
  /// The run stayed finite and upright (body z within 60 deg of vertical) to the end.
  bool completed{false};
  std::string failure;  ///< why not, when !completed
  control::StepMetrics metrics;
  double initial{0.0};           ///< response value at the step
  double final{0.0};             ///< setpoint after the step
  std::vector<double> time_s;    ///< from the step [s]
  std::vector<double> response;  ///< units as StepTestKind says
  /// Integral of t |final - y| dt over the test, normalised by |step| duration^2 / 2 (0 = an
  /// instant step, 1 = no response).
  double itae{0.0};
  /// RMS of final - y over the second half of the test (how well it holds under the floor's
  /// disturbances) [units of y].
  double late_rms_error{0.0};
  /// Velocity test: distance travelled along the heading (the thesis compares it with speed x
  /// time) [m]; NaN for the others.
  double distance_m{std::numeric_limits<double>::quiet_NaN()};
  double max_abs_pitch_rad{0.0};  ///< largest forward tilt seen [rad]
};

/// Runs `test` with the rolling controller gains `gains`. Deterministic.
/// @throws ConfigError if the test, the setup or the gains are invalid.
[[nodiscard]] StepResult runStepTest(const StepTest& test,
                                     const control::RollingControllerParams& gains,
                                     const StepTestSetup& setup = {});

/// runStepTest over `tests`, in order.
[[nodiscard]] std::vector<StepResult> runStepTests(const std::vector<StepTest>& tests,
                                                   const control::RollingControllerParams& gains,
                                                   const StepTestSetup& setup = {});

}  // namespace burrow::sysid
