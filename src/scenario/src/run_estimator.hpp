#pragma once
/// @file
/// The estimator in the simulator's loop (`estimation: ekf`, issue 18): simulated IMU, wheel
/// encoders and VIO from the vehicle's true motion, fused by estimation::ErrorStateEkf, whose
/// output is all the planner and the controllers get. docs/scenarios.md "State estimation in the
/// loop".
///
/// The vehicle models report their state once per simulator step (10 ms), the IMU samples at
/// 200 Hz, so the IMU's motion comes from the trajectory between steps: the pose is interpolated
/// at each IMU instant (position linearly for the kinematic model, whose velocity is constant over
/// a step; a cubic Hermite curve through the two steps' positions and velocities for the dynamic
/// model; the attitude by slerp) and differenced at the IMU rate: velocity and angular rate from
/// the last IMU interval, acceleration from the last two. The sums of the differences telescope,
/// so the integrated IMU (without noise) returns the trajectory's velocity and attitude at every
/// IMU instant, with a lag of at most one IMU period in the acceleration.

#include <cstdint>
#include <optional>

#include "burrow/core/state.hpp"
#include "burrow/estimation/ekf.hpp"
#include "burrow/scenario/runner.hpp"
#include "burrow/scenario/scenario.hpp"
#include "burrow/vehicle/encoder_simulator.hpp"
#include "burrow/vehicle/imu_simulator.hpp"

namespace burrow::scenario::detail {

/// Interpolates the true trajectory between simulator steps and differences it at a fixed rate:
/// the BodyMotion an IMU on the vehicle would feel. Not thread safe.
class TrajectoryDifferencer {
 public:
  /// @param rate_hz the sampling rate [Hz], > 0.
  /// @param hermite true: cubic Hermite position interpolation (dynamic model); false: linear.
  TrajectoryDifferencer(double rate_hz, bool hermite);

  /// Adds the vehicle's state at the end of a step (world frame) and calls `emit(motion)` for
  /// every sampling instant k / rate_hz in (previous stamp, state.stamp] (the first call emits
  /// one sample at its own stamp, at rest relative to its velocity). `rolling`: the wheels'
  /// flag of the emitted motions. A stamp that does not advance, or a non-finite state, emits
  /// nothing and restarts the interpolation at this state.
  template <class Emit>
  void add(const State& state, bool rolling, Emit&& emit);

  /// The last emitted motion (for the encoders); nullopt before the first.
  [[nodiscard]] const std::optional<sim::BodyMotion>& last() const { return last_; }

 private:
  struct Pose {
    double stamp{0.0};
    Vec3 position{Vec3::Zero()};
    Vec3 velocity{Vec3::Zero()};
    Quat q{Quat::Identity()};
  };
  [[nodiscard]] Pose interpolate(const Pose& a, const Pose& b, double t) const;
  sim::BodyMotion differenced(const Pose& p, bool rolling);

  double period_s_;
  bool hermite_;
  std::optional<Pose> step_;            // the state at the previous step
  std::optional<Pose> sample_;          // the pose at the previous sampling instant
  Vec3 sample_velocity_{Vec3::Zero()};  // velocity over the previous sampling interval
  std::optional<sim::BodyMotion> last_;
};

/// IMU + encoders + VIO -> EKF, as the runner drives them each step. Not thread safe.
class RunEstimator {
 public:
  /// @param vio the odometry simulator's noise (the filter's VIO noise is at least this).
  /// @throws ConfigError if the setup is invalid.
  RunEstimator(const EstimationSetup& setup, const sim::OdometryNoiseParams& vio,
               std::uint64_t run_seed, VehicleModelKind model);

  /// The true state at the end of a step (world frame): the IMU samples since the previous call
  /// propagate the filter, the encoders (while `rolling`) update it.
  void advance(const State& truth, bool rolling);
  /// A VIO measurement (odometry frame), stamped at the latest advance().
  estimation::UpdateResult onVio(const State& vio_odom);

  [[nodiscard]] bool initialised() const { return ekf_.initialised(); }
  [[nodiscard]] bool localisationLost() const { return ekf_.localisationLost(); }
  [[nodiscard]] std::uint64_t resetCount() const { return ekf_.resetCount(); }
  /// The estimate (odometry frame of the VIO at the last (re)initialisation), with the
  /// acceleration and the yaw rate low-passed (EstimationSetup::output_time_constant_s): a single
  /// IMU sample's noise (0.28 m/s^2 at 200 Hz) would make the primitives that start from it
  /// infeasible.
  [[nodiscard]] State state() const;
  [[nodiscard]] const estimation::ErrorStateEkf& filter() const { return ekf_; }

  /// Records the error of the estimate against `truth` (world frame), the estimate mapped into
  /// the world by T_world_odom (the filter's frame: the VIO's at its last accepted pose).
  void recordError(const State& truth, const Transform3& T_world_odom);
  /// Adds `dt_s` of localisation lost to the summary when lost.
  void countLost(double dt_s);
  /// The run's figures (RunResult::estimation).
  [[nodiscard]] EstimationResult summary() const;

 private:
  estimation::ErrorStateEkf ekf_;
  sim::ImuSimulator imu_;
  sim::EncoderSimulator encoders_;
  bool use_encoders_;
  double output_time_constant_s_;
  TrajectoryDifferencer differencer_;
  std::optional<Vec3> acceleration_;  // low-passed, odometry frame [m/s^2]
  double yaw_rate_{0.0};              // low-passed [rad/s]
  double position_sq_sum_{0.0};
  double velocity_sq_sum_{0.0};
  double yaw_sq_sum_{0.0};
  double position_max_{0.0};
  double velocity_max_{0.0};
  std::uint64_t error_samples_{0};
  double lost_s_{0.0};
};

template <class Emit>
void TrajectoryDifferencer::add(const State& state, bool rolling, Emit&& emit) {
  Pose now;
  now.stamp = state.stamp;
  now.position = state.position;
  now.velocity = state.velocity;
  now.q = Quat(rotationFromRollPitchYaw({state.roll, state.pitch, state.yaw}));
  if (!state.isFinite()) {
    step_.reset();
    sample_.reset();
    return;
  }
  if (!step_ || !(now.stamp > step_->stamp)) {
    step_ = now;
    sample_ = now;
    sample_velocity_ = now.velocity;
    sim::BodyMotion m;
    m.stamp = now.stamp;
    m.position_w = now.position;
    m.velocity_w = now.velocity;
    m.q_w_b = now.q;
    m.rolling = rolling;
    last_ = m;
    emit(m);
    return;
  }
  const double eps = 1e-9;
  auto k = static_cast<long long>(std::floor(sample_->stamp / period_s_ + eps)) + 1;
  for (double t = static_cast<double>(k) * period_s_; t <= now.stamp + eps;
       ++k, t = static_cast<double>(k) * period_s_) {
    const Pose p = interpolate(*step_, now, std::min(t, now.stamp));
    emit(differenced(p, rolling));
  }
  step_ = now;
}

}  // namespace burrow::scenario::detail
