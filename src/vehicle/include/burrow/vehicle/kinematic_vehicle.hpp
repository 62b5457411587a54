#pragma once
/// @file
/// The low-fidelity kinematic vehicle of the thesis's unit-test simulator (chapter 9), implementing
/// the appendix "Simulator State Calculation Algorithms" (algorithms "Dynamics calculations, ground
/// mode", "X and Y dynamics calculations, aerial mode" for the odometry and body frames, and the
/// three z algorithms) with the appendix's typos corrected. docs/vehicle.md lists every equation,
/// every correction and every choice made where the appendix is silent.

#include <string_view>

#include "burrow/vehicle/vehicle_model.hpp"

namespace burrow::sim {

/// Parameters of KinematicVehicle.
struct KinematicParams {
  double horizon_s{1.0};               ///< planning time horizon T of the appendix [s], > 0
  double max_yaw_rate_rad_s{1.0};      ///< yaw rate psi_dot_o for yaw moves [rad/s], > 0
  double max_vertical_speed_mps{0.5};  ///< vertical speed z_dot_o for z position control [m/s], > 0
  double max_speed_mps{1.5};           ///< clamp on the horizontal speed [m/s], > 0
  double wheel_radius_m{0.2};          ///< r_wheel: body origin height when rolling [m], > 0
  /// The appendix lets the ground-mode yaw jump to psi_d in one step (position control) or by
  /// psi_dot_d * dt (velocity control). True limits both to max_yaw_rate_rad_s.
  bool limit_ground_yaw_rate{false};

  /// @throws ConfigError naming the field and its value, e.g.
  ///         "KinematicParams.horizon_s must be > 0 and finite (got -1)".
  void validate(std::string_view prefix = "KinematicParams") const;
};

/// Kinematic state update of the thesis simulator (appendix algorithms).
///
/// - Ground mode is non-holonomic: a forward body speed v_xb and a yaw change, then
///   x += v_xb cos(psi) dt, y += v_xb sin(psi) dt, z = ground_height + r_wheel.
/// - Aerial mode is holonomic in x-y; the yaw turns at max_yaw_rate towards psi_d (position
///   control) or at the commanded yaw rate (velocity control); z follows the z frame of the target.
/// - The horizontal speed is clamped to max_speed_mps.
/// - Roll and pitch stay 0 (as in the thesis's simulator); velocity, acceleration and yaw rate are
///   finite differences over the step.
/// - A non-finite setpoint component is ignored: that axis (x-y, z or yaw) holds. The state never
///   becomes NaN.
///
/// The mobility mode follows `target.mobility_mode` instantly. Not thread safe.
class KinematicVehicle final : public VehicleModel {
 public:
  /// @throws ConfigError if `params` is invalid.
  explicit KinematicVehicle(KinematicParams params = {});

  /// Places the vehicle at `state` in `mode`. Non-finite fields of `state` are replaced by 0.
  /// The state is kept as given (no snap to the ground); the first ground-mode step sets z.
  void reset(const State& state, MobilityMode mode) override;

  /// Advances the state by `dt_s` [s]. `target` is interpreted in the world frame (the simulator's
  /// odometry frame): position/yaw for position control, velocity/yaw_rate for velocity control.
  void step(const PositionTarget& target, const VehicleInputs& inputs, double dt_s) override;

  [[nodiscard]] const State& state() const override { return state_; }
  [[nodiscard]] MobilityMode mode() const override { return mode_; }
  [[nodiscard]] const KinematicParams& params() const { return params_; }

 private:
  KinematicParams params_;
  State state_;
  MobilityMode mode_{MobilityMode::Ground};
};

}  // namespace burrow::sim
