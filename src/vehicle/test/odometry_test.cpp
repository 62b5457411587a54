#include "burrow/vehicle/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"

namespace burrow::sim {
namespace {

/// A vehicle driving a circle, sampled at `t` [s].
State circleTruth(double t) {
  State s;
  s.stamp = t;
  const double w = 0.2;
  s.position = Vec3{3.0 * std::cos(w * t), 3.0 * std::sin(w * t), 1.0 + 0.1 * t};
  s.velocity = Vec3{-3.0 * w * std::sin(w * t), 3.0 * w * std::cos(w * t), 0.1};
  s.acceleration = Vec3{-3.0 * w * w * std::cos(w * t), -3.0 * w * w * std::sin(w * t), 0.0};
  s.yaw = wrapAngle(w * t + std::numbers::pi / 2.0);
  s.yaw_rate = w;
  s.roll = 0.05;
  s.pitch = -0.02;
  return s;
}

TEST(OdometrySimulator, NoNoiseEqualsTruth) {
  OdometrySimulator odom(OdometryNoiseParams{});
  for (int i = 0; i < 500; ++i) {
    const State truth = circleTruth(0.02 * i);
    const auto m = odom.measure(truth);
    ASSERT_TRUE(m.has_value()) << i;
    EXPECT_EQ(m->stamp, truth.stamp);
    EXPECT_NEAR((m->position - truth.position).norm(), 0.0, 1e-12);
    EXPECT_NEAR((m->velocity - truth.velocity).norm(), 0.0, 1e-12);
    EXPECT_NEAR((m->acceleration - truth.acceleration).norm(), 0.0, 1e-12);
    EXPECT_NEAR(angleDifference(m->yaw, truth.yaw), 0.0, 1e-12);
    EXPECT_EQ(m->roll, truth.roll);
    EXPECT_EQ(m->pitch, truth.pitch);
    EXPECT_EQ(m->yaw_rate, truth.yaw_rate);
  }
  EXPECT_EQ(odom.resetCount(), 0U);
  EXPECT_FALSE(odom.localisationLost(3.0));
}

TEST(OdometrySimulator, PublishesAtTheConfiguredRate) {
  OdometryNoiseParams p;
  p.rate_hz = 50.0;
  OdometrySimulator odom(p);
  int published = 0;
  for (int i = 0; i < 1000; ++i) {  // 10 s at 100 Hz
    if (odom.measure(circleTruth(0.01 * i))) {
      ++published;
      EXPECT_EQ(i % 2, 0) << i;
    }
  }
  EXPECT_EQ(published, 500);
}

TEST(OdometrySimulator, DropoutsGiveNoPoseInTheInterval) {
  OdometryNoiseParams p;
  p.dropouts = {{2.0, 3.0}, {5.0, 5.5}};
  OdometrySimulator odom(p);
  for (int i = 0; i < 400; ++i) {
    const double t = 0.02 * i;
    const bool in_dropout = (t >= 2.0 && t < 3.0) || (t >= 5.0 && t < 5.5);
    const auto m = odom.measure(circleTruth(t));
    EXPECT_EQ(m.has_value(), !in_dropout) << t;
    EXPECT_EQ(odom.localisationLost(t), in_dropout) << t;
    if (m) {
      EXPECT_NEAR((m->position - circleTruth(t).position).norm(), 0.0, 1e-12);
    }
  }
  EXPECT_EQ(odom.resetCount(), 2U);
}

TEST(OdometrySimulator, InertialMeasurementsSurviveDropouts) {
  OdometryNoiseParams p;
  p.dropouts = {{0.0, 100.0}};
  OdometrySimulator odom(p);
  const State truth = circleTruth(4.0);
  EXPECT_FALSE(odom.measure(truth).has_value());
  const InertialMeasurement imu = odom.measureInertial(truth);
  EXPECT_EQ(imu.stamp, truth.stamp);
  EXPECT_EQ(imu.roll, truth.roll);
  EXPECT_EQ(imu.pitch, truth.pitch);
  EXPECT_EQ(imu.yaw_rate, truth.yaw_rate);
  // Driving the circle tangentially: body velocity is (speed, 0, vz).
  EXPECT_NEAR(imu.velocity_body.x(), 0.6, 1e-12);
  EXPECT_NEAR(imu.velocity_body.y(), 0.0, 1e-12);
  EXPECT_NEAR(imu.velocity_body.z(), 0.1, 1e-12);
  EXPECT_TRUE(imu.acceleration_body.isApprox(truth.accelerationInGravityAlignedBody()));
}

TEST(OdometrySimulator, JumpOffsetsPersist) {
  OdometryNoiseParams p;
  p.rate_hz = 50.0;
  p.jumps = {{1.0, Vec3{1.0, -2.0, 0.5}, 0.0}, {3.0, Vec3::Zero(), 0.5}};
  OdometrySimulator odom(p);
  std::optional<State> at_yaw_jump;
  for (int i = 0; i <= 300; ++i) {
    const double t = 0.02 * i;
    const State truth = circleTruth(t);
    const auto m = odom.measure(truth);
    ASSERT_TRUE(m.has_value());  // jumps publish, from the jumped frame
    if (t < 1.0 - 1e-9) {
      EXPECT_NEAR((m->position - truth.position).norm(), 0.0, 1e-12);
    } else if (t < 3.0 - 1e-9) {
      EXPECT_NEAR((m->position - truth.position - Vec3{1.0, -2.0, 0.5}).norm(), 0.0, 1e-12) << t;
      EXPECT_NEAR(angleDifference(m->yaw, truth.yaw), 0.0, 1e-12);
    } else {
      if (!at_yaw_jump) {
        at_yaw_jump = m;
        // The yaw jump turns the frame about the vehicle: the position does not move.
        EXPECT_NEAR((m->position - truth.position - Vec3{1.0, -2.0, 0.5}).norm(), 0.0, 1e-12);
      }
      EXPECT_NEAR(angleDifference(m->yaw, truth.yaw), 0.5, 1e-12) << t;
      // Displacements since the jump are rotated by 0.5 rad.
      const Vec3 d_world = truth.position - circleTruth(3.0).position;
      const Vec3 d_odom = m->position - at_yaw_jump->position;
      EXPECT_NEAR((Eigen::AngleAxisd(0.5, Vec3::UnitZ()) * d_world - d_odom).norm(), 0.0, 1e-9);
      EXPECT_NEAR((Eigen::AngleAxisd(0.5, Vec3::UnitZ()) * truth.velocity - m->velocity).norm(),
                  0.0, 1e-12);
    }
  }
  EXPECT_EQ(odom.resetCount(), 2U);
  EXPECT_TRUE(odom.localisationLost(1.0));
  EXPECT_TRUE(odom.localisationLost(1.01));
  EXPECT_FALSE(odom.localisationLost(1.03));
  EXPECT_FALSE(odom.localisationLost(0.99));
  EXPECT_NEAR(odom.yawOffset(), 0.5, 1e-12);
  const State last = circleTruth(6.02);
  const auto m = odom.measure(last);
  ASSERT_TRUE(m);
  EXPECT_NEAR((odom.odomFromWorld() * last.position - m->position).norm(), 0.0, 1e-12);
}

TEST(OdometrySimulator, ResetRestartsTheTimeline) {
  OdometryNoiseParams p = OdometryNoiseParams{};
  p.jumps = {{1.0, Vec3{1.0, 0.0, 0.0}, 0.0}};
  p.drift_mps = 0.05;
  p.seed = 3;
  OdometrySimulator odom(p);
  std::vector<State> first;
  for (int i = 0; i < 100; ++i) {
    first.push_back(*odom.measure(circleTruth(0.02 * i)));
  }
  EXPECT_EQ(odom.resetCount(), 1U);
  // A clock that starts again publishes at once, without re-applying the jump.
  EXPECT_TRUE(odom.measure(circleTruth(0.0)).has_value());
  EXPECT_EQ(odom.resetCount(), 1U);
  odom.reset();
  EXPECT_EQ(odom.resetCount(), 0U);
  EXPECT_EQ(odom.yawOffset(), 0.0);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(odom.measure(circleTruth(0.02 * i))->position,
              first[static_cast<std::size_t>(i)].position);
  }
}

std::vector<State> run(OdometryNoiseParams p, int steps) {
  OdometrySimulator odom(std::move(p));
  std::vector<State> out;
  for (int i = 0; i < steps; ++i) {
    if (auto m = odom.measure(circleTruth(0.02 * i))) {
      out.push_back(*m);
    }
  }
  return out;
}

OdometryNoiseParams noisy(std::uint64_t seed) {
  OdometryNoiseParams p;
  p.position_noise_std_m = 0.05;
  p.yaw_noise_std_rad = 0.01;
  p.velocity_noise_std_mps = 0.02;
  p.drift_mps = 0.01;
  p.yaw_drift_rad_s = 0.001;
  p.seed = seed;
  return p;
}

TEST(OdometrySimulator, SameSeedSameSequence) {
  const auto a = run(noisy(7), 300);
  const auto b = run(noisy(7), 300);
  const auto c = run(noisy(8), 300);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position);
    EXPECT_EQ(a[i].yaw, b[i].yaw);
    EXPECT_EQ(a[i].velocity, b[i].velocity);
    differs = differs || a[i].position != c[i].position;
  }
  EXPECT_TRUE(differs);
}

