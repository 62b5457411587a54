#pragma once
/// @file
/// Automatic tuning of the rolling controller against stated specifications, in the order of the
/// thesis's procedure (§3.5.2): pitch, velocity, heading, position; each stage changes only its
/// own loop's gains, with the earlier stages' results in place (the velocity loop commands the
/// pitch loop, so the pitch loop comes first). Each stage minimises, with a derivative-free local
/// optimiser from nlopt (Nelder-Mead on the logarithms of the gains, bounded), the cost
///   J = sum over its tests of ITAE + violation_weight * sum of relative spec excesses,
///     + regularisation * |log gains - log start gains|^2,
/// where an excess is max(0, metric / limit - 1) (a run that does not settle counts its settling
/// time as twice its duration, one that tips over costs failure_cost); the last term keeps gains
/// the tests do not determine where they were. Deterministic: the same start, specs and options
/// give the same gains.

#include <cstdint>
#include <string>
#include <vector>

#include "burrow/control/rolling_controller.hpp"
#include "burrow/sysid/step_tests.hpp"

namespace burrow::sysid {

/// Limits a step response must meet (a limit <= 0 or infinite is not checked).
struct StepSpec {
  double max_rise_time_s{0.0};         ///< 10-90 % rise [s]
  double max_overshoot{0.0};           ///< fraction of the step
  double max_settling_time_s{0.0};     ///< 2 % band [s]
  double max_steady_state_error{0.0};  ///< units of the response
  double max_late_rms_error{0.0};      ///< StepResult::late_rms_error, units of the response
};

/// A test and the spec it must meet.
struct SpecifiedTest {
  StepTest test;
  StepSpec spec;
};

/// How far `result` is from `spec`: the sum of the relative excesses (0 = met). A run that did
/// not complete or whose metrics are invalid gives `failure_cost`.
[[nodiscard]] double specExcess(const StepResult& result, const StepSpec& spec,
                                double failure_cost = 100.0);

/// One stage of the procedure: its loop (which gains it tunes) and its tests with their specs.
struct TuningStage {
  StepTestKind kind{StepTestKind::Pitch};
  std::vector<SpecifiedTest> tests;
};

/// The hand-tuned rolling gains the search starts from (the thesis: "gains of the previous
/// rollocopter can be used for the initial estimates"): position 1.0, yaw 16 / 8, velocity 2.0 /
/// 1.0, pitch 64 / 16 / 16. The defaults of RollingControllerParams are what the search finds
/// from here with defaultStages() and GainSearchOptions{} (to five significant digits).
[[nodiscard]] control::RollingControllerParams handTunedRollingGains();

/// The specifications of docs/vehicle.md ("System identification") over tuningProcedure():
/// - pitch (+-0.2 rad): rise <= 0.25 s, overshoot <= 10 %, settling <= 0.6 s, error <= 0.004 rad;
/// - velocity (0.5 m/s): rise <= 0.8 s, overshoot <= 10 %, settling <= 1.5 s, error <= 0.01 m/s;
/// - heading (0.3 rad): flat: rise <= 0.8 s, overshoot <= 10 %, settling <= 1.5 s, error <=
///   0.006 rad; dirt: rise <= 1.0 s, overshoot <= 15 %, error and late RMS <= 0.015 rad;
///   gravel: rise <= 1.2 s, overshoot <= 25 %, error and late RMS <= 0.02 rad (the bumps keep
///   shaking the heading, so the 2 % band is not asked for);
/// - position (0.5, 1, 2 m): overshoot <= 5 %, settling <= 6 s, error <= 0.01 m (rise not
///   checked: the speed limit sets it for the long steps).
[[nodiscard]] std::vector<TuningStage> defaultStages();

/// Names of the gains a stage tunes (RollingControllerParams fields; the pitch integral is tuned
/// as the ratio pitch_i / (pitch_p pitch_d) so the Routh-Hurwitz bound is a box bound).
[[nodiscard]] std::vector<std::string> stageGainNames(StepTestKind kind);

/// Options of searchGains.
struct GainSearchOptions {
  int max_evaluations_per_stage{120};  ///< cost evaluations per stage, >= 1
  /// Each gain stays within [start / range_factor, start * range_factor], > 1.
  double range_factor{4.0};
  double initial_log_step{0.4};   ///< Nelder-Mead's initial simplex size in log-gain, > 0
  double violation_weight{10.0};  ///< >= 0
  double failure_cost{100.0};     ///< cost of a test that tips over or has no metrics, > 0
  double regularisation{0.01};    ///< weight of the squared log-gain change, >= 0
  StepTestSetup setup{};

  /// @throws ConfigError naming the field and the value.
  void validate() const;
};

/// Outcome of one stage.
struct StageResult {
  StepTestKind kind{StepTestKind::Pitch};
  std::vector<StepSpec> specs;  ///< per test, as the stage's tests
  std::vector<std::string> gain_names;
  /// Gain values at the start of the stage (the start gains of this loop; the earlier stages'
  /// found gains are in place for the inner loops).
  std::vector<double> after;  ///< found
  std::vector<double> before;
  double cost_before{0.0};  ///< J at the start of the stage (no regularisation)
  double cost_after{0.0};   ///< J with the found gains, regularisation included
  bool met_before{false};   ///< every test of the stage met the spec
  bool met_after{false};
  int evaluations{0};
  std::string optimiser_status;  ///< nlopt's return code, spelled out
  std::vector<StepResult> results_before;
  std::vector<StepResult> results_after;
};

/// The whole search.
struct GainSearchResult {
  control::RollingControllerParams start;
  control::RollingControllerParams found;
  std::vector<StageResult> stages;
};

/// The cost J of `results` against the stage's specs (see the file comment) without the
/// regularisation: results[i] belongs to stage.tests[i].
[[nodiscard]] double stageCost(const std::vector<StepResult>& results, const TuningStage& stage,
                               const GainSearchOptions& options);

/// The tests of `stage`, in order.
[[nodiscard]] std::vector<StepTest> testsOf(const TuningStage& stage);

/// Tunes `start` stage by stage. A stage keeps the start values when nothing better is found.
/// @throws ConfigError if `start`, `stages` or `options` is invalid.
[[nodiscard]] GainSearchResult searchGains(const control::RollingControllerParams& start,
                                           const std::vector<TuningStage>& stages,
                                           const GainSearchOptions& options = {});

}  // namespace burrow::sysid
