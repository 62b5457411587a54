// The simulated tuning procedure: its order is the thesis's, each test with the default gains
// completes and responds as its loop should, rougher floors disturb the heading more, detuned
// gains show up in the metrics, and runs are deterministic.
#include "burrow/sysid/step_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "burrow/core/error.hpp"

namespace burrow::sysid {
namespace {

const StepTest& find(const std::vector<StepTest>& tests, const std::string& name) {
  for (const StepTest& t : tests) {
    if (t.name == name) {
      return t;
    }
  }
  throw std::runtime_error("no test " + name);
}

TEST(StepTests, TheProcedureIsInTheThesissOrder) {
  const std::vector<StepTest> tests = tuningProcedure();
  ASSERT_EQ(tests.size(), 9U);
  const StepTestKind order[] = {
      StepTestKind::Pitch,    StepTestKind::Pitch,    StepTestKind::Velocity,
      StepTestKind::Heading,  StepTestKind::Heading,  StepTestKind::Heading,
      StepTestKind::Position, StepTestKind::Position, StepTestKind::Position};
  for (std::size_t i = 0; i < tests.size(); ++i) {
    EXPECT_EQ(tests[i].kind, order[i]) << tests[i].name;
  }
  const StepTest& v = find(tests, "velocity_0.5");
  EXPECT_DOUBLE_EQ(v.step, 0.5);        // §3.5.2: 0.5 m/s
  EXPECT_DOUBLE_EQ(v.duration_s, 4.0);  // for 4 s
  EXPECT_EQ(find(tests, "heading_flat").floor.name, "flat");
  EXPECT_EQ(find(tests, "heading_dirt").floor.name, "dirt");
  EXPECT_EQ(find(tests, "heading_gravel").floor.name, "gravel");
}

TEST(StepTests, DefaultGainsCompleteEveryTestAndApproachTheirSetpoints) {
  const control::RollingControllerParams gains;
  for (const StepResult& r : runStepTests(tuningProcedure(), gains)) {
    std::printf(
        "[step test] %-15s rise %.3f s overshoot %.1f %% settling %.3f s ss %.4f itae %.4f\n",
        r.test.name.c_str(), r.metrics.rise_time_s, 100.0 * r.metrics.overshoot,
        r.metrics.settling_time_s, r.metrics.steady_state_error, r.itae);
    ASSERT_TRUE(r.completed) << r.test.name << ": " << r.failure;
    ASSERT_TRUE(r.metrics.valid) << r.test.name;
    if (r.test.floor.bump_height_m == 0.0) {  // the bumps of dirt and gravel shake the heading
      EXPECT_LT(r.metrics.overshoot, 0.2) << r.test.name;
    }
    EXPECT_LT(r.metrics.steady_state_error, 0.06 * std::abs(r.test.step)) << r.test.name;
    EXPECT_GT(r.itae, 0.0) << r.test.name;
    EXPECT_LT(r.itae, 0.5) << r.test.name;
    EXPECT_EQ(r.time_s.size(), r.response.size());
    EXPECT_NEAR(r.time_s.back(), r.test.duration_s, 1e-9);
    if (r.test.kind == StepTestKind::Velocity) {
      // The thesis's check: the distance against speed x time (2 m); the rise costs some.
      EXPECT_GT(r.distance_m, 1.5);
      EXPECT_LT(r.distance_m, 2.0);
    } else {
      EXPECT_TRUE(std::isnan(r.distance_m));
    }
    if (r.test.kind == StepTestKind::Pitch) {
      EXPECT_NEAR(r.response.back(), r.test.step, 0.015);
    }
  }
}

TEST(StepTests, RougherFloorsDisturbTheHeadingMore) {
  const control::RollingControllerParams gains;
  const std::vector<StepTest> tests = tuningProcedure();
  const auto wobble = [&](const std::string& name) {
    const StepResult r = runStepTest(find(tests, name), gains);
    EXPECT_TRUE(r.completed) << r.failure;
    // Heading error after 3 s (past the turn): RMS.
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < r.time_s.size(); ++i) {
      if (r.time_s[i] > 3.0) {
        sum += (r.response[i] - r.final) * (r.response[i] - r.final);
        ++n;
      }
    }
    return std::sqrt(sum / n);
  };
  const double flat = wobble("heading_flat");
  const double gravel = wobble("heading_gravel");
  EXPECT_LT(flat, 1e-3);
  EXPECT_GT(gravel, flat);
}

TEST(StepTests, ASofterPitchLoopIsSlowerAndALowDampingOneOvershoots) {
  const StepTest pitch = tuningProcedure().front();
  const control::RollingControllerParams nominal;
  control::RollingControllerParams soft = nominal;
  soft.pitch_p_gain_per_s2 /= 4.0;
  control::RollingControllerParams underdamped = nominal;
  underdamped.pitch_d_gain_per_s /= 4.0;
  const StepResult a = runStepTest(pitch, nominal);
  const StepResult b = runStepTest(pitch, soft);
  const StepResult c = runStepTest(pitch, underdamped);
  EXPECT_GT(b.metrics.rise_time_s, a.metrics.rise_time_s);
  EXPECT_GT(c.metrics.overshoot, a.metrics.overshoot + 0.1);
  EXPECT_GT(b.itae, a.itae);
}

TEST(StepTests, RunsAreDeterministic) {
  const StepTest t = find(tuningProcedure(), "heading_gravel");
  const StepResult a = runStepTest(t, {});
  const StepResult b = runStepTest(t, {});
  ASSERT_EQ(a.response.size(), b.response.size());
  for (std::size_t i = 0; i < a.response.size(); ++i) {
    ASSERT_EQ(a.response[i], b.response[i]) << i;
  }
}

TEST(StepTests, BadTestsSetupsAndGainsAreConfigErrors) {
  StepTest t = tuningProcedure().front();
  t.step = 0.0;
  EXPECT_THROW((void)runStepTest(t, {}), ConfigError);
  t = tuningProcedure().front();
  t.duration_s = -1.0;
  EXPECT_THROW((void)runStepTest(t, {}), ConfigError);
  StepTestSetup setup;
  setup.physics_step_s = 0.01;
  EXPECT_THROW((void)runStepTest(tuningProcedure().front(), {}, setup), ConfigError);
  control::RollingControllerParams unstable;
  unstable.pitch_i_gain_per_s3 = 2.0 * unstable.pitch_p_gain_per_s2 * unstable.pitch_d_gain_per_s;
  EXPECT_THROW((void)runStepTest(tuningProcedure().front(), unstable), ConfigError);
}

}  // namespace
}  // namespace burrow::sysid
