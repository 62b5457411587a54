#pragma once
/// @file
/// The rolling controller of thesis §3.5.1 ("Rolling Controller"): position P in the yawed frame
/// -> forward velocity with feed-forward and integrator -> acceleration mixer (pitch from
/// asin(m a_x / |F|), the yaw moment rotated by the pitch) -> pitch PID; yaw PD on the circle
/// difference of the heading. The rotor mixer turns (|F|, M) into rotor speeds. The thesis's
/// loose points and how they are read are in docs/vehicle.md ("Rolling controller").
///
/// Frames: world = odometry (z up); the yawed frame r has x along the heading, z up; body as in
/// rigid_body.hpp. The pitch theta is the forward tilt of the thrust axis in the yawed frame
/// (positive tilts the thrust forward, nose down), a rotation about body +y.

#include <string_view>

#include "burrow/control/rotor_allocation.hpp"
#include "burrow/core/position_target.hpp"
#include "burrow/vehicle/rigid_body.hpp"

namespace burrow::control {

/// Gains and limits. Moments are J times the gain terms, so the gains are angular accelerations
/// independent of the inertia (as AttitudeGains). The eight gains are the result of the
/// system-identification gain search (burrow::sysid, `burrow sysid --search`, docs/vehicle.md
/// "System identification") from the earlier hand-tuned values (sysid::handTunedRollingGains()).
struct RollingControllerParams {
  double position_gain_per_s{1.964};         ///< ^pos k_p: v_x = k_p e_x [1/s], > 0
  double yaw_p_gain_per_s2{62.206};          ///< ^psi k_p [1/s^2], > 0
  double yaw_d_gain_per_s{15.728};           ///< ^psi k_d [1/s], > 0
  double velocity_gain_per_s{3.4246};        ///< ^vel k_d: a_x = k e_v [1/s], > 0
  double velocity_i_gain_per_s2{1.6724};     ///< ^vel k_I: a_x += k_I chi_1 [1/s^2], >= 0
  double velocity_integral_limit_mps2{1.5};  ///< |k_I chi_1| bound [m/s^2], >= 0
  double pitch_p_gain_per_s2{127.77};        ///< ^theta k_p [1/s^2], > 0
  double pitch_d_gain_per_s{15.703};         ///< ^theta k_d [1/s], > 0
  double pitch_i_gain_per_s3{11.34};  ///< ^theta k_I [1/s^3], >= 0; k_I < k_p k_d (Routh-Hurwitz)
  double pitch_integral_limit_radps2{8.0};  ///< |k_I chi_2| bound [rad/s^2], >= 0
  double max_speed_mps{1.5};                ///< forward speed setpoint limit [m/s], > 0
  double max_pitch_rad{0.5};                ///< |theta_d| limit, in (0, pi/2) [rad]
  /// Collective while rolling as a fraction of the weight, in (0, 1): |F| = f m g; the wheels
  /// carry the rest, so the vehicle stays on the ground (|F| cos theta < m g).
  double thrust_fraction_of_weight{0.5};
  /// Position control: closer than this to the target (horizontally) the heading setpoint is the
  /// target's yaw instead of the direction to it [m], >= 0.
  double heading_deadband_m{0.1};
  /// The yaw setpoint stays within this of the measured yaw [rad], > 0.
  double max_yaw_lead_rad{0.5};

