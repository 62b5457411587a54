#pragma once
/// @file
/// Electrical energy of a hybrid aerial-ground vehicle: rolling is cheap because the ground carries
/// the weight, flying pays the hover power (thesis §1, §2.3 and §10 "a lower cost was assigned to
/// the nodes on the ground which accounted for the decreased power consumption").
///
/// Power model [W]:
///   ground: P = idle + rolling_power + rolling_power_per_mps * |v|
///   aerial: P = idle + hover_power + flying_power_per_mps * |v_h| + climb_power_per_mps * max(v_z,
///   0)
/// The defaults come from momentum theory for a Rollocopter-like quadrotor (PropulsionFacts);
/// docs/vehicle.md gives the derivation with the numbers.

#include <string_view>

#include "burrow/core/modes.hpp"

namespace burrow::sim {

/// Physical facts the default power figures are derived from. SI units.
struct PropulsionFacts {
  double mass_kg{2.5};              ///< take-off mass [kg], > 0
  double gravity_mps2{9.80665};     ///< [m/s^2], > 0
  int rotor_count{4};               ///< >= 1
  double rotor_diameter_m{0.254};   ///< 10-inch propellers [m], > 0
  double air_density_kgpm3{1.225};  ///< sea level ISA [kg/m^3], > 0
  double figure_of_merit{0.6};      ///< ideal / actual rotor power in hover, (0, 1]
  double drive_efficiency{0.8};     ///< motor x ESC efficiency, (0, 1]
  double rolling_resistance{0.05};  ///< rolling resistance coefficient C_rr (rough floor), >= 0
  double motor_idle_power_w{3.0};   ///< per motor spinning at the armed minimum [W], >= 0
  double avionics_power_w{40.0};    ///< computer, LIDAR, cameras, flight controller [W], >= 0
  double drag_area_m2{0.1};         ///< C_d * frontal area [m^2], >= 0
  double reference_speed_mps{1.5};  ///< speed the cubic drag power is linearised at [m/s], > 0

  /// @throws ConfigError naming the field and its value.
  void validate(std::string_view prefix = "PropulsionFacts") const;
};

/// Power figures of the energy model [W]. The in-class defaults equal
/// energyParamsFrom(PropulsionFacts{}) to four significant digits (checked by a test).
struct EnergyParams {
  double rolling_power_w{16.01};          ///< propulsion while rolling at zero speed [W], >= 0
  double rolling_power_per_mps_w{1.532};  ///< extra rolling power per forward speed [W/(m/s)], >= 0
  double hover_power_w{358.9};            ///< propulsion in hover [W], >= 0
  double flying_power_per_mps_w{
      0.1723};                          ///< extra flying power per horizontal speed [W/(m/s)], >= 0
  double climb_power_per_mps_w{15.32};  ///< extra flying power per climb rate [W/(m/s)], >= 0
  double idle_power_w{40.0};            ///< avionics, always drawn [W], >= 0

  /// @throws ConfigError naming the field and its value.
  void validate(std::string_view prefix = "EnergyParams") const;

  /// Electrical power [W] in `mode` at horizontal speed `speed_mps` [m/s] (its magnitude is used)
  /// and vertical speed `climb_rate_mps` [m/s] (only climbing costs; aerial mode only).
  /// Non-finite speeds count as 0.
  [[nodiscard]] double power(MobilityMode mode, double speed_mps,
                             double climb_rate_mps = 0.0) const;
};

/// Power figures from momentum theory (docs/vehicle.md, "Energy model"):
///   hover_power = (m g)^1.5 / sqrt(2 rho A) / (FM * eta), A = n pi D^2 / 4
///   rolling_power = (C_rr m g)^1.5 / sqrt(2 rho A) / (FM * eta) + n * P_motor_idle
///   rolling_power_per_mps = C_rr m g / eta
///   flying_power_per_mps = 0.5 rho CdA v_ref^2 / eta
///   climb_power_per_mps = m g / (2 eta)
///   idle_power = P_avionics
/// @throws ConfigError if `facts` is invalid.
[[nodiscard]] EnergyParams energyParamsFrom(const PropulsionFacts& facts);

/// Integrates the electrical energy over a run, split by mobility mode. Not thread safe.
class EnergyMeter {
 public:
  /// @throws ConfigError if `params` is invalid.
  explicit EnergyMeter(EnergyParams params = {});

  /// Adds `dt_s` [s] at constant power params().power(mode, speed_mps). A non-positive or
  /// non-finite `dt_s` adds nothing. Exact for piecewise-constant power.
  void add(MobilityMode mode, double speed_mps, double dt_s);

  /// As add(mode, speed, dt) with the horizontal and vertical speeds separated [m/s], so that the
  /// climb power is counted in aerial mode.
  void add(MobilityMode mode, double horizontal_speed_mps, double vertical_speed_mps, double dt_s);

  /// Total energy [J].
  [[nodiscard]] double joules() const { return ground_j_ + aerial_j_; }
  /// Energy spent in `mode` [J].
  [[nodiscard]] double joulesIn(MobilityMode mode) const;
  /// Time spent in `mode` [s].
  [[nodiscard]] double secondsIn(MobilityMode mode) const;
  /// Clears the totals.
  void reset();
  [[nodiscard]] const EnergyParams& params() const { return params_; }

 private:
  EnergyParams params_;
  double ground_j_{0.0};
  double aerial_j_{0.0};
  double ground_s_{0.0};
  double aerial_s_{0.0};
};

}  // namespace burrow::sim
