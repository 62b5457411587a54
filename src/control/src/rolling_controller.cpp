#include "burrow/control/rolling_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "burrow/core/angles.hpp"
#include "burrow/core/validation.hpp"

namespace burrow::control {
namespace {

using validation::fail;
using validation::formatValue;
using validation::requireNonNegative;
using validation::requirePositive;

const vehicle::MultirotorParams& validated(const vehicle::MultirotorParams& p) {
  p.validate();
  return p;
}

const RollingControllerParams& validated(const RollingControllerParams& p) {
  p.validate();
  return p;
}

bool finiteState(const vehicle::RigidBodyState& state) {
  return state.position_m.allFinite() && state.velocity_mps.allFinite() &&
         state.attitude.coeffs().allFinite() && state.attitude.norm() > 1e-9 &&
         state.angular_velocity_radps.allFinite();
}

struct HeadingAndPitch {
  double yaw;    // [rad]
  Vec3 heading;  // horizontal unit vector along the yaw
  double pitch;  // of the thrust axis towards the heading [rad]
};

HeadingAndPitch headingAndPitch(const Mat3& r) {
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const Vec3 heading(std::cos(yaw), std::sin(yaw), 0.0);
  const Vec3 b3 = r.col(2);
  return {yaw, heading, std::atan2(b3.dot(heading), b3.z())};
}

}  // namespace

void RollingControllerParams::validate(std::string_view prefix) const {
  requirePositive(prefix, "position_gain_per_s", position_gain_per_s);
  requirePositive(prefix, "yaw_p_gain_per_s2", yaw_p_gain_per_s2);
  requirePositive(prefix, "yaw_d_gain_per_s", yaw_d_gain_per_s);
  requirePositive(prefix, "velocity_gain_per_s", velocity_gain_per_s);
  requireNonNegative(prefix, "velocity_i_gain_per_s2", velocity_i_gain_per_s2);
  requireNonNegative(prefix, "velocity_integral_limit_mps2", velocity_integral_limit_mps2);
  requirePositive(prefix, "pitch_p_gain_per_s2", pitch_p_gain_per_s2);
  requirePositive(prefix, "pitch_d_gain_per_s", pitch_d_gain_per_s);
  requireNonNegative(prefix, "pitch_i_gain_per_s3", pitch_i_gain_per_s3);
  // theta''' + k_d theta'' + k_p theta' + k_I theta = 0 is stable iff k_d k_p > k_I.
  if (!(pitch_i_gain_per_s3 < pitch_p_gain_per_s2 * pitch_d_gain_per_s)) {
    fail(prefix, "pitch_i_gain_per_s3",
         "< pitch_p_gain_per_s2 * pitch_d_gain_per_s (" +
             formatValue(pitch_p_gain_per_s2 * pitch_d_gain_per_s) +
             "; otherwise the pitch loop is unstable)",
         formatValue(pitch_i_gain_per_s3));
  }
  requireNonNegative(prefix, "pitch_integral_limit_radps2", pitch_integral_limit_radps2);
  requirePositive(prefix, "max_speed_mps", max_speed_mps);
  if (!(max_pitch_rad > 0.0 && max_pitch_rad < std::numbers::pi / 2.0)) {
    fail(prefix, "max_pitch_rad", "in (0, pi/2)", formatValue(max_pitch_rad));
  }
  if (!(thrust_fraction_of_weight > 0.0 && thrust_fraction_of_weight < 1.0)) {
    fail(prefix, "thrust_fraction_of_weight", "in (0, 1)", formatValue(thrust_fraction_of_weight));
  }
  requireNonNegative(prefix, "heading_deadband_m", heading_deadband_m);
  requirePositive(prefix, "max_yaw_lead_rad", max_yaw_lead_rad);
}

std::string_view toString(RollingStatus status) {
  switch (status) {
    case RollingStatus::Ok:
      return "ok";
    case RollingStatus::NonFiniteState:
      return "non-finite state: rotors idle, coasting";
    case RollingStatus::NonFiniteTarget:
      return "non-finite target: stopping, heading held";
    case RollingStatus::UnsupportedFrame:
      return "unsupported target frame: stopping, heading held";
    case RollingStatus::BadTimeStep:
      return "time step not finite or not positive: stopping, heading held";
  }
  return "unknown";
}

RollingController::RollingController(const vehicle::MultirotorParams& vehicle,
                                     RollingControllerParams params)
    : vehicle_(validated(vehicle)), params_(validated(params)), allocator_(vehicle_) {}

void RollingController::reset() {
  velocity_integral_ = 0.0;
  pitch_integral_ = 0.0;
  have_yaw_setpoint_ = false;
}

RollingCommand RollingController::idle(RollingStatus status) const {
  RollingCommand c;
  c.status = status;
  c.allocation = allocator_.allocate(vehicle::Wrench::Zero());
  c.rotor_speed_radps = c.allocation.speed_radps;
  return c;
}

RollingCommand RollingController::update(const PositionTarget& target,
                                         const vehicle::RigidBodyState& state, double dt_s,
                                         double feed_forward_speed_mps) {
  if (!finiteState(state)) {
    reset();
    return idle(RollingStatus::NonFiniteState);
  }
  const Mat3 r = state.attitude.normalized().toRotationMatrix();
  const auto [yaw, heading, pitch] = headingAndPitch(r);
  const double pitch_rate = state.angular_velocity_radps.y();
  const double yaw_rate = (r * state.angular_velocity_radps).z();
  const double forward_speed = state.velocity_mps.dot(heading);

  RollingStatus status = RollingStatus::Ok;
  const bool body = target.xy_frame == Frame::GravityAlignedBody;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    status = RollingStatus::BadTimeStep;
  } else if (target.xy_frame != Frame::Odometry && !body) {
    status = RollingStatus::UnsupportedFrame;
  }

