#pragma once
/// @file
/// Simulated state estimation: the odometry the local planner sees instead of the simulator's
/// truth. Models the failure modes of the thesis's visual-inertial odometry (§7.2.4 "Unstable State
/// Estimation": "jumps and noise"; §3 on ORBSLAM losing track): white noise, a random-walk drift of
/// the odometry frame, dropouts (no pose at all) and jumps. The IMU and the wheel encoders keep
/// working through all of these, so attitude, body velocity and yaw rate stay available
/// (measureInertial()).
///
/// The odometry frame is offset from the world by a yaw-only rigid transform T_odom_world that the
/// drift and the jumps change; the offsets persist (odometry never snaps back to the truth).

#include <cstdint>
#include <optional>
#include <random>
#include <string_view>
#include <vector>

#include "burrow/core/state.hpp"
#include "burrow/core/types.hpp"

namespace burrow::sim {

/// Noise and failure model of OdometrySimulator. Times are simulation time [s].
struct OdometryNoiseParams {
  double rate_hz{50.0};                ///< output rate [Hz], > 0
  double position_noise_std_m{0.0};    ///< white noise per axis [m], >= 0
  double yaw_noise_std_rad{0.0};       ///< white noise on yaw [rad], >= 0
  double velocity_noise_std_mps{0.0};  ///< white noise per velocity axis [m/s], >= 0
  /// Random-walk drift of the odometry origin, per axis (x, y, z): after t seconds the offset has
  /// standard deviation drift_mps * sqrt(t / 1 s) [m] (spectral density drift_mps^2 [m^2/s]), >= 0.
  double drift_mps{0.0};
  /// Random-walk drift of the odometry yaw: std yaw_drift_rad_s * sqrt(t / 1 s) [rad], >= 0.
  /// The frame turns about the vehicle's current position, so the drift never teleports the pose.
  double yaw_drift_rad_s{0.0};

  /// [start_s, end_s): no pose is published.
  struct Interval {
    double start_s{0.0};
    double end_s{0.0};
  };
  std::vector<Interval> dropouts;

  /// At time_s the odometry pose jumps by offset_m (odometry frame) [m] and its yaw by yaw_rad
  /// [rad] (rotating about the vehicle's position); the offset persists.
  struct Jump {
    double time_s{0.0};
    Vec3 offset_m{Vec3::Zero()};
    double yaw_rad{0.0};
  };
  std::vector<Jump> jumps;

  std::uint64_t seed{1};  ///< seed of every random stream

  /// @throws ConfigError naming the field (e.g. "OdometryNoiseParams.dropouts[1].end_s") and value.
  void validate(std::string_view prefix = "OdometryNoiseParams") const;
};

/// What the IMU and the wheel encoders give even when the pose estimate is lost.
struct InertialMeasurement {
  double stamp{0.0};                 ///< [s]
  double roll{0.0};                  ///< [rad], from the IMU
  double pitch{0.0};                 ///< [rad], from the IMU
  double yaw_rate{0.0};              ///< [rad/s], gyro
  Vec3 velocity_body{Vec3::Zero()};  ///< gravity-aligned body frame [m/s] (encoders / fused IMU)
  Vec3 acceleration_body{Vec3::Zero()};  ///< gravity-aligned body frame [m/s^2]
};

/// Turns true states into odometry measurements. Deterministic for a given seed and sequence of
/// calls; not thread safe.
class OdometrySimulator {
 public:
  /// @throws ConfigError if `params` is invalid.
  explicit OdometrySimulator(OdometryNoiseParams params);

  /// Odometry measurement of `truth` (world frame), stamped truth.stamp.
  ///
  /// Every call first advances the drift to truth.stamp and applies the jumps whose time has
  /// come. It then returns nullopt when no measurement is published at this time:
  /// - during a dropout (a jump alone still publishes, from the jumped frame),
  /// - before the next sample instant (1 / rate_hz after the previous published measurement; call
  ///   it at least at rate_hz to get every sample),
  /// - when `truth` is not finite.
  /// Otherwise: position = R(psi_o) p + t_o + noise, yaw = yaw + psi_o + noise, velocity and
  /// acceleration rotated by psi_o (velocity with noise); roll, pitch and yaw rate are the truth's.
  /// Stamps that go backwards do not drift or jump, and publish at once (a new timeline).
  [[nodiscard]] std::optional<State> measure(const State& truth);

  /// Back to the state after construction: no offset, no jump applied, reset count 0, random
  /// streams re-seeded. For restarting a scenario whose clock starts again.
  void reset();

  /// IMU attitude, gyro yaw rate and body velocity of `truth`, always available (dropouts and
  /// jumps do not affect them). The body velocity gets velocity_noise_std_mps white noise.
  [[nodiscard]] InertialMeasurement measureInertial(const State& truth);

  /// True during a dropout, and for one sample period (1 / rate_hz) from each jump, so that a
  /// mapper can reset its map. Pure function of the parameters.
  [[nodiscard]] bool localisationLost(double t) const;

  /// Number of localisation losses seen so far by measure(): dropouts entered plus jumps applied.
  [[nodiscard]] std::uint64_t resetCount() const { return reset_count_; }

  /// Current T_odom_world (yaw-only rotation and translation).
  [[nodiscard]] Transform3 odomFromWorld() const;
  /// Current yaw offset psi_o of the odometry frame [rad].
  [[nodiscard]] double yawOffset() const { return yaw_offset_; }
  /// Current translation t_o of T_odom_world [m].
  [[nodiscard]] const Vec3& translationOffset() const { return translation_offset_; }

  [[nodiscard]] const OdometryNoiseParams& params() const { return params_; }

 private:
  /// Standard normal deviates from a 64-bit Mersenne twister (Box-Muller, so the sequence is the
  /// same with every standard library).
  class Gaussian {
   public:
    explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
    double operator()();

   private:
    std::mt19937_64 engine_;
    std::optional<double> spare_;
  };

  void advance(const State& truth);
  void shiftFrame(const Vec3& p_world, const Vec3& delta_p_odom, double delta_yaw);

  OdometryNoiseParams params_;
  double period_s_;
  Gaussian drift_noise_;
  Gaussian measurement_noise_;
  Gaussian inertial_noise_;
  double yaw_offset_{0.0};
  Vec3 translation_offset_{Vec3::Zero()};
  std::optional<double> last_stamp_;
  std::optional<double> last_published_;
  std::vector<bool> jump_applied_;
  std::vector<bool> dropout_entered_;
  std::uint64_t reset_count_{0};
};

}  // namespace burrow::sim
