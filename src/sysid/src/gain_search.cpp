#include "burrow/sysid/gain_search.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "burrow/core/error.hpp"
#include "burrow/core/validation.hpp"

namespace burrow::sysid {
namespace {

using control::RollingControllerParams;

/// A tuned variable: read from / written to the gains, tuned as its logarithm.
struct Variable {
  std::string name;
  std::function<double(const RollingControllerParams&)> get;
  std::function<void(RollingControllerParams&, double)> set;
  double upper_cap{std::numeric_limits<double>::infinity()};
};

std::vector<Variable> variables(StepTestKind kind) {
  using P = RollingControllerParams;
  const auto field = [](std::string name, double P::*member) {
    return Variable{std::move(name), [member](const P& p) { return p.*member; },
                    [member](P& p, double v) { p.*member = v; }};
  };
  switch (kind) {
    case StepTestKind::Pitch: {
      Variable ratio{"pitch_i_ratio",
                     [](const P& p) {
                       return p.pitch_i_gain_per_s3 /
                              (p.pitch_p_gain_per_s2 * p.pitch_d_gain_per_s);
                     },
                     [](P& p, double v) {
                       p.pitch_i_gain_per_s3 = v * p.pitch_p_gain_per_s2 * p.pitch_d_gain_per_s;
                     },
                     0.9};
      // The ratio is applied after p and d (set in this order).
      return {field("pitch_p_gain_per_s2", &P::pitch_p_gain_per_s2),
              field("pitch_d_gain_per_s", &P::pitch_d_gain_per_s), ratio};
    }
    case StepTestKind::Velocity:
      return {field("velocity_gain_per_s", &P::velocity_gain_per_s),
              field("velocity_i_gain_per_s2", &P::velocity_i_gain_per_s2)};
    case StepTestKind::Heading:
      return {field("yaw_p_gain_per_s2", &P::yaw_p_gain_per_s2),
              field("yaw_d_gain_per_s", &P::yaw_d_gain_per_s)};
    case StepTestKind::Position:
      return {field("position_gain_per_s", &P::position_gain_per_s)};
  }
  return {};
}

double relativeExcess(double value, double limit) {
  if (!(limit > 0.0) || !std::isfinite(limit)) {
    return 0.0;
  }
  return std::max(0.0, value / limit - 1.0);
}

struct Problem {
  const TuningStage* stage{nullptr};
  const GainSearchOptions* options{nullptr};
  std::vector<Variable> vars;
  RollingControllerParams base;
  std::vector<double> x0;  ///< log-gains at the start
  int evaluations{0};
  double best_cost{std::numeric_limits<double>::infinity()};
  std::vector<double> best_x;

  [[nodiscard]] RollingControllerParams apply(const double* x) const {
    RollingControllerParams p = base;
    for (std::size_t i = 0; i < vars.size(); ++i) {
      vars[i].set(p, std::exp(x[i]));
    }
    return p;
  }

  double cost(const double* x) {
    ++evaluations;
    double j = 0.0;
    try {
      const RollingControllerParams p = apply(x);
      j = stageCost(runStepTests(testsOf(*stage), p, options->setup), *stage, *options);
      for (std::size_t i = 0; i < vars.size(); ++i) {
        const double d = x[i] - x0[i];
        j += options->regularisation * d * d;
      }
    } catch (const ConfigError&) {
      j = options->failure_cost * static_cast<double>(stage->tests.size());
    }
    if (!std::isfinite(j)) {
      j = options->failure_cost * static_cast<double>(stage->tests.size());
    }
    if (j < best_cost) {
      best_cost = j;
      best_x.assign(x, x + vars.size());
    }
    return j;
  }
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free
  return static_cast<Problem*>(data)->cost(x);
}

bool met(const std::vector<StepResult>& results, const TuningStage& stage) {
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (specExcess(results[i], stage.tests[i].spec) != 0.0) {
      return false;
    }
  }
  return true;
}

}  // namespace