TEST(OdometrySimulator, WhiteNoiseHasTheConfiguredStandardDeviation) {
  OdometryNoiseParams p;
  p.position_noise_std_m = 0.1;
  p.yaw_noise_std_rad = 0.02;
  p.seed = 42;
  OdometrySimulator odom(p);
  const int n = 20000;
  double sum = 0.0;
  double sum_sq = 0.0;
  double yaw_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const State truth = circleTruth(0.02 * i);
    const auto m = odom.measure(truth);
    ASSERT_TRUE(m);
    const double e = m->position.x() - truth.position.x();
    sum += e;
    sum_sq += e * e;
    const double ey = angleDifference(m->yaw, truth.yaw);
    yaw_sq += ey * ey;
  }
  // 20000 samples: the sample std is within ~0.5 % (1 sigma) of the true one; allow 5 %.
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.1, 0.005);
  EXPECT_NEAR(sum / n, 0.0, 4.0 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(yaw_sq / n), 0.02, 0.001);
}

TEST(OdometrySimulator, DriftGrowsLikeARandomWalk) {
  // Many independent simulators (fixed seeds) of a vehicle at rest: the per-axis variance of the
  // offset must grow linearly, var(t) = drift^2 t.
  const double drift = 0.1;
  const int runs = 400;
  const int steps = 1000;  // 100 s at 10 Hz
  double var_25 = 0.0;
  double var_100 = 0.0;
  double mean_100 = 0.0;
  double yaw_var_100 = 0.0;
  for (int r = 0; r < runs; ++r) {
    OdometryNoiseParams p;
    p.rate_hz = 10.0;
    p.drift_mps = drift;
    p.yaw_drift_rad_s = 0.01;
    p.seed = 1000 + static_cast<std::uint64_t>(r);
    OdometrySimulator odom(p);
    State truth;  // at the origin: yaw drift then does not move the position
    for (int i = 0; i <= steps; ++i) {
      truth.stamp = 0.1 * i;
      const auto m = odom.measure(truth);
      ASSERT_TRUE(m);
      if (i == 250) {
        var_25 += m->position.squaredNorm() / 3.0;
      }
      if (i == steps) {
        var_100 += m->position.squaredNorm() / 3.0;
        mean_100 += m->position.x();
        yaw_var_100 += m->yaw * m->yaw;
      }
    }
  }
  var_25 /= runs;
  var_100 /= runs;
  mean_100 /= runs;
  yaw_var_100 /= runs;
  // 1200 samples per variance: relative std ~4 %; tolerances are ~5 sigma.
  EXPECT_NEAR(var_25, drift * drift * 25.0, 0.2 * drift * drift * 25.0);
  EXPECT_NEAR(var_100, drift * drift * 100.0, 0.2 * drift * drift * 100.0);
  EXPECT_NEAR(var_100 / var_25, 4.0, 1.2);
  EXPECT_NEAR(mean_100, 0.0, 5.0 * drift * 10.0 / std::sqrt(runs));
  // 400 samples: relative std ~7 %.
  EXPECT_NEAR(yaw_var_100, 0.01 * 0.01 * 100.0, 0.35 * 0.01 * 0.01 * 100.0);
}

