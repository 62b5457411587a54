#pragma once
/// @file
/// The thesis's comparison "State estimation with encoders compared to VIO" (§7.2.4), simulated:
/// a rolling trajectory, its IMU, wheel encoders and noisy, drifting, jumping VIO (the odometry
/// simulator), and two filters fed the same samples, one with and one without the encoders.
/// Errors are against the truth in the world frame (the VIO frame starts at the world frame; its
/// drift counts as error for every track). Used by `burrow estimate` and the tests.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "burrow/estimation/ekf.hpp"
#include "burrow/vehicle/encoder_simulator.hpp"
#include "burrow/vehicle/imu_simulator.hpp"
#include "burrow/vehicle/odometry.hpp"
#include "burrow/vehicle/rolling_trajectory.hpp"

namespace burrow::estimation {

/// Lower bounds for the spreads matchedToSensors() copies from the sensors (the filter needs
/// positive noise even for a noiseless simulated sensor).
struct SensorNoiseFloors {
  double gyro_bias_rad_s{1e-6};         ///< initial gyro bias std [rad/s]
  double accel_bias_mps2{1e-6};         ///< initial accelerometer bias std [m/s^2]
  double encoder_speed_mps{1e-4};       ///< encoder speed std [m/s]
  double encoder_yaw_rate_rad_s{1e-4};  ///< encoder yaw-rate std [rad/s]
};

/// `filter` told the noise of the sensors that feed it: the IMU's noise densities, bias random
/// walks, gravity and initial bias spreads and the encoders' noise, each spread at least its floor.
[[nodiscard]] EkfParams matchedToSensors(EkfParams filter, const sim::ImuNoiseParams& imu,
                                         const sim::EncoderNoiseParams& encoders,
                                         const SensorNoiseFloors& floors = {});

/// One run's sensors, trajectory and filter. The seeds of imu, vio and encoders are derived from
/// `seed` (their own seed fields are ignored).
struct EvaluationConfig {
  sim::RollingTrajectoryParams trajectory;
  sim::ImuNoiseParams imu;
  sim::OdometryNoiseParams vio;
  sim::EncoderNoiseParams encoders;
  /// The filter; its IMU and encoder noise are taken from `imu` and `encoders` (a matched model).
  EkfParams ekf;
  bool vio_velocity{true};  ///< the VIO publishes a velocity that the filters fuse
  /// The VIO poses reach the filters (and the raw VIO track) this long after their stamp [s],
  /// >= 0; the filters apply them at their stamp (ekf.max_measurement_delay_s).
  double vio_latency_s{0.0};
  double output_rate_hz{20.0};  ///< rate of the error samples [Hz], > 0
  std::uint64_t seed{1};

  /// @throws ConfigError naming the field (e.g. "EvaluationConfig.vio.rate_hz") and value.
  void validate() const;
};

/// The run of the figure: 34.6 s of straights and turns at 0.8 m/s, VIO at 40 Hz with 5 cm and
/// 0.15 m/s noise, a slow drift, two dropouts (2.5 s, 2 s) and a 0.8 m jump that comes back
/// (re-localisation) after 1.5 s.
[[nodiscard]] EvaluationConfig figureConfig();

/// Error of one track at one output instant. NaN where the track has no value (VIO in a dropout).
struct TrackSample {
  double position_error_m{0.0};    ///< |p_est - p_true| [m]
  double velocity_error_mps{0.0};  ///< |v_est - v_true| [m/s]
  bool localisation_lost{false};
};

/// RMS and maximum of the finite values.
struct ErrorSummary {
  double rms{0.0};
  double max{0.0};
  std::size_t count{0};
};

struct Track {
  std::string name;
  std::vector<TrackSample> samples;  ///< one per EvaluationResult::times
  ErrorSummary position;             ///< [m]
  ErrorSummary velocity;             ///< [m/s]
  EkfStats stats;                    ///< the filter's counters (zero for the raw VIO)
  std::uint64_t resets{0};           ///< localisation resets of the filter
};

struct EvaluationResult {
  std::vector<double> times;  ///< [s]
  Track vio;                  ///< the raw VIO (odometry simulator output)
  Track without_encoders;     ///< EKF: IMU + VIO
  Track with_encoders;        ///< EKF: IMU + VIO + encoders
};

/// Runs the comparison (IMU at imu.rate_hz drives the loop). Deterministic for a config.
/// @throws ConfigError if `config` is invalid.
[[nodiscard]] EvaluationResult evaluateEncoders(const EvaluationConfig& config);

/// RMS and max of the finite values of `values`.
[[nodiscard]] ErrorSummary summarise(const std::vector<double>& values);

}  // namespace burrow::estimation
