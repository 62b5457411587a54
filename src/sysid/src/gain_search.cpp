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
                       return p.pitch_i_gain_per_s3 / (p.pitch_p_gain_per_s2 * p.pitch_d_gain_per_s);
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
      j = stageCost(runStepTests(stage->tests, p, options->setup), stage->spec, *options);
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

bool met(const std::vector<StepResult>& results, const StepSpec& spec) {
  return std::all_of(results.begin(), results.end(),
                     [&](const StepResult& r) { return specExcess(r, spec) == 0.0; });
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
         relativeExcess(m.steady_state_error, spec.max_steady_state_error);
}

std::vector<TuningStage> defaultStages() {
  std::vector<TuningStage> stages{
      {StepTestKind::Pitch, {0.25, 0.10, 0.6, 0.005}, {}},
      {StepTestKind::Velocity, {0.8, 0.10, 2.0, 0.01}, {}},
      {StepTestKind::Heading, {0.6, 0.10, 1.5, 0.01}, {}},
      {StepTestKind::Position, {0.0, 0.05, 8.0, 0.01}, {}},
  };
  for (const StepTest& t : tuningProcedure()) {
    for (TuningStage& s : stages) {
      if (s.kind == t.kind) {
        s.tests.push_back(t);
      }
    }
  }
  return stages;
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
  setup.validate();
}

double stageCost(const std::vector<StepResult>& results, const StepSpec& spec,
                 const GainSearchOptions& options) {
  double j = 0.0;
  for (const StepResult& r : results) {
    if (!r.completed || !r.metrics.valid) {
      j += options.failure_cost;
      continue;
    }
    j += r.itae + options.violation_weight * specExcess(r, spec, options.failure_cost);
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
    for (const StepTest& t : s.tests) {
      t.validate();
      if (t.kind != s.kind) {
        throw ConfigError("searchGains: test " + t.name + " is not a " +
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
    sr.spec = stage.spec;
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
    sr.results_before = runStepTests(stage.tests, current, options.setup);
    sr.cost_before = stageCost(sr.results_before, stage.spec, options);
    sr.met_before = met(sr.results_before, stage.spec);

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
    sr.results_after = runStepTests(stage.tests, found, options.setup);
    sr.cost_after = stageCost(sr.results_after, stage.spec, options);
    sr.met_after = met(sr.results_after, stage.spec);
    current = found;
    out.stages.push_back(std::move(sr));
  }
  out.found = current;
  return out;
}

}  // namespace burrow::sysid
