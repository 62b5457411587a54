#pragma once
/// @file
/// A simulated manual hover flight, the test flight of thesis §3.5.2 ("the pilot would increase
/// thrust until the vehicle was able to hover steadily"): a pilot model (a PID on the altitude
/// with a wandering stick) flies the rigid body of vehicle::RigidBody with four equal rotor
/// commands through take-off, two hovers and a landing, and the log records the command and a
/// noisy altitude. The hover command of the model is exactly its thrust rating, so the log is an
/// oracle for estimateThrustRating.

#include <cstdint>
#include <utility>
#include <vector>

#include "burrow/sysid/hover_log.hpp"
#include "burrow/vehicle/rigid_body.hpp"

namespace burrow::sysid {

/// The flight.
struct HoverFlightOptions {
  vehicle::MultirotorParams vehicle{};  ///< its thrust_rating is the truth
  /// Altitude setpoint (time [s], height above the floor [m]), linear in between, held after the
  /// last point. Default: on the floor 2 s, up to 1 m, hover, up to 1.5 m, hover, land.
  std::vector<std::pair<double, double>> profile{{0.0, 0.0},  {2.0, 0.0},  {5.0, 1.0},
                                                 {16.0, 1.0}, {18.0, 1.5}, {27.0, 1.5},
                                                 {30.0, 0.0}, {32.0, 0.0}};
  double duration_s{32.0};        ///< > 0
  double sample_rate_hz{50.0};    ///< log rate, > 0 (the physics runs at 1 kHz)
  double altitude_noise_m{0.01};  ///< white noise on the logged altitude (sd) [m], >= 0
  /// The stick wanders: an Ornstein-Uhlenbeck process added to the command (sd, [0, 1] units)
  /// with this correlation time, >= 0.
  double stick_noise{0.004};
  double stick_correlation_s{0.3};           ///< > 0
  bool log_vertical_velocity{false};         ///< also log v_z
  double vertical_velocity_noise_mps{0.01};  ///< white noise on the logged v_z (sd) [m/s], >= 0
  std::uint64_t seed{1};

  /// @throws ConfigError naming the field and the value.
  void validate() const;
};

/// Flies `options` and returns the log (source "simulated manual flight").
/// @throws ConfigError if `options` is invalid.
[[nodiscard]] HoverLog simulateHoverFlight(const HoverFlightOptions& options = {});

}  // namespace burrow::sysid
