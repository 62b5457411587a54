#pragma once
/// @file
/// Coordinate frames of the thesis (§6.2.1, appendix "Simulator State Calculation Algorithms").
///
/// - Sensor: the LIDAR / camera frame, x forward, y left, z up (VLP-16 convention).
/// - Body: the IMU frame at the vehicle origin, x forward, y left, z up; rolls and pitches with the vehicle.
/// - GravityAlignedBody: origin and yaw of the body frame, z along -gravity (roll = pitch = 0).
/// - Odometry: the fixed frame of the state estimator, z up. It may drift and jump.

#include <optional>
#include <string_view>

namespace burrow {

/// Frame of a 3D quantity.
enum class Frame { Sensor, Body, GravityAlignedBody, Odometry };

/// Reference of a vertical (z) quantity.
/// - Odometry: absolute z in the odometry frame [m].
/// - Body: relative to the current body height (a displacement) [m].
/// - Ground: height above the ground under the vehicle (bottom clearance) [m].
/// - Ceiling: distance below the ceiling above the vehicle (top clearance) [m].
enum class ZFrame { Odometry, Body, Ground, Ceiling };

std::string_view toString(Frame frame);
std::string_view toString(ZFrame frame);
std::optional<Frame> parseFrame(std::string_view text);
std::optional<ZFrame> parseZFrame(std::string_view text);

}  // namespace burrow