  // Position / velocity -> forward speed setpoint and heading setpoint.
  double speed_sp = 0.0;
  double yaw_sp = have_yaw_setpoint_ ? yaw_setpoint_ : yaw;
  double yaw_rate_ff = 0.0;
  if (status == RollingStatus::Ok) {
    const Eigen::Matrix2d rot = Eigen::Rotation2Dd(yaw).toRotationMatrix();
    if (target.xy_control == ControlMode::Position) {
      const Vec2 p_d = target.position.head<2>();
      const bool yaw_ok = std::isfinite(target.yaw);
      if (!p_d.allFinite() || !std::isfinite(feed_forward_speed_mps)) {
        status = RollingStatus::NonFiniteTarget;
      } else {
        // ^w e_g = p_d - p, ^r e_g = R(psi)^T ^w e_g, ^r v_x = k_p ^r e_x.
        const Vec2 e_w = body ? Vec2(rot * p_d) : Vec2(p_d - state.position_m.head<2>());
        const Vec2 e_r = rot.transpose() * e_w;
        speed_sp = params_.position_gain_per_s * e_r.x() + feed_forward_speed_mps;
        const double target_yaw = body ? yaw + target.yaw : target.yaw;
        if (e_w.norm() > params_.heading_deadband_m) {
          yaw_sp = std::atan2(e_w.y(), e_w.x());
        } else if (yaw_ok) {
          yaw_sp = target_yaw;
        } else {
          yaw_sp = yaw;
        }
      }
    } else {
      const Vec2 v_d = target.velocity.head<2>();
      if (!v_d.allFinite() || !std::isfinite(target.yaw_rate)) {
        status = RollingStatus::NonFiniteTarget;
      } else {
        speed_sp = body ? v_d.x() : v_d.dot(heading.head<2>());
        yaw_rate_ff = target.yaw_rate;
        yaw_sp = (have_yaw_setpoint_ ? yaw_setpoint_ : yaw) + target.yaw_rate * dt_s;
      }
    }
  }
  if (status != RollingStatus::Ok) {
    speed_sp = 0.0;
    yaw_rate_ff = 0.0;
    yaw_sp = have_yaw_setpoint_ ? yaw_setpoint_ : yaw;
    velocity_integral_ = 0.0;
  }
  speed_sp = std::clamp(speed_sp, -params_.max_speed_mps, params_.max_speed_mps);
  // Keep the heading setpoint within the lead of the measured yaw (turns stay gentle).
  const double lead =
      std::clamp(angleDifference(yaw_sp, yaw), -params_.max_yaw_lead_rad, params_.max_yaw_lead_rad);
  yaw_sp = wrapAngle(yaw + lead);
  yaw_setpoint_ = yaw_sp;
  have_yaw_setpoint_ = true;
  const double dt = status == RollingStatus::BadTimeStep ? 0.0 : dt_s;

  // Yaw PD on the circle difference: ^r M_z = J_z (k_p e_psi + k_d de_psi/dt).
  const double e_yaw = angleDifference(yaw_sp, yaw);
  const double m_z =
      vehicle_.inertia_kgm2.z() *
      (params_.yaw_p_gain_per_s2 * e_yaw + params_.yaw_d_gain_per_s * (yaw_rate_ff - yaw_rate));

