#pragma once
/// @file
/// Mobility mode, control mode and planner status (thesis §6.2.6).

#include <optional>
#include <string_view>

namespace burrow {

/// How the vehicle moves: rolling on its passive wheels or flying.
enum class MobilityMode { Ground, Aerial };

/// Whether a setpoint is a position to reach or a velocity to hold.
enum class ControlMode { Position, Velocity };

/// Local planner status (thesis §6.2.6 "Local Planner Status").
/// - Waiting: no usable input yet (no state at the cloud's time, noisy cloud, no goal).
/// - Running: a primitive was selected and a setpoint published.
/// - Stuck: every primitive collides; the setpoint is the yaw / recovery primitive.
enum class PlannerStatus { Waiting, Running, Stuck };

std::string_view toString(MobilityMode mode);
std::string_view toString(ControlMode mode);
std::string_view toString(PlannerStatus status);
std::optional<MobilityMode> parseMobilityMode(std::string_view text);
std::optional<ControlMode> parseControlMode(std::string_view text);

}  // namespace burrow
