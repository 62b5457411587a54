#pragma once
/// @file
/// Interface of a simulated vehicle: the state update of the unit-test simulator's timed
/// publisher (thesis §9.2.5). The kinematic model of the appendix "Simulator State Calculation
/// Algorithms" implements it (kinematic_vehicle.hpp); a dynamic model with real controllers can
/// replace it without touching the simulation runner.

#include <optional>

#include "burrow/core/modes.hpp"
#include "burrow/core/position_target.hpp"
#include "burrow/core/state.hpp"

namespace burrow::sim {

/// What the environment tells the vehicle model at one step.
struct VehicleInputs {
  /// Height of the body origin above the ground [m] (the simulator's sonar value, thesis eq. 9.1),
  /// or nullopt when no sonar sees the ground.
  std::optional<double> bottom_clearance_m;
  /// Distance from the body origin up to the ceiling [m], or nullopt when unknown.
  std::optional<double> top_clearance_m;
  /// z of the ground under the vehicle in the world/odometry frame [m].
  double ground_height_m{0.0};
};

/// A vehicle whose state is advanced by a setpoint. Not thread safe.
class VehicleModel {
 public:
  virtual ~VehicleModel();

  /// Places the vehicle at `state` (world frame) in mobility `mode`.
  virtual void reset(const State& state, MobilityMode mode) = 0;

  /// Advances the state by `dt_s` [s] towards `target`. A non-positive or non-finite `dt_s`
  /// leaves the state unchanged.
  virtual void step(const PositionTarget& target, const VehicleInputs& inputs, double dt_s) = 0;

  /// Current true state (world frame; stamp advanced by every step).
  [[nodiscard]] virtual const State& state() const = 0;

  /// Current mobility mode.
  [[nodiscard]] virtual MobilityMode mode() const = 0;

 protected:
  VehicleModel() = default;
  VehicleModel(const VehicleModel&) = default;
  VehicleModel& operator=(const VehicleModel&) = default;
  VehicleModel(VehicleModel&&) = default;
  VehicleModel& operator=(VehicleModel&&) = default;
};

}  // namespace burrow::sim