  // Velocity loop: ^r a_x = k e_v + k_I chi_1.
  const double e_v = speed_sp - forward_speed;
  const double a_raw = params_.velocity_gain_per_s * e_v + velocity_integral_;
  // Acceleration mixer: theta_d = asin(m a_x / |F|), limited.
  const double thrust =
      params_.thrust_fraction_of_weight * vehicle_.mass_kg * vehicle_.gravity_mps2;
  const double sin_max = std::sin(params_.max_pitch_rad);
  const double ratio = vehicle_.mass_kg * a_raw / thrust;
  const bool pitch_limited = std::abs(ratio) > sin_max;
  const double pitch_sp = std::asin(std::clamp(ratio, -sin_max, sin_max));
  // Conditional integration: not while the pitch limit holds the error back.
  if (!(pitch_limited && e_v * a_raw > 0.0)) {
    velocity_integral_ =
        std::clamp(velocity_integral_ + params_.velocity_i_gain_per_s2 * e_v * dt,
                   -params_.velocity_integral_limit_mps2, params_.velocity_integral_limit_mps2);
  }

  RollingCommand c = pitchAndMix(r, pitch, pitch_rate, pitch_sp, m_z, dt);
  c.status = status;
  c.speed_setpoint_mps = speed_sp;
  c.acceleration_mps2 = thrust * std::sin(pitch_sp) / vehicle_.mass_kg;
  c.yaw_setpoint_rad = yaw_sp;
  c.pitch_limited = pitch_limited;
  return c;
}

RollingCommand RollingController::pitchAndMix(const Mat3& r, double pitch, double pitch_rate,
                                              double pitch_sp, double m_z, double dt) {
  const double thrust =
      params_.thrust_fraction_of_weight * vehicle_.mass_kg * vehicle_.gravity_mps2;
  // Pitch PID: ^b M_y = J_y (k_p e + k_d (-theta') + k_I chi_2).
  const double e_pitch = angleDifference(pitch_sp, pitch);
  const double m_y =
      vehicle_.inertia_kgm2.y() * (params_.pitch_p_gain_per_s2 * e_pitch -
                                   params_.pitch_d_gain_per_s * pitch_rate + pitch_integral_);
  // ^b M_x, ^b M_z = R(theta)^T ^r M_z: the yaw moment about the vertical, in the body frame.
  const Vec3 m_body_yaw = r.transpose() * Vec3(0.0, 0.0, m_z);

  RollingCommand c;
  c.pitch_setpoint_rad = pitch_sp;
  c.pitch_rad = pitch;
  c.collective_thrust_n = thrust;
  c.moment_nm = Vec3(m_body_yaw.x(), m_y + m_body_yaw.y(), m_body_yaw.z());
  c.allocation = allocator_.allocate(
      vehicle::Wrench(thrust, c.moment_nm.x(), c.moment_nm.y(), c.moment_nm.z()));
  c.rotor_speed_radps = c.allocation.speed_radps;
  if (c.allocation.roll_pitch_scale >= 1.0) {
    pitch_integral_ =
        std::clamp(pitch_integral_ + params_.pitch_i_gain_per_s3 * e_pitch * dt,
                   -params_.pitch_integral_limit_radps2, params_.pitch_integral_limit_radps2);
  }
  return c;
}

RollingCommand RollingController::updatePitch(double pitch_setpoint_rad,
                                              const vehicle::RigidBodyState& state, double dt_s) {
  if (!finiteState(state)) {
    reset();
    return idle(RollingStatus::NonFiniteState);
  }
  const Mat3 r = state.attitude.normalized().toRotationMatrix();
  const auto [yaw, heading, pitch] = headingAndPitch(r);
  const double yaw_rate = (r * state.angular_velocity_radps).z();
  RollingStatus status = RollingStatus::Ok;
  double pitch_sp = pitch_setpoint_rad;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    status = RollingStatus::BadTimeStep;
  } else if (!std::isfinite(pitch_setpoint_rad)) {
    status = RollingStatus::NonFiniteTarget;
  }
  if (status != RollingStatus::Ok) {
    pitch_sp = 0.0;
  }
  const bool pitch_limited = std::abs(pitch_sp) > params_.max_pitch_rad;
  pitch_sp = std::clamp(pitch_sp, -params_.max_pitch_rad, params_.max_pitch_rad);
  if (!have_yaw_setpoint_) {
    yaw_setpoint_ = yaw;
    have_yaw_setpoint_ = true;
  }
  const double m_z =
      vehicle_.inertia_kgm2.z() * (params_.yaw_p_gain_per_s2 * angleDifference(yaw_setpoint_, yaw) -
                                   params_.yaw_d_gain_per_s * yaw_rate);
  RollingCommand c = pitchAndMix(r, pitch, state.angular_velocity_radps.y(), pitch_sp, m_z,
                                 status == RollingStatus::BadTimeStep ? 0.0 : dt_s);
  c.status = status;
  c.yaw_setpoint_rad = yaw_setpoint_;
  c.pitch_limited = pitch_limited;
  return c;
}

}  // namespace burrow::control
