#include "burrow/estimation/evaluation.hpp"

#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <utility>

#include "burrow/core/validation.hpp"

namespace burrow::estimation {
namespace {

std::uint64_t derive(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ULL + stream;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

TrackSample sampleOf(const Vec3& p, const Vec3& v, bool lost, const sim::BodyMotion& truth) {
  return {(p - truth.position_w).norm(), (v - truth.velocity_w).norm(), lost};
}

void finish(Track& t) {
  std::vector<double> p;
  std::vector<double> v;
  p.reserve(t.samples.size());
  v.reserve(t.samples.size());
  for (const auto& s : t.samples) {
    p.push_back(s.position_error_m);
    v.push_back(s.velocity_error_mps);
  }
  t.position = summarise(p);
  t.velocity = summarise(v);
}

}  // namespace

EkfParams matchedToSensors(EkfParams filter, const sim::ImuNoiseParams& imu,
                           const sim::EncoderNoiseParams& encoders,
                           const SensorNoiseFloors& floors) {
  filter.gyro_noise_density_rad_s_sqrt_hz = imu.gyro_noise_density_rad_s_sqrt_hz;
  filter.accel_noise_density_mps2_sqrt_hz = imu.accel_noise_density_mps2_sqrt_hz;
  filter.gyro_bias_random_walk_rad_s2_sqrt_hz = imu.gyro_bias_random_walk_rad_s2_sqrt_hz;
  filter.accel_bias_random_walk_mps3_sqrt_hz = imu.accel_bias_random_walk_mps3_sqrt_hz;
  filter.gravity_mps2 = imu.gravity_mps2;
  filter.initial_gyro_bias_std_rad_s =
      std::max(imu.gyro_bias_initial_std_rad_s, floors.gyro_bias_rad_s);
  filter.initial_accel_bias_std_mps2 =
      std::max(imu.accel_bias_initial_std_mps2, floors.accel_bias_mps2);
  filter.encoder_speed_std_mps = std::max(encoders.speed_noise_std_mps, floors.encoder_speed_mps);
  filter.encoder_yaw_rate_std_rad_s =
      std::max(encoders.yaw_rate_noise_std_rad_s, floors.encoder_yaw_rate_rad_s);
  return filter;
}

void EvaluationConfig::validate() const {
  trajectory.validate("EvaluationConfig.trajectory");
  imu.validate("EvaluationConfig.imu");
  vio.validate("EvaluationConfig.vio");
  encoders.validate("EvaluationConfig.encoders");
  ekf.validate("EvaluationConfig.ekf");
  validation::requirePositive("EvaluationConfig", "output_rate_hz", output_rate_hz);
  validation::requireNonNegative("EvaluationConfig", "vio_latency_s", vio_latency_s);
}

EvaluationConfig figureConfig() {
  EvaluationConfig c;
  c.vio.rate_hz = 40.0;
  c.vio.position_noise_std_m = 0.05;
  c.vio.yaw_noise_std_rad = 0.02;
  c.vio.velocity_noise_std_mps = 0.15;
  c.vio.drift_mps = 0.005;
  c.vio.yaw_drift_rad_s = 0.0005;
  c.vio.dropouts = {{9.0, 11.5}, {25.0, 27.0}};
  c.vio.jumps = {{17.0, Vec3(0.8, 0.0, 0.0), 0.0}, {18.5, Vec3(-0.8, 0.0, 0.0), 0.0}};
  c.ekf.vio_position_std_m = 0.05;
  c.ekf.vio_yaw_std_rad = 0.02;
  c.ekf.vio_roll_pitch_std_rad = 0.01;
  c.ekf.vio_velocity_std_mps = 0.15;
  return c;
}

ErrorSummary summarise(const std::vector<double>& values) {
  ErrorSummary s;
  double sum2 = 0.0;
  for (const double x : values) {
    if (std::isfinite(x)) {
      sum2 += x * x;
      s.max = std::max(s.max, x);
      ++s.count;
    }
  }
  s.rms = s.count > 0 ? std::sqrt(sum2 / static_cast<double>(s.count)) : 0.0;
  return s;
}

EvaluationResult evaluateEncoders(const EvaluationConfig& config) {
  config.validate();
  const sim::RollingTrajectory trajectory(config.trajectory);
  sim::ImuNoiseParams imu_params = config.imu;
  imu_params.seed = derive(config.seed, 1);
  sim::OdometryNoiseParams vio_params = config.vio;
  vio_params.seed = derive(config.seed, 2);
  sim::EncoderNoiseParams encoder_params = config.encoders;
  encoder_params.seed = derive(config.seed, 3);
  sim::ImuSimulator imu(imu_params);
  sim::OdometrySimulator vio(vio_params);
  sim::EncoderSimulator encoders(encoder_params);
  const EkfParams filter_params = matchedToSensors(config.ekf, config.imu, config.encoders);
  ErrorStateEkf without(filter_params);
  ErrorStateEkf with(filter_params);

  EvaluationResult result;
  result.vio.name = "VIO";
  result.without_encoders.name = "EKF: IMU + VIO";
  result.with_encoders.name = "EKF: IMU + VIO + encoders";
  const double dt = 1.0 / config.imu.rate_hz;
  const double output_period = 1.0 / config.output_rate_hz;
  const auto steps = static_cast<std::size_t>(std::floor(trajectory.duration() / dt));
  double next_output = 0.0;
  std::optional<State> last_vio;
  std::deque<std::pair<double, State>> in_flight;  // VIO poses by arrival time
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const sim::BodyMotion truth = trajectory.at(t);
    if (const auto m = imu.measure(truth)) {
      const ImuSample s{m->stamp, m->angular_velocity_b, m->specific_force_b};
      without.propagate(s);
      with.propagate(s);
    }
    if (const auto pose = vio.measure(truth.toState())) {
      in_flight.emplace_back(t + config.vio_latency_s, *pose);
    } else if (vio.localisationLost(t)) {
      last_vio.reset();
    }
    while (!in_flight.empty() && in_flight.front().first <= t + 1e-9) {
      const State& pose = in_flight.front().second;
      const VioSample s = VioSample::fromState(pose, config.vio_velocity);
      without.updateVio(s);
      with.updateVio(s);
      last_vio = pose;
      in_flight.pop_front();
    }
    if (const auto e = encoders.measure(truth)) {
      with.updateEncoders({e->stamp, e->forward_speed_mps, e->yaw_rate_rad_s});
    }
    if (t + 1e-9 >= next_output) {
      next_output += output_period;
      result.times.push_back(t);
      if (last_vio) {
        result.vio.samples.push_back(
            sampleOf(last_vio->position, last_vio->velocity, false, truth));
      } else {
        result.vio.samples.push_back({kNaN, kNaN, true});
      }
      result.without_encoders.samples.push_back(sampleOf(without.nominal().position_o,
                                                         without.nominal().velocity_o,
                                                         without.localisationLost(), truth));
      result.with_encoders.samples.push_back(sampleOf(
          with.nominal().position_o, with.nominal().velocity_o, with.localisationLost(), truth));
    }
  }
  result.without_encoders.stats = without.stats();
  result.without_encoders.resets = without.resetCount();
  result.with_encoders.stats = with.stats();
  result.with_encoders.resets = with.resetCount();
  finish(result.vio);
  finish(result.without_encoders);
  finish(result.with_encoders);
  return result;
}

}  // namespace burrow::estimation
