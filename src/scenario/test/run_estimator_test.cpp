// The estimator in the loop (`estimation: ekf`, issue 18): the IMU's motion from the stepped
// trajectory, and runs in which the planner and the vehicle get only the EKF's estimate.

#include "run_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "burrow/scenario/runner.hpp"

namespace burrow::scenario {
namespace {

// A circle of radius r at angular rate w, heading along the tangent, sampled at the steps.
State circle(double t, double r, double w) {
  State s;
  s.stamp = t;
  s.position = Vec3(r * std::sin(w * t), r * (1.0 - std::cos(w * t)), 0.3);
  s.velocity = Vec3(r * w * std::cos(w * t), r * w * std::sin(w * t), 0.0);
  s.yaw = w * t;
  return s;
}

TEST(TrajectoryDifferencer, HermiteSamplesOfACircleHaveItsVelocityRateAndCentripetalAcceleration) {
  const double r = 2.0;
  const double w = 0.5;
  detail::TrajectoryDifferencer d(200.0, true);
  std::vector<sim::BodyMotion> out;
  for (int k = 0; k <= 200; ++k) {
    d.add(circle(0.01 * k, r, w), true, [&](const sim::BodyMotion& m) { out.push_back(m); });
  }
  ASSERT_EQ(out.size(), 401U);  // the first step, then two per 10 ms step
  for (std::size_t i = 1; i < out.size(); ++i) {
    EXPECT_NEAR(out[i].stamp - out[i - 1].stamp, 0.005, 1e-9);
  }
  for (std::size_t i = 10; i < out.size(); ++i) {
    const sim::BodyMotion& m = out[i];
    // Backward differences: the values of the middle of the last interval (velocity, rate) and
    // of the last one (acceleration, two intervals).
    const State mid = circle(m.stamp - 0.0025, r, w);
    EXPECT_NEAR((m.velocity_w - mid.velocity).norm(), 0.0, 1e-4) << m.stamp;
    EXPECT_NEAR(m.angular_velocity_b.z(), w, 1e-9) << m.stamp;
    EXPECT_NEAR(m.angular_velocity_b.head<2>().norm(), 0.0, 1e-9);
    const double a = r * w * w;  // 0.5 m/s^2 towards the centre
    EXPECT_NEAR(m.acceleration_w.norm(), a, 0.01 * a) << m.stamp;
  }
}

TEST(TrajectoryDifferencer, LinearSamplesTelescopeToTheStepVelocities) {
  // The kinematic model: constant velocity over each step, changing at the steps.
  detail::TrajectoryDifferencer d(200.0, false);
  std::vector<sim::BodyMotion> out;
  State s;
  s.position = Vec3(0.0, 0.0, 0.3);
  const auto emit = [&](const sim::BodyMotion& m) { out.push_back(m); };
  d.add(s, true, emit);
  Vec3 v = Vec3::Zero();
  for (int k = 1; k <= 100; ++k) {
    v = Vec3(std::min(1.0, 0.05 * k), 0.1 * std::sin(0.3 * k), 0.0);
    s.stamp = 0.01 * k;
    s.position += 0.01 * v;
    s.velocity = v;
    d.add(s, true, emit);
  }
  Vec3 integrated = Vec3::Zero();
  for (std::size_t i = 1; i < out.size(); ++i) {
    integrated += out[i].acceleration_w * (out[i].stamp - out[i - 1].stamp);
  }
  EXPECT_NEAR((integrated - v).norm(), 0.0, 1e-9);
  EXPECT_NEAR((out.back().position_w - s.position).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.back().velocity_w - v).norm(), 0.0, 1e-9);
}

ScenarioEnvironment corridor(const std::string& name, double length = 12.0) {
  ScenarioEnvironment e;
  e.name = name;
  e.origin = "run_estimator_test";
  e.source.kind = EnvironmentSource::Kind::Generator;
  sim::CorridorParams p;
  p.width_m = 1.2;
  p.length_m = length;
  e.source.generator = p;
  e.timeout_s = 30.0;
  e.stuck_time_s = 2.0;  // as the default suite
  e.success_margin_m = 1.0;
  e.lidar.azimuth_steps = 360;
  e.vehicle.body.radius_m = 0.25;
  // A VIO with noise: 2 cm, 0.5 deg, 5 cm/s.
  e.odometry.position_noise_std_m = 0.02;
  e.odometry.yaw_noise_std_rad = 0.5 * std::numbers::pi / 180.0;
  e.odometry.velocity_noise_std_mps = 0.05;
  e.estimation.source = EstimationSource::Ekf;
  return e;
}

RunResult runSingle(const ScenarioEnvironment& env, RunMode mode, std::uint64_t seed,
                    RunObserver* observer = nullptr) {
  Suite s;
  s.name = "run_estimator_test";
  s.seed = seed;
  s.environments = {env};
  s.environments[0].modes = {mode};
  s.sim.record_replay = false;
  const auto runs = prepareRuns(s);
  EXPECT_EQ(runs.size(), 1U);
  return runOne(runs.at(0), s.sim, observer);
}

TEST(EstimatorInTheLoop, CorridorRunsReachTheGoalOnTheEstimateWithABoundedError) {
  // Both modes, three seeds (IMU, encoder and VIO noise differ): every run succeeds without a
  // collision, and the estimate stays within a few centimetres of the truth.
  int successes = 0;
  double worst_max = 0.0;
  for (const RunMode mode : {RunMode::Ground, RunMode::Aerial}) {
    for (const std::uint64_t seed : {1U, 2U, 3U}) {
      const RunResult r = runSingle(corridor("ekf"), mode, seed);
      SCOPED_TRACE(std::string(toString(mode)) + " seed " + std::to_string(seed) + ": " + r.reason);
      ASSERT_TRUE(r.estimation.has_value());
      const EstimationResult& e = *r.estimation;
      successes += r.status == Status::Successful ? 1 : 0;
      EXPECT_GT(r.min_clearance_m, 0.0);
      EXPECT_GT(e.samples, 100U);
      EXPECT_GT(e.vio_accepted, 100U);
      EXPECT_EQ(e.resets, 0U);
      EXPECT_EQ(e.localisation_lost_s, 0.0);
      EXPECT_LT(e.position_error_rms_m, 0.05);
      EXPECT_LT(e.position_error_max_m, 0.15);
      EXPECT_LT(e.velocity_error_rms_mps, 0.1);
      if (mode == RunMode::Ground) {
        EXPECT_GT(e.encoder_accepted, 100U);
      } else {
        EXPECT_EQ(e.encoder_accepted, 0U);
      }
      worst_max = std::max(worst_max, e.position_error_max_m);
    }
  }
  EXPECT_EQ(successes, 6) << "worst position error " << worst_max;
}

TEST(EstimatorInTheLoop, TruthIsTheDefaultAndReportsNoEstimation) {
  ScenarioEnvironment e = corridor("truth");
  e.estimation = EstimationSetup{};
  const RunResult r = runSingle(e, RunMode::Ground, 1);
  EXPECT_EQ(r.status, Status::Successful) << r.reason;
  EXPECT_FALSE(r.estimation.has_value());
}

/// The largest change between consecutive states the planner received, less what the velocity
/// explains [m].
class StateJumps : public RunObserver {
 public:
  void onOdometry(double /*t*/, const State& s) override {
    if (last_) {
      const double dt = s.stamp - last_->stamp;
      const double d = (s.position - last_->position - dt * last_->velocity).norm();
      largest = std::max(largest, d);
    }
    last_ = s;
  }
  double largest{0.0};