double specExcess(const StepResult& r, const StepSpec& spec, double failure_cost) {
  if (!r.completed || !r.metrics.valid) {
    return failure_cost;
  }
  const control::StepMetrics& m = r.metrics;
  const double settling =
      m.settled && std::isfinite(m.settling_time_s) ? m.settling_time_s : 2.0 * r.test.duration_s;
  const double rise = std::isfinite(m.rise_time_s) ? m.rise_time_s : 2.0 * r.test.duration_s;
  return relativeExcess(rise, spec.max_rise_time_s) +
         relativeExcess(m.overshoot, spec.max_overshoot) +
         relativeExcess(settling, spec.max_settling_time_s) +
         relativeExcess(m.steady_state_error, spec.max_steady_state_error) +
         relativeExcess(r.late_rms_error, spec.max_late_rms_error);
}

RollingControllerParams handTunedRollingGains() {
  RollingControllerParams p;
  p.position_gain_per_s = 1.0;
  p.yaw_p_gain_per_s2 = 16.0;
  p.yaw_d_gain_per_s = 8.0;
  p.velocity_gain_per_s = 2.0;
  p.velocity_i_gain_per_s2 = 1.0;
  p.pitch_p_gain_per_s2 = 64.0;
  p.pitch_d_gain_per_s = 16.0;
  p.pitch_i_gain_per_s3 = 16.0;
  return p;
}

std::vector<TuningStage> defaultStages() {
  const auto specFor = [](const StepTest& t) {
    switch (t.kind) {
      case StepTestKind::Pitch:
        return StepSpec{0.25, 0.10, 0.6, 0.004, 0.0};
      case StepTestKind::Velocity:
        return StepSpec{0.8, 0.10, 1.5, 0.01, 0.0};
      case StepTestKind::Heading:
        if (t.floor.name == "dirt") {
          return StepSpec{1.0, 0.15, 0.0, 0.015, 0.015};
        }
        if (t.floor.name == "gravel") {
          return StepSpec{1.2, 0.25, 0.0, 0.02, 0.02};
        }
        return StepSpec{0.8, 0.10, 1.5, 0.006, 0.0};
      case StepTestKind::Position:
        return StepSpec{0.0, 0.05, 6.0, 0.01, 0.0};
    }
    return StepSpec{};
  };
  std::vector<TuningStage> stages{{StepTestKind::Pitch, {}},
                                  {StepTestKind::Velocity, {}},
                                  {StepTestKind::Heading, {}},
                                  {StepTestKind::Position, {}}};
  for (const StepTest& t : tuningProcedure()) {
    for (TuningStage& s : stages) {
      if (s.kind == t.kind) {
        s.tests.push_back({t, specFor(t)});
      }
    }
  }
  return stages;
}

std::vector<StepTest> testsOf(const TuningStage& stage) {
  std::vector<StepTest> tests;
  for (const SpecifiedTest& t : stage.tests) {
    tests.push_back(t.test);
  }
  return tests;
}

std::vector<std::string> stageGainNames(StepTestKind kind) {
  std::vector<std::string> names;
  for (const Variable& v : variables(kind)) {
    names.push_back(v.name);
  }
  return names;
}

void GainSearchOptions::validate() const {
  constexpr std::string_view kPrefix = "GainSearchOptions";
  if (max_evaluations_per_stage < 1) {
    validation::fail(kPrefix, "max_evaluations_per_stage", ">= 1",
                     static_cast<double>(max_evaluations_per_stage));
  }
  if (!(range_factor > 1.0) || !std::isfinite(range_factor)) {
    validation::fail(kPrefix, "range_factor", "> 1 and finite", range_factor);
  }
  validation::requirePositive(kPrefix, "initial_log_step", initial_log_step);
  validation::requireNonNegative(kPrefix, "violation_weight", violation_weight);
  validation::requirePositive(kPrefix, "failure_cost", failure_cost);
  validation::requireNonNegative(kPrefix, "regularisation", regularisation);
  setup.validate();
}