TEST(OdometrySimulator, DriftDoesNotDependOnTheCallRateInDistribution) {
  // A single run: the drift is a random walk in time, not per call, so calling 10x more often
  // with the same seed gives a comparable (not identical) magnitude. Checked in expectation over
  // seeds.
  double var_fast = 0.0;
  double var_slow = 0.0;
  const int runs = 200;
  for (int r = 0; r < runs; ++r) {
    for (const bool fast : {true, false}) {
      OdometryNoiseParams p;
      p.rate_hz = fast ? 100.0 : 10.0;
      p.drift_mps = 0.1;
      p.seed = 5000 + static_cast<std::uint64_t>(r);
      OdometrySimulator odom(p);
      State truth;
      std::optional<State> m;
      const int n = fast ? 1000 : 100;
      for (int i = 0; i <= n; ++i) {
        truth.stamp = 10.0 * i / n;
        m = odom.measure(truth);
      }
      (fast ? var_fast : var_slow) += m->position.squaredNorm() / 3.0 / runs;
    }
  }
  EXPECT_NEAR(var_fast, 0.1, 0.03);
  EXPECT_NEAR(var_slow, 0.1, 0.03);
}

TEST(OdometrySimulator, NonFiniteTruthGivesNothing) {
  OdometrySimulator odom(OdometryNoiseParams{});
  State truth = circleTruth(1.0);
  truth.position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(odom.measure(truth).has_value());
}

TEST(OdometryNoiseParams, InvalidValuesThrowNamingTheField) {
  const auto message = [](const OdometryNoiseParams& p) -> std::string {
    try {
      p.validate();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return {};
  };
  EXPECT_TRUE(message(OdometryNoiseParams{}).empty());
  OdometryNoiseParams p;
  p.rate_hz = 0.0;
  EXPECT_NE(message(p).find("OdometryNoiseParams.rate_hz"), std::string::npos);
  EXPECT_THROW(OdometrySimulator{p}, ConfigError);
  p = OdometryNoiseParams{};
  p.drift_mps = -0.1;
  EXPECT_NE(message(p).find("drift_mps"), std::string::npos);
  EXPECT_NE(message(p).find("-0.1"), std::string::npos);
  p = OdometryNoiseParams{};
  p.dropouts = {{1.0, 2.0}, {4.0, 3.0}};
  EXPECT_NE(message(p).find("dropouts[1].end_s"), std::string::npos) << message(p);
  p = OdometryNoiseParams{};
  p.jumps = {{1.0, Vec3{0.0, std::numeric_limits<double>::infinity(), 0.0}, 0.0}};
  EXPECT_NE(message(p).find("jumps[0].offset_m[1]"), std::string::npos) << message(p);
}

}  // namespace
}  // namespace burrow::sim
