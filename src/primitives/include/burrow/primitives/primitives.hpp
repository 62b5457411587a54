#pragma once
/// @file
/// Motion primitives (thesis §6.2.1 "Trajectory Generation", §7.3): quintic trajectories from the
/// current state to endpoints spaced on a circle (ground) or on a sphere with elevation rows
/// (aerial) at the planning horizon, limited to the sensor's field of view, plus the yaw
/// primitive used when every primitive is blocked (§6.3.1).

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "burrow/core/modes.hpp"
#include "burrow/core/types.hpp"
#include "burrow/primitives/quintic.hpp"

namespace burrow {

/// Speeds (total and vertical) may exceed their limit by this factor before a primitive is
/// infeasible: a quintic between two states at the nominal speed overshoots it slightly on a bend.
inline constexpr double kFeasibilitySpeedTolerance = 1.05;

/// A field of view within this of 2 pi [rad] is treated as the full circle (and one this far
/// above 2 pi is still accepted, to absorb rounding in configuration files).
inline constexpr double kFullCircleTolerance = 1e-9;

/// Dynamic limits of one mobility mode.
struct MotionLimits {
  double max_speed_mps{1.0};           ///< [m/s], > 0
  double max_acceleration_mps2{2.0};   ///< [m/s^2], > 0
  double max_yaw_rate_rad_s{1.5};      ///< [rad/s], > 0
  double max_vertical_speed_mps{0.5};  ///< [m/s] (aerial), > 0
  /// Ground mode only: the velocity must point along the heading (no lateral body velocity).
  bool non_holonomic{false};
  /// Below this speed the vehicle may turn on the spot; yaw rate is not checked [m/s], >= 0.
  double turn_in_place_speed_mps{0.1};

  /// @param prefix name of this struct in error messages, e.g. "primitives.ground.limits".
  /// @throws ConfigError naming the field and the bad value (NaN, or out of range).
  void validate(std::string_view prefix) const;
};

/// Parameters of PrimitiveGenerator for one mobility mode.
struct PrimitiveParams {
  double horizon_m{2.0};            ///< endpoint distance from the start [m], > 0
  double speed_mps{1.0};            ///< nominal speed; duration = horizon / speed [m/s], > 0
  std::uint32_t azimuth_count{51};  ///< endpoints per elevation row, >= 1
  /// Horizontal field of view centred on the heading [rad], in (0, 2 pi]
  /// (2 pi: VLP-16; 1.5010: RealSense 86 deg).
  double fov_rad{6.283185307179586};
  /// Elevation rows [rad], each |e| < pi/2, not empty; aerial default {0, +15 deg, -15 deg}.
  /// Ground mode uses the single row 0 whatever this holds.
  std::vector<double> elevations_rad{0.0};
  std::uint32_t samples{20};  ///< samples per primitive (t = T/samples ... T), >= 1
  bool yaw_primitive{true};   ///< add the recovery primitive outside the field of view
  /// How far outside the field-of-view edge the yaw primitive points [rad], >= 0
  /// (its azimuth is +min(fov/2 + margin, pi); pi for a full-circle field of view).
  double yaw_margin_rad{0.2617993877991494};  // 15 deg
  MotionLimits limits{};

  /// @param prefix name of this struct in error messages, e.g. "primitives.ground".
  /// @throws ConfigError naming the field and the bad value.
  void validate(std::string_view prefix) const;
};

enum class PrimitiveKind : std::uint8_t {
  Regular,  ///< a trajectory to an endpoint at the horizon
  Yaw,      ///< the zero-length hold used to turn when every regular primitive collides (§6.3.1)
};

/// One primitive with its metadata. Geometry is in the planning frame (odometry or gravity-aligned
/// body).
struct Primitive {
  Trajectory3 trajectory{};
  Vec3 endpoint{Vec3::Zero()};  ///< trajectory.position(duration) [m]
  /// Endpoint direction relative to the heading [rad], counter-clockwise positive. For the yaw
  /// primitive: the direction the planner should turn towards.
  double azimuth_rad{0.0};
  double elevation_rad{0.0};  ///< endpoint elevation [rad], up positive
  /// Unit vector from the start towards the endpoint (planning frame). For the yaw primitive: the
  /// horizontal direction of yaw_azimuth, the way the planner should turn.
  Vec3 direction{Vec3::UnitX()};
  PrimitiveKind kind{PrimitiveKind::Regular};
  bool feasible{true};  ///< within MotionLimits along the samples
};

/// All primitives of one planning cycle, with their samples in one flat buffer:
/// samples[i * samples_per_primitive + k] is sample k of primitive i (planning frame) [m].
struct PrimitiveSet {
  std::vector<Primitive> primitives;
  std::vector<Vec3f> samples;
  std::uint32_t samples_per_primitive{0};
};

/// Start of the primitives: the vehicle state in the planning frame.
struct PrimitiveStart {
  Vec3 position{Vec3::Zero()};      ///< [m]
  Vec3 velocity{Vec3::Zero()};      ///< [m/s]
  Vec3 acceleration{Vec3::Zero()};  ///< [m/s^2]
  double heading_rad{0.0};          ///< yaw in the planning frame [rad]
};

/// Builds primitive sets. Stateless apart from its parameters; thread safe for concurrent const
/// use.
class PrimitiveGenerator {
 public:
  /// @throws ConfigError on invalid parameters (PrimitiveParams::validate with prefix
  /// "primitives").
  explicit PrimitiveGenerator(PrimitiveParams params);