double stageCost(const std::vector<StepResult>& results, const TuningStage& stage,
                 const GainSearchOptions& options) {
  double j = 0.0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const StepResult& r = results[i];
    if (!r.completed || !r.metrics.valid) {
      j += options.failure_cost;
      continue;
    }
    j += r.itae +
         options.violation_weight * specExcess(r, stage.tests[i].spec, options.failure_cost);
  }
  return j;
}

GainSearchResult searchGains(const RollingControllerParams& start,
                             const std::vector<TuningStage>& stages,
                             const GainSearchOptions& options) {
  start.validate("searchGains.start");
  options.validate();
  for (const TuningStage& s : stages) {
    if (s.tests.empty()) {
      throw ConfigError("searchGains: the " + std::string(toString(s.kind)) +
                        " stage has no tests");
    }
    for (const SpecifiedTest& t : s.tests) {
      t.test.validate();
      if (t.test.kind != s.kind) {
        throw ConfigError("searchGains: test " + t.test.name + " is not a " +
                          std::string(toString(s.kind)) + " test");
      }
    }
  }
  GainSearchResult out;
  out.start = start;
  RollingControllerParams current = start;
  for (const TuningStage& stage : stages) {
    Problem problem;
    problem.stage = &stage;
    problem.options = &options;
    problem.vars = variables(stage.kind);
    problem.base = current;
    const std::size_t n = problem.vars.size();
    std::vector<double> x(n);
    std::vector<double> lower(n);
    std::vector<double> upper(n);
    StageResult sr;
    sr.kind = stage.kind;
    for (const SpecifiedTest& t : stage.tests) {
      sr.specs.push_back(t.spec);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double v = problem.vars[i].get(current);
      if (!(v > 0.0)) {
        throw ConfigError("searchGains: " + problem.vars[i].name +
                          " must be > 0 at the start to be tuned (got " +
                          validation::formatValue(v) + ")");
      }
      sr.gain_names.push_back(problem.vars[i].name);
      sr.before.push_back(v);
      x[i] = std::log(v);
      lower[i] = x[i] - std::log(options.range_factor);
      upper[i] = std::min(x[i] + std::log(options.range_factor),
                          std::log(std::max(v, problem.vars[i].upper_cap)));
    }
    problem.x0 = x;
    const std::vector<StepTest> tests = testsOf(stage);
    sr.results_before = runStepTests(tests, current, options.setup);
    sr.cost_before = stageCost(sr.results_before, stage, options);
    sr.met_before = met(sr.results_before, stage);

    nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, static_cast<unsigned>(n));
    nlopt_set_lower_bounds(opt, lower.data());
    nlopt_set_upper_bounds(opt, upper.data());
    nlopt_set_min_objective(opt, objective, &problem);
    nlopt_set_maxeval(opt, options.max_evaluations_per_stage);
    nlopt_set_xtol_abs1(opt, 1e-3);
    nlopt_set_initial_step1(opt, options.initial_log_step);
    double f = 0.0;
    const nlopt_result status = nlopt_optimize(opt, x.data(), &f);
    nlopt_destroy(opt);
    sr.optimiser_status = nlopt_result_to_string(status);
    sr.evaluations = problem.evaluations;

    RollingControllerParams found = current;
    if (!problem.best_x.empty() && problem.best_cost < sr.cost_before) {
      found = problem.apply(problem.best_x.data());
    }
    for (const Variable& v : problem.vars) {
      sr.after.push_back(v.get(found));
    }
    sr.results_after = runStepTests(tests, found, options.setup);
    sr.cost_after = std::min(sr.cost_before, problem.best_cost);
    sr.met_after = met(sr.results_after, stage);
    current = found;
    out.stages.push_back(std::move(sr));
  }
  out.found = current;
  return out;
}

}  // namespace burrow::sysid