 private:
  std::optional<State> last_;
};

TEST(EstimatorInTheLoop, AVioJumpIsGatedAndThePlannersStateDoesNotJump) {
  // The VIO jumps 0.6 m sideways and 0.4 m back at 3 s and comes back at 4.2 s (re-localisation):
  // with the truth source the planner's state jumps with it; the EKF gates every pose of the
  // 1.2 s, bridges them on the IMU and the encoders, and its output moves smoothly.
  ScenarioEnvironment e = corridor("jump");
  e.odometry.jumps = {{.time_s = 3.0, .offset_m = Vec3(-0.4, 0.6, 0.0)},
                      {.time_s = 4.2, .offset_m = Vec3(0.4, -0.6, 0.0)}};
  for (const RunMode mode : {RunMode::Ground, RunMode::Aerial}) {
    SCOPED_TRACE(toString(mode));
    StateJumps with_ekf;
    const RunResult r = runSingle(e, mode, 1, &with_ekf);
    ASSERT_TRUE(r.estimation.has_value());
    EXPECT_EQ(r.status, Status::Successful) << r.reason;
    EXPECT_GE(r.estimation->vio_gated, 55U);  // 1.2 s at 50 Hz: 60 poses
    EXPECT_EQ(r.estimation->resets, 0U);
    EXPECT_LT(with_ekf.largest, 0.1);
    EXPECT_LT(r.estimation->position_error_max_m, 0.15);

    ScenarioEnvironment t = e;
    t.estimation.source = EstimationSource::Truth;
    StateJumps with_truth;
    runSingle(t, mode, 1, &with_truth);
    EXPECT_GT(with_truth.largest, 0.6);  // the 0.72 m jump reaches the planner
  }
}

TEST(EstimatorInTheLoop, AJumpThatStaysResetsTheFilterIntoTheNewFrame) {
  // A jump that does not come back is gated for max_vio_rejection_s (2 s), then the filter
  // reports localisation lost and re-initialises on the jumped VIO. Along the corridor, so that
  // the planner's memory of the walls still lines up after the reset.
  ScenarioEnvironment e = corridor("stays", 14.0);
  e.odometry.jumps = {{.time_s = 3.0, .offset_m = Vec3(0.6, 0.0, 0.0)}};
  StateJumps jumps;
  const RunResult r = runSingle(e, RunMode::Ground, 1, &jumps);
  ASSERT_TRUE(r.estimation.has_value());
  EXPECT_GE(r.estimation->resets, 1U);
  EXPECT_GT(r.estimation->localisation_lost_s, 0.0);
  EXPECT_GT(jumps.largest, 0.5);  // the reset moves the state into the new frame
  EXPECT_EQ(r.status, Status::Successful) << r.reason;
}

}  // namespace
}  // namespace burrow::scenario
