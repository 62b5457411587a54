// The gain search: spec excess arithmetic, a deliberately detuned controller is improved and
// meets a loose spec, stages run in order and only touch their own gains, determinism.
#include "burrow/sysid/gain_search.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "burrow/core/error.hpp"

namespace burrow::sysid {
namespace {

StepResult fakeResult(double rise, double overshoot, double settling, double sse) {
  StepResult r;
  r.completed = true;
  r.test.duration_s = 4.0;
  r.metrics.valid = true;
  r.metrics.rise_time_s = rise;
  r.metrics.overshoot = overshoot;
  r.metrics.settling_time_s = settling;
  r.metrics.settled = std::isfinite(settling);
  r.metrics.steady_state_error = sse;
  return r;
}

TEST(GainSearch, SpecExcessIsTheSumOfRelativeExcesses) {
  const StepSpec spec{1.0, 0.1, 2.0, 0.01, 0.0};
  EXPECT_DOUBLE_EQ(specExcess(fakeResult(0.5, 0.05, 1.0, 0.005), spec), 0.0);
  EXPECT_NEAR(specExcess(fakeResult(1.5, 0.2, 1.0, 0.005), spec), 0.5 + 1.0, 1e-12);
  // Not settled: settling counts as twice the duration (8 s against 2 s: excess 3).
  EXPECT_NEAR(specExcess(fakeResult(0.5, 0.0, NAN, 0.0), spec), 3.0, 1e-12);
  // A limit of 0 is not checked.
  EXPECT_DOUBLE_EQ(specExcess(fakeResult(99.0, 0.0, 1.0, 0.0), StepSpec{0.0, 0.1, 2.0, 0.01, 0.0}),
                   0.0);
  // The late RMS error counts when asked for.
  StepResult shaky = fakeResult(0.5, 0.0, 1.0, 0.0);
  shaky.late_rms_error = 0.03;
  EXPECT_NEAR(specExcess(shaky, StepSpec{0.0, 0.0, 0.0, 0.0, 0.02}), 0.5, 1e-12);
  StepResult failed;
  EXPECT_DOUBLE_EQ(specExcess(failed, spec, 7.0), 7.0);
}

TEST(GainSearch, StagesFollowTheThesissOrder) {
  const std::vector<TuningStage> stages = defaultStages();
  ASSERT_EQ(stages.size(), 4U);
  EXPECT_EQ(stages[0].kind, StepTestKind::Pitch);
  EXPECT_EQ(stages[1].kind, StepTestKind::Velocity);
  EXPECT_EQ(stages[2].kind, StepTestKind::Heading);
  EXPECT_EQ(stages[3].kind, StepTestKind::Position);
  EXPECT_EQ(stages[0].tests.size(), 2U);
  EXPECT_EQ(stages[2].tests.size(), 3U);
  EXPECT_EQ(stageGainNames(StepTestKind::Pitch).size(), 3U);
  // The rough floors ask for a bounded wobble instead of the 2 % band.
  EXPECT_EQ(stages[2].tests[2].test.floor.name, "gravel");
  EXPECT_EQ(stages[2].tests[2].spec.max_settling_time_s, 0.0);
  EXPECT_GT(stages[2].tests[2].spec.max_late_rms_error, 0.0);
}

// Detuned pitch loop: a fifth of the P gain, a third of the D gain.
control::RollingControllerParams detuned() {
  control::RollingControllerParams p;
  p.pitch_p_gain_per_s2 = 12.0;
  p.pitch_d_gain_per_s = 5.0;
  p.pitch_i_gain_per_s3 = 3.0;
  return p;
}

std::vector<TuningStage> pitchStage() {
  std::vector<TuningStage> stages = defaultStages();
  stages.resize(1);
  for (SpecifiedTest& t : stages[0].tests) {
    t.spec = StepSpec{0.5, 0.15, 1.2, 0.01, 0.0};  // loose
  }
  return stages;
}

TEST(GainSearch, ImprovesADetunedPitchLoopUntilItMeetsALooseSpec) {
  GainSearchOptions o;
  o.max_evaluations_per_stage = 60;
  o.range_factor = 8.0;
  const GainSearchResult r = searchGains(detuned(), pitchStage(), o);
  ASSERT_EQ(r.stages.size(), 1U);
  const StageResult& s = r.stages[0];
  EXPECT_FALSE(s.met_before);
  EXPECT_TRUE(s.met_after);
  EXPECT_LT(s.cost_after, 0.5 * s.cost_before);
  EXPECT_LE(s.evaluations, o.max_evaluations_per_stage);
  EXPECT_EQ(s.gain_names, stageGainNames(StepTestKind::Pitch));
  // Only the pitch loop changed.
  EXPECT_NE(r.found.pitch_p_gain_per_s2, detuned().pitch_p_gain_per_s2);
  EXPECT_EQ(r.found.velocity_gain_per_s, detuned().velocity_gain_per_s);
  EXPECT_EQ(r.found.yaw_p_gain_per_s2, detuned().yaw_p_gain_per_s2);
  // Within the bounds, and the integral below the Routh-Hurwitz limit.
  EXPECT_LE(r.found.pitch_p_gain_per_s2, 8.0 * 12.0 + 1e-9);
  EXPECT_LT(r.found.pitch_i_gain_per_s3, r.found.pitch_p_gain_per_s2 * r.found.pitch_d_gain_per_s);
  for (const StepResult& x : s.results_after) {
    EXPECT_TRUE(x.completed);
  }
}

TEST(GainSearch, IsDeterministic) {
  GainSearchOptions o;
  o.max_evaluations_per_stage = 15;
  const GainSearchResult a = searchGains(detuned(), pitchStage(), o);
  const GainSearchResult b = searchGains(detuned(), pitchStage(), o);
  EXPECT_EQ(a.found.pitch_p_gain_per_s2, b.found.pitch_p_gain_per_s2);
  EXPECT_EQ(a.found.pitch_d_gain_per_s, b.found.pitch_d_gain_per_s);
  EXPECT_EQ(a.found.pitch_i_gain_per_s3, b.found.pitch_i_gain_per_s3);
  EXPECT_EQ(a.stages[0].cost_after, b.stages[0].cost_after);
}

TEST(GainSearch, NeverReturnsWorseThanItsStart) {
  GainSearchOptions o;
  o.max_evaluations_per_stage = 3;
  const auto stages = pitchStage();
  const GainSearchResult r = searchGains(control::RollingControllerParams{}, stages, o);
  EXPECT_LE(r.stages[0].cost_after, r.stages[0].cost_before);
}

TEST(GainSearch, TheDefaultGainsAreWhatTheSearchFindsFromTheHandTunedOnes) {
  // "The default gains come from it" (issue 18): RollingControllerParams' defaults are the
  // search's result to four significant digits. Deterministic on one platform; a different
  // compiler may round differently along the way, hence a relative tolerance.
  const GainSearchResult r = searchGains(handTunedRollingGains(), defaultStages(), {});
  const control::RollingControllerParams d;
  const auto near = [](double found, double def) { EXPECT_NEAR(found / def, 1.0, 0.01) << def; };
  near(r.found.pitch_p_gain_per_s2, d.pitch_p_gain_per_s2);
  near(r.found.pitch_d_gain_per_s, d.pitch_d_gain_per_s);
  near(r.found.pitch_i_gain_per_s3, d.pitch_i_gain_per_s3);
  near(r.found.velocity_gain_per_s, d.velocity_gain_per_s);
  near(r.found.velocity_i_gain_per_s2, d.velocity_i_gain_per_s2);
  near(r.found.yaw_p_gain_per_s2, d.yaw_p_gain_per_s2);
  near(r.found.yaw_d_gain_per_s, d.yaw_d_gain_per_s);
  near(r.found.position_gain_per_s, d.position_gain_per_s);
  for (const StageResult& s : r.stages) {
    EXPECT_FALSE(s.met_before) << toString(s.kind);
    EXPECT_TRUE(s.met_after) << toString(s.kind);
    EXPECT_LT(s.cost_after, s.cost_before);
  }
  // The defaults themselves meet every spec.
  for (const TuningStage& stage : defaultStages()) {
    for (const SpecifiedTest& t : stage.tests) {
      EXPECT_EQ(specExcess(runStepTest(t.test, d), t.spec), 0.0) << t.test.name;
    }
  }
}

TEST(GainSearch, BadInputIsAConfigError) {
  GainSearchOptions o;
  o.max_evaluations_per_stage = 0;
  EXPECT_THROW((void)searchGains({}, pitchStage(), o), ConfigError);
  o = {};
  o.range_factor = 1.0;
  EXPECT_THROW((void)searchGains({}, pitchStage(), o), ConfigError);
  std::vector<TuningStage> empty = pitchStage();
  empty[0].tests.clear();
  EXPECT_THROW((void)searchGains({}, empty, {}), ConfigError);
  std::vector<TuningStage> mixed = pitchStage();
  mixed[0].tests.push_back({tuningProcedure()[2], {}});  // a velocity test in the pitch stage
  EXPECT_THROW((void)searchGains({}, mixed, {}), ConfigError);
  control::RollingControllerParams no_integral;
  no_integral.pitch_i_gain_per_s3 = 0.0;
  EXPECT_THROW((void)searchGains(no_integral, pitchStage(), {}), ConfigError);
}

}  // namespace
}  // namespace burrow::sysid
