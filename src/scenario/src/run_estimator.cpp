#include "run_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"
#include "burrow/estimation/evaluation.hpp"

namespace burrow::scenario::detail {
namespace {

estimation::EkfParams filterParams(const EstimationSetup& setup,
                                   const sim::OdometryNoiseParams& vio) {
  // The filter knows its sensors' noise (positive: it needs positive measurement noise).
  estimation::EkfParams p = estimation::matchedToSensors(setup.filter, setup.imu, setup.encoders,
                                                         {.gyro_bias_rad_s = 1e-4,
                                                          .accel_bias_mps2 = 1e-3,
                                                          .encoder_speed_mps = 1e-3,
                                                          .encoder_yaw_rate_rad_s = 1e-3});
  // Never trust the VIO more than its noise.
  p.vio_position_std_m = std::max(p.vio_position_std_m, vio.position_noise_std_m);
  p.vio_yaw_std_rad = std::max(p.vio_yaw_std_rad, vio.yaw_noise_std_rad);
  p.vio_velocity_std_mps = std::max(p.vio_velocity_std_mps, vio.velocity_noise_std_mps);
  return p;
}

sim::ImuNoiseParams imuParams(const EstimationSetup& setup, std::uint64_t seed) {
  sim::ImuNoiseParams p = setup.imu;
  p.seed = deriveSeed(seed, "imu");
  return p;
}

sim::EncoderNoiseParams encoderParams(const EstimationSetup& setup, std::uint64_t seed) {
  sim::EncoderNoiseParams p = setup.encoders;
  p.seed = deriveSeed(seed, "encoders");
  return p;
}

const EstimationSetup& validated(const EstimationSetup& s) {
  s.validate();
  return s;
}

}  // namespace

TrajectoryDifferencer::TrajectoryDifferencer(double rate_hz, bool hermite)
    : period_s_(1.0 / rate_hz), hermite_(hermite) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw ConfigError("TrajectoryDifferencer: rate_hz must be > 0 and finite");
  }
}

TrajectoryDifferencer::Pose TrajectoryDifferencer::interpolate(const Pose& a, const Pose& b,
                                                               double t) const {
  const double h = b.stamp - a.stamp;
  const double s = std::clamp((t - a.stamp) / h, 0.0, 1.0);
  Pose p;
  p.stamp = t;
  if (hermite_) {
    const double s2 = s * s;
    const double s3 = s2 * s;
    p.position = (2 * s3 - 3 * s2 + 1) * a.position + (s3 - 2 * s2 + s) * h * a.velocity +
                 (-2 * s3 + 3 * s2) * b.position + (s3 - s2) * h * b.velocity;
  } else {
    p.position = a.position + s * (b.position - a.position);
  }
  p.q = a.q.slerp(s, b.q);
  return p;
}

sim::BodyMotion TrajectoryDifferencer::differenced(const Pose& p, bool rolling) {
  const double h = p.stamp - sample_->stamp;
  sim::BodyMotion m;
  m.stamp = p.stamp;
  m.position_w = p.position;
  m.q_w_b = p.q.normalized();
  m.rolling = rolling;
  if (h > 0.0) {
    m.velocity_w = (p.position - sample_->position) / h;
    m.acceleration_w = (m.velocity_w - sample_velocity_) / h;
    const Eigen::AngleAxisd d(sample_->q.conjugate() * m.q_w_b);
    m.angular_velocity_b = d.angle() * d.axis() / h;  // angle in [0, pi]: the short way
  } else {
    m.velocity_w = sample_velocity_;
  }
  sample_ = p;
  sample_->q = m.q_w_b;
  sample_velocity_ = m.velocity_w;
  last_ = m;
  return m;
}

