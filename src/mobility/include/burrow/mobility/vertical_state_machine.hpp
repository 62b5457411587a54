#pragma once
/// @file
/// Height planning for aerial wall following (thesis §7.3 "Integration of a Bottom Clearance
/// Sensor" and "State Machine for Vertical Motion").
///
/// The height is planned relative to the ground from the bottom clearance, bounded by the top
/// clearance, and holds the middle of the passage when both clearances are known. When no
/// primitive is free (planner status Stuck) the vehicle descends to the minimum ground clearance,
/// then climbs to the maximum height or the ceiling limit, whichever is lower; as soon as a
/// primitive frees (status Running) it resumes forward motion at its current height.

#include <optional>
#include <string_view>

#include "burrow/core/modes.hpp"
#include "burrow/mobility/z_reference.hpp"
#include "burrow/planning/planner.hpp"

namespace burrow {

/// Parameters of the height planner and the vertical state machine [m, m/s].
struct VerticalParams {
  double min_ground_clearance_m{0.5};  ///< lowest height above the ground [m]
  double max_height_m{2.5};            ///< highest height above the ground [m]
  double ceiling_margin_m{0.5};        ///< smallest distance kept below the ceiling [m]
  double nominal_height_m{1.0};        ///< height held when only the ground is known [m]
  double vertical_speed_mps{0.3};      ///< speed of the stuck descent / climb [m/s]
  double height_tolerance_m{0.05};     ///< a limit counts as reached within this [m]

  /// @throws ConfigError naming the field and its value.
  void validate() const;
};

/// Height target from the clearances (thesis §7.3), with `nominal_m` clamped to
/// [min_ground_clearance_m, max_height_m] when only the ground is known.
///
/// - Both known: the middle of the passage `(bottom + top) / 2` above the ground, clamped to
///   [min_ground_clearance_m, min(max_height_m, bottom + top - ceiling_margin_m)]. When the passage
///   is too low for both bounds the middle is returned (equal margins are the best compromise).
/// - Bottom only: `nominal_m` (default `params.nominal_height_m`) clamped, in the ground frame.
/// - Top only: hold the current height (Body frame, 0), or keep `ceiling_margin_m` below the
///   ceiling (Ceiling frame) when the ceiling is closer than that.
/// - Neither: hold the current height (Body frame, 0).
/// The result is always Position control.
[[nodiscard]] ZReference heightTarget(const Clearance& clearance, const VerticalParams& params,
                                      std::optional<double> nominal_m = std::nullopt);

/// State of the vertical state machine (thesis Figure "State machine for vertical motion").
enum class VerticalState { Forward, Descending, Climbing };
std::string_view toString(VerticalState state);

/// Output of one VerticalStateMachine::update.
struct VerticalCommand {
  VerticalState state{VerticalState::Forward};
  ZReference z{};         ///< desired z (Ground frame, or Odometry from the last ground estimate)
  bool exhausted{false};  ///< Climbing reached its limit and still no primitive is free
  bool height_known{false};  ///< the height above the ground was known (measured or estimated)
};

/// The vertical state machine of §7.3. Deterministic; not thread safe.
class VerticalStateMachine {
 public:
  /// @throws ConfigError on invalid parameters.
  explicit VerticalStateMachine(VerticalParams params = {});

  /// Restarts in Forward, forgetting the ground estimate.
  /// @param nominal_height_m height above the ground to hold while only the ground is known [m];
  ///        default `params.nominal_height_m`.
  void reset(std::optional<double> nominal_height_m = std::nullopt);

  /// One cycle.
  /// @param status planner status of the latest cycle: Stuck (no primitive free) starts or
  ///        continues the vertical search, Running (a primitive is free) resumes Forward, Waiting
  ///        changes nothing.
  /// @param clearance latest bottom / top clearance [m]
  /// @param z_odom current z of the body origin in the odometry frame [m]
  /// When the bottom clearance drops out, the height is estimated from the last ground z seen in
  /// the odometry frame and targets are given in the Odometry frame. Without any ground reference
  /// the descent is skipped (it could not be bounded) and the climb is bounded by the ceiling only.
  VerticalCommand update(PlannerStatus status, const Clearance& clearance, double z_odom);

  [[nodiscard]] VerticalState state() const { return state_; }
  [[nodiscard]] const VerticalParams& params() const { return params_; }

 private:
  [[nodiscard]] ZReference groundReference(double height_m, ControlMode control, double velocity,
                                           const Clearance& clearance) const;

  VerticalParams params_;
  VerticalState state_{VerticalState::Forward};
  std::optional<double> nominal_m_;
  std::optional<double> ground_z_odom_;  ///< z of the ground in the odometry frame [m]
};

}  // namespace burrow