  /// @throws ConfigError naming the field and the value; a pitch loop with
  ///         k_I >= k_p k_d is rejected as unstable.
  void validate(std::string_view prefix = "RollingControllerParams") const;
};

/// Why a rolling command is what it is.
enum class RollingStatus {
  Ok,
  NonFiniteState,    ///< state not finite: the rotors idle (no thrust, no moment), it coasts
  NonFiniteTarget,   ///< a used target field not finite: stop (v_d = 0), heading held
  UnsupportedFrame,  ///< xy_frame Sensor / Body: stop, heading held
  BadTimeStep,       ///< dt not finite or <= 0: stop, heading held
};
std::string_view toString(RollingStatus status);

/// Output of one update.
struct RollingCommand {
  vehicle::RotorVector rotor_speed_radps{vehicle::RotorVector::Zero()};  ///< motor commands
  RollingStatus status{RollingStatus::Ok};
  double speed_setpoint_mps{0.0};   ///< ^r v_x^d + v_ff [m/s]
  double acceleration_mps2{0.0};    ///< ^r a_x, after the pitch limit [m/s^2]
  double yaw_setpoint_rad{0.0};     ///< ^w psi^d [rad]
  double pitch_setpoint_rad{0.0};   ///< ^b theta^d [rad]
  double pitch_rad{0.0};            ///< measured forward tilt [rad]
  double collective_thrust_n{0.0};  ///< |F| [N]
  Vec3 moment_nm{Vec3::Zero()};     ///< body (M_x, M_y, M_z) [N m]
  bool pitch_limited{false};        ///< theta_d was cut to max_pitch_rad
  Allocation allocation;            ///< rotor mixer result
};

/// The rolling cascade. Targets in the odometry frame (the frame of `state`):
/// - xy_control Position: position.x/y (heading towards it, target yaw inside the deadband);
/// - xy_control Velocity: velocity.x/y projected on the heading is the feed-forward speed, the
///   heading integrates yaw_rate;
/// - xy_frame Odometry or GravityAlignedBody (rotated by the measured yaw; a position is then
///   relative). z fields and mobility_mode are not read: the caller runs it while rolling.
/// Not thread safe (integrators); one instance per vehicle.
class RollingController {
 public:
  /// @throws ConfigError if `vehicle` or `params` is invalid.
  explicit RollingController(const vehicle::MultirotorParams& vehicle,
                             RollingControllerParams params = {});

  /// Clears the integrators and the yaw setpoint.
  void reset();

  /// One step of `dt_s` [s]. `feed_forward_speed_mps` is ^r v_x^ff (added in position control;
  /// in velocity control the target's velocity is the feed-forward).
  [[nodiscard]] RollingCommand update(const PositionTarget& target,
                                      const vehicle::RigidBodyState& state, double dt_s,
                                      double feed_forward_speed_mps = 0.0);

  /// The pitch loop alone, for the first test of the thesis's tuning procedure (§3.5.2: the
  /// vehicle held steady, pitch commanded forward and back): the pitch PID towards
  /// `pitch_setpoint_rad` [rad] (clamped to max_pitch_rad), the rolling collective, and the yaw
  /// PD holding the heading of the first call since reset(). The velocity loop does not run.
  /// A non-finite setpoint or bad `dt_s` commands level pitch (NonFiniteTarget / BadTimeStep);
  /// a non-finite state idles the rotors as update() does.
  [[nodiscard]] RollingCommand updatePitch(double pitch_setpoint_rad,
                                           const vehicle::RigidBodyState& state, double dt_s);

  [[nodiscard]] const RollingControllerParams& params() const { return params_; }
  /// k_I chi_1 [m/s^2] and k_I chi_2 [rad/s^2].
  [[nodiscard]] double velocityIntegral() const { return velocity_integral_; }
  [[nodiscard]] double pitchIntegral() const { return pitch_integral_; }

 private:
  RollingCommand idle(RollingStatus status) const;
  /// Pitch PID, the yaw moment `m_z` [N m] rotated into the body, the mixer and the pitch
  /// integrator (with `dt` [s]).
  RollingCommand pitchAndMix(const Mat3& r, double pitch, double pitch_rate, double pitch_sp,
                             double m_z, double dt);

  vehicle::MultirotorParams vehicle_;
  RollingControllerParams params_;
  RotorAllocator allocator_;
  double velocity_integral_{0.0};
  double pitch_integral_{0.0};
  double yaw_setpoint_{0.0};
  bool have_yaw_setpoint_{false};
};

}  // namespace burrow::control