RunEstimator::RunEstimator(const EstimationSetup& setup, const sim::OdometryNoiseParams& vio,
                           std::uint64_t run_seed, VehicleModelKind model)
    : ekf_(filterParams(validated(setup), vio)),
      imu_(imuParams(setup, run_seed)),
      encoders_(encoderParams(setup, run_seed)),
      use_encoders_(setup.use_encoders),
      output_time_constant_s_(setup.output_time_constant_s),
      differencer_(setup.imu.rate_hz, model == VehicleModelKind::Dynamic) {}

void RunEstimator::advance(const State& truth, bool rolling) {
  differencer_.add(truth, rolling, [&](const sim::BodyMotion& m) {
    if (const auto r = imu_.measure(m)) {
      const double before = ekf_.stamp();
      if (ekf_.propagate({r->stamp, r->angular_velocity_b, r->specific_force_b}) &&
          ekf_.initialised()) {
        const State e = ekf_.state();
        const double h = ekf_.stamp() - before;
        const double alpha =
            output_time_constant_s_ > 0.0 ? h / (output_time_constant_s_ + h) : 1.0;
        const Vec3 a0 = acceleration_.value_or(Vec3::Zero());  // every run starts at rest
        acceleration_ = Vec3(a0 + alpha * (e.acceleration - a0));
        yaw_rate_ += alpha * (e.yaw_rate - yaw_rate_);
      }
    }
  });
  if (use_encoders_ && rolling && differencer_.last() && ekf_.initialised()) {
    if (const auto e = encoders_.measure(*differencer_.last())) {
      estimation::EncoderSample s;
      s.stamp = e->stamp;
      s.forward_speed_mps = e->forward_speed_mps;
      s.yaw_rate_rad_s = e->yaw_rate_rad_s;
      ekf_.updateEncoders(s);
    }
  }
}

State RunEstimator::state() const {
  State s = ekf_.state();
  if (acceleration_) {
    s.acceleration = *acceleration_;
    s.yaw_rate = yaw_rate_;
  }
  return s;
}

estimation::UpdateResult RunEstimator::onVio(const State& vio_odom) {
  return ekf_.updateVio(estimation::VioSample::fromState(vio_odom, true));
}

void RunEstimator::recordError(const State& truth, const Transform3& T_world_odom) {
  if (!ekf_.initialised()) {
    return;
  }
  const State e = ekf_.state();
  const double dp = (T_world_odom * e.position - truth.position).norm();
  const double dv = (T_world_odom.linear() * e.velocity - truth.velocity).norm();
  const Vec3 heading = T_world_odom.linear() * Vec3(std::cos(e.yaw), std::sin(e.yaw), 0.0);
  const double dyaw = angleDifference(std::atan2(heading.y(), heading.x()), truth.yaw);
  position_sq_sum_ += dp * dp;
  velocity_sq_sum_ += dv * dv;
  yaw_sq_sum_ += dyaw * dyaw;
  position_max_ = std::max(position_max_, dp);
  velocity_max_ = std::max(velocity_max_, dv);
  ++error_samples_;
}

void RunEstimator::countLost(double dt_s) {
  if (ekf_.localisationLost()) {
    lost_s_ += dt_s;
  }
}

EstimationResult RunEstimator::summary() const {
  EstimationResult r;
  const double n = std::max<double>(1.0, static_cast<double>(error_samples_));
  r.position_error_rms_m = std::sqrt(position_sq_sum_ / n);
  r.position_error_max_m = position_max_;
  r.velocity_error_rms_mps = std::sqrt(velocity_sq_sum_ / n);
  r.velocity_error_max_mps = velocity_max_;
  r.yaw_error_rms_rad = std::sqrt(yaw_sq_sum_ / n);
  r.samples = error_samples_;
  const auto& st = ekf_.stats();
  r.vio_accepted = st.vio_accepted;
  r.vio_gated = st.vio_gated;
  r.encoder_accepted = st.encoder_accepted;
  r.encoder_gated = st.encoder_gated;
  r.resets = ekf_.resetCount();
  r.localisation_lost_s = lost_s_;
  return r;
}

}  // namespace burrow::scenario::detail