  /// Fills `out`, reusing its memory (no allocation once `out` has held a set of this size).
  ///
  /// Regular primitives: duration T = horizon / speed; endpoint = start + horizon *
  /// (cos e cos(h + a), cos e sin(h + a), sin e) for heading h, azimuths a spaced evenly over the
  /// field of view (full circle: spacing 2 pi / n, always containing a = 0, all in [-pi, pi);
  /// limited: both edges -fov/2 and +fov/2 included) and elevation rows e; final velocity
  /// speed_mps along the endpoint direction, final acceleration 0. Samples at t_k = (k+1) T /
  /// samples.
  ///
  /// Ground mode uses the single row e = 0, keeps the endpoints at the start height and zeroes the
  /// start's z velocity and acceleration; when non_holonomic it also projects the start velocity
  /// onto the heading (drops the lateral body velocity).
  ///
  /// Endpoints are ordered row by row (rows in elevations_rad order), azimuth ascending; the yaw
  /// primitive, if enabled, is last: a hold at the start position (constant trajectory, duration T,
  /// every sample at the start position, endpoint = start), with azimuth just outside the field of
  /// view. The start velocity is deliberately not carried into it: the controller brakes to a
  /// position hold while it turns.
  /// @param start vehicle state in the planning frame
  /// @param mode Ground or Aerial
  /// @param out result, overwritten
  void generate(const PrimitiveStart& start, MobilityMode mode, PrimitiveSet& out) const;

  /// Number of primitives generate() produces in `mode` (yaw primitive included).
  [[nodiscard]] std::size_t primitiveCount(MobilityMode mode) const;

  /// Azimuth of regular endpoint `index` (0 <= index < azimuth_count) relative to the heading
  /// [rad].
  [[nodiscard]] double azimuth(std::uint32_t index) const;

  /// Azimuth of the yaw primitive relative to the heading [rad].
  [[nodiscard]] double yawAzimuth() const;

  [[nodiscard]] const PrimitiveParams& params() const { return params_; }

 private:
  PrimitiveParams params_;
  double duration_s_{0.0};
  // Fixed per parameter set, computed once in the constructor (see generate() in the .cpp).
  std::vector<double> cos_azimuth_;
  std::vector<double> sin_azimuth_;
  Quintic unit_{};                     // 0 at rest -> (horizon, speed, 0) at T
  std::vector<double> unit_position_;  // unit_ at the sample times
  std::vector<double> unit_velocity_;  // unit_' at the feasibility check times
  std::vector<double> unit_acceleration_;
};

/// Time [s] of sample k (0-based) of `count` along a primitive of `duration` [s]: the
/// collision samples lie at t = duration / count, 2 duration / count, ..., duration.
inline double sampleTime(double duration, std::uint32_t k, std::uint32_t count) {
  return duration * static_cast<double>(k + 1) / static_cast<double>(count);
}

/// Checks a trajectory against limits at `samples` evenly spaced times including t = 0 and
/// t = duration (at least 2): speed <= kFeasibilitySpeedTolerance * max_speed,
/// |acceleration| <= max_acceleration, |vz| <= kFeasibilitySpeedTolerance * max_vertical_speed,
/// and for non-holonomic vehicles the yaw rate needed to keep the heading on the horizontal
/// velocity, |vx ay - vy ax| / (vx^2 + vy^2) <= max_yaw_rate wherever the horizontal speed exceeds
/// turn_in_place_speed. Thread safe.
/// @return true when feasible.
bool isFeasible(const Trajectory3& trajectory, const MotionLimits& limits, std::uint32_t samples);

}  // namespace burrow
