// `burrow sysid --out DIR [--hover-log FILE | --simulated-hover-log] [--steps] [--search]`:
// system identification of thesis §3.5.2 (burrow::sysid). The thrust rating from a hover log
// (hover_log.png: command and altitude with the hover segments, the rating and its interval);
// the tuning procedure as simulated step tests in the thesis's order (step_<test>.png each);
// the gain search against the stated specs, stage by stage (the step plots then show the
// hand-tuned and the found gains). Writes DIR/report.md and DIR/report.json. Exit 0 when done
// (and, with --search, every stage meets its spec with the found gains), 1 when a stage does
// not, 2 on bad input.

#include <cairo.h>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "burrow/sysid/gain_search.hpp"
#include "burrow/sysid/hover_flight.hpp"
#include "burrow/sysid/hover_log.hpp"
#include "burrow/sysid/step_tests.hpp"
#include "burrow/sysid/thrust_rating.hpp"
#include "commands.hpp"
#include "option_checks.hpp"
#include "output_directory.hpp"

namespace burrow::apps {
namespace {

struct SysidOptions {
  std::string out;
  std::string hover_log;
  bool simulated_hover_log{false};
  sysid::HoverLogColumns columns;
  sysid::ThrustRatingOptions rating;
  bool steps{false};
  bool search{false};
  int max_evaluations{120};
};

struct Rgb {
  double r, g, b;
};
constexpr Rgb kBlack{0.0, 0.0, 0.0};
constexpr Rgb kBlue{0.1, 0.3, 0.85};
constexpr Rgb kOrange{0.9, 0.45, 0.0};
constexpr Rgb kGrey{0.55, 0.55, 0.55};

struct Line {
  const std::vector<double>* x;
  const std::vector<double>* y;
  Rgb colour;
  double width;
  bool dashed;
};

struct Axes {
  double x0, y0, w, h;
  double t_min, t_max, v_min, v_max;
  [[nodiscard]] double px(double t) const { return x0 + w * (t - t_min) / (t_max - t_min); }
  [[nodiscard]] double py(double v) const { return y0 + h - h * (v - v_min) / (v_max - v_min); }
};

void setColour(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

Axes makeAxes(double x0, double y0, double w, double h, const std::vector<Line>& lines,
              std::optional<std::pair<double, double>> force_y = std::nullopt) {
  Axes a{x0, y0, w, h, 0.0, 1.0, 0.0, 1.0};
  bool first = true;
  for (const Line& l : lines) {
    for (std::size_t i = 0; i < l.x->size(); ++i) {
      const double t = (*l.x)[i];
      const double v = (*l.y)[i];
      if (!std::isfinite(t) || !std::isfinite(v)) {
        continue;
      }
      if (first) {
        a.t_min = a.t_max = t;
        a.v_min = a.v_max = v;
        first = false;
      }
      a.t_min = std::min(a.t_min, t);
      a.t_max = std::max(a.t_max, t);
      a.v_min = std::min(a.v_min, v);
      a.v_max = std::max(a.v_max, v);
    }
  }
  if (force_y) {
    a.v_min = std::min(a.v_min, force_y->first);
    a.v_max = std::max(a.v_max, force_y->second);
  }
  const double span = a.v_max - a.v_min;
  const double pad = span > 0.0 ? 0.08 * span : 0.5;
  a.v_min -= pad;
  a.v_max += pad;
  if (!(a.t_max > a.t_min)) {
    a.t_max = a.t_min + 1.0;
  }
  return a;
}

void drawFrame(cairo_t* cr, const Axes& a, const std::string& label, const std::string& x_label) {
  cairo_set_font_size(cr, 11.0);
  cairo_set_line_width(cr, 1.0);
  for (int i = 0; i <= 4; ++i) {
    const double v = a.v_min + (a.v_max - a.v_min) * i / 4.0;
    setColour(cr, {0.85, 0.85, 0.85});
    cairo_move_to(cr, a.x0, a.py(v));
    cairo_line_to(cr, a.x0 + a.w, a.py(v));
    cairo_stroke(cr);
    setColour(cr, kBlack);
    cairo_move_to(cr, a.x0 - 52, a.py(v) + 4);
    cairo_show_text(cr, fmt::format("{:.3g}", v).c_str());
  }
  for (int i = 0; i <= 5; ++i) {
    const double t = a.t_min + (a.t_max - a.t_min) * i / 5.0;
    cairo_move_to(cr, a.px(t) - 8, a.y0 + a.h + 14);
    cairo_show_text(cr, fmt::format("{:.3g}", t).c_str());
  }
  cairo_move_to(cr, a.x0, a.y0 - 6);
  cairo_show_text(cr, label.c_str());
  cairo_move_to(cr, a.x0 + a.w / 2 - 20, a.y0 + a.h + 30);
  cairo_show_text(cr, x_label.c_str());
  cairo_rectangle(cr, a.x0, a.y0, a.w, a.h);
  cairo_stroke(cr);
}

void drawLines(cairo_t* cr, const Axes& a, const std::vector<Line>& lines) {
  cairo_save(cr);
  cairo_rectangle(cr, a.x0, a.y0, a.w, a.h);
  cairo_clip(cr);
  const double dash[] = {6.0, 4.0};
  for (const Line& l : lines) {
    setColour(cr, l.colour);
    cairo_set_line_width(cr, l.width);
    cairo_set_dash(cr, l.dashed ? dash : nullptr, l.dashed ? 2 : 0, 0.0);
    bool drawing = false;
    for (std::size_t i = 0; i < l.x->size(); ++i) {
      const double t = (*l.x)[i];
      const double v = (*l.y)[i];
      if (!std::isfinite(t) || !std::isfinite(v)) {
        drawing = false;
        continue;
      }
      if (drawing) {
        cairo_line_to(cr, a.px(t), a.py(v));
      } else {
        cairo_move_to(cr, a.px(t), a.py(v));
        drawing = true;
      }
    }
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_restore(cr);
}

void drawText(cairo_t* cr, double x, double y, const std::string& text, Rgb colour = kBlack,
              double size = 11.0) {
  setColour(cr, colour);
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, text.c_str());
}

struct Canvas {
  cairo_surface_t* surface;
  cairo_t* cr;
  Canvas(int w, int h)
      : surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h)), cr(cairo_create(surface)) {
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  ~Canvas() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  bool write(const std::string& path) {
    cairo_surface_flush(surface);
    return cairo_surface_write_to_png(surface, path.c_str()) == CAIRO_STATUS_SUCCESS;
  }
};

std::string metricsText(const sysid::StepResult& r) {
  if (!r.completed) {
    return "failed: " + r.failure;
  }
  const auto& m = r.metrics;
  return fmt::format("rise {:.3f} s, overshoot {:.1f} %, settling {}, ss error {:.4g}",
                     m.rise_time_s, 100.0 * m.overshoot,
                     m.settled ? fmt::format("{:.3f} s", m.settling_time_s) : "not settled",
                     m.steady_state_error);
}

std::string unitOf(sysid::StepTestKind kind) {
  switch (kind) {
    case sysid::StepTestKind::Pitch:
      return "pitch [rad]";
    case sysid::StepTestKind::Velocity:
      return "forward speed [m/s]";
    case sysid::StepTestKind::Heading:
      return "yaw [rad]";
    case sysid::StepTestKind::Position:
      return "position ahead [m]";
  }
  return "";
}

/// One step test; `after` (the found gains) drawn over `before` when given.
bool writeStepPng(const std::string& path, const sysid::StepResult& before,
                  const sysid::StepResult* after) {
  Canvas c(900, 460);
  const std::vector<double> t_set{0.0, before.test.duration_s};
  const std::vector<double> y_set{before.final, before.final};
  const double band = before.metrics.valid ? 0.02 * std::abs(before.final - before.initial) : 0.0;
  const std::vector<double> y_hi{before.final + band, before.final + band};
  const std::vector<double> y_lo{before.final - band, before.final - band};
  std::vector<Line> lines{{&t_set, &y_hi, {0.75, 0.75, 0.75}, 1.0, true},
                          {&t_set, &y_lo, {0.75, 0.75, 0.75}, 1.0, true},
                          {&t_set, &y_set, kBlack, 1.2, true},
                          {&before.time_s, &before.response, after ? kOrange : kBlue, 1.8, false}};
  if (after) {
    lines.push_back({&after->time_s, &after->response, kBlue, 1.8, false});
  }
  const Axes a = makeAxes(
      80, 60, 780, 300, lines,
      std::pair{std::min(before.initial, before.final), std::max(before.initial, before.final)});
  cairo_select_font_face(c.cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  drawText(c.cr, 80, 24,
           fmt::format("Step test {} ({}, {} floor, step {:g})", before.test.name,
                       sysid::toString(before.test.kind), before.test.floor.name, before.test.step),
           kBlack, 14.0);
  cairo_select_font_face(c.cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  drawFrame(c.cr, a, unitOf(before.test.kind), "time from the step [s]");
  drawLines(c.cr, a, lines);
  drawText(c.cr, 80, 410, (after ? "hand-tuned: " : "") + metricsText(before),
           after ? kOrange : kBlue);
  if (after) {
    drawText(c.cr, 80, 430, "found: " + metricsText(*after), kBlue);
  }
  drawText(c.cr, 80, 450, "dashed: setpoint and its 2 % band", kGrey);
  return c.write(path);
}

bool writeHoverPng(const std::string& path, const sysid::HoverLog& log,
                   const sysid::ThrustRatingEstimate* e) {
  Canvas c(1000, 620);
  std::vector<double> t;
  std::vector<double> u;
  std::vector<double> z;
  for (const auto& s : log.samples) {
    t.push_back(s.time_s);
    u.push_back(s.thrust_command);
    z.push_back(s.altitude_m);
  }
  cairo_select_font_face(c.cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  drawText(c.cr, 80, 24,
           e ? fmt::format("Thrust rating from {}: {:.4f} (95 % CI {:.4f} - {:.4f})", log.source,
                           e->thrust_rating, e->ci95_low, e->ci95_high)
             : fmt::format("Hover log {} (no hover found)", log.source),
           kBlack, 14.0);
  cairo_select_font_face(c.cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  std::vector<Line> top{{&t, &u, kBlue, 1.2, false}};
  std::vector<double> rt;
  std::vector<double> ru;
  if (e) {
    rt = {t.front(), t.back()};
    ru = {e->thrust_rating, e->thrust_rating};
    top.push_back({&rt, &ru, kOrange, 1.4, true});
  }
  const std::vector<Line> bottom{{&t, &z, kBlue, 1.2, false}};
  const Axes a = makeAxes(80, 60, 880, 220, top);
  Axes b = makeAxes(80, 340, 880, 220, bottom);
  b.t_min = a.t_min;
  b.t_max = a.t_max;
  if (e) {
    for (const Axes* ax : {&a, static_cast<const Axes*>(&b)}) {
      cairo_set_source_rgb(c.cr, 0.88, 0.95, 0.88);
      for (const auto& g : e->segments) {
        cairo_rectangle(c.cr, ax->px(g.start_s), ax->y0, ax->px(g.end_s) - ax->px(g.start_s),
                        ax->h);
        cairo_fill(c.cr);
      }
    }
  }
  drawFrame(c.cr, a, "thrust command [0, 1]", "");
  drawLines(c.cr, a, top);
  drawFrame(c.cr, b, "altitude [m]", "time [s]");
  drawLines(c.cr, b, bottom);
  drawText(c.cr, 80, 605, "green: hover segments used; dashed: the estimated thrust rating", kGrey);
  return c.write(path);
}

nlohmann::json metricsJson(const sysid::StepResult& r) {
  nlohmann::json j;
  j["test"] = r.test.name;
  j["kind"] = std::string(sysid::toString(r.test.kind));
  j["floor"] = r.test.floor.name;
  j["step"] = r.test.step;
  j["completed"] = r.completed;
  if (!r.completed) {
    j["failure"] = r.failure;
    return j;
  }
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  j["rise_time_s"] = num(r.metrics.rise_time_s);
  j["overshoot"] = num(r.metrics.overshoot);
  j["settling_time_s"] = num(r.metrics.settling_time_s);
  j["settled"] = r.metrics.settled;
  j["steady_state_error"] = num(r.metrics.steady_state_error);
  j["itae"] = num(r.itae);
  j["late_rms_error"] = num(r.late_rms_error);
  j["max_abs_pitch_rad"] = num(r.max_abs_pitch_rad);
  if (std::isfinite(r.distance_m)) {
    j["distance_m"] = r.distance_m;
  }
  return j;
}

std::string fmtOrDash(double v, const char* spec) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string("–");
}

std::string metricsRow(const std::string& label, const sysid::StepResult& r,
                       const std::string& verdict = "") {
  if (!r.completed) {
    return fmt::format("| {} | {} | failed: {} | | | | | | {} |\n", r.test.name, label, r.failure,
                       verdict);
  }
  const auto& m = r.metrics;
  return fmt::format("| {} | {} | {} s | {} % | {} | {} | {} | {} | {} |\n", r.test.name, label,
                     fmtOrDash(m.rise_time_s, "{:.3f}"), fmtOrDash(100.0 * m.overshoot, "{:.1f}"),
                     m.settled ? fmtOrDash(m.settling_time_s, "{:.3f}") + " s" : "not settled",
                     fmtOrDash(m.steady_state_error, "{:.4f}"),
                     fmtOrDash(r.late_rms_error, "{:.4f}"), fmtOrDash(r.itae, "{:.4f}"), verdict);
}

std::string specText(const sysid::StepSpec& s) {
  std::vector<std::string> parts;
  if (s.max_rise_time_s > 0.0) {
    parts.push_back(fmt::format("rise ≤ {:g} s", s.max_rise_time_s));
  }
  if (s.max_overshoot > 0.0) {
    parts.push_back(fmt::format("overshoot ≤ {:g} %", 100.0 * s.max_overshoot));
  }
  if (s.max_settling_time_s > 0.0) {
    parts.push_back(fmt::format("settling ≤ {:g} s", s.max_settling_time_s));
  }
  if (s.max_steady_state_error > 0.0) {
    parts.push_back(fmt::format("steady-state error ≤ {:g}", s.max_steady_state_error));
  }
  if (s.max_late_rms_error > 0.0) {
    parts.push_back(fmt::format("late RMS error ≤ {:g}", s.max_late_rms_error));
  }
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    out += (i ? ", " : "") + parts[i];
  }
  return out;
}

int runSysid(const SysidOptions& o) {
  if (o.hover_log.empty() && !o.simulated_hover_log && !o.steps && !o.search) {
    fmt::print(stderr,
               "burrow sysid: nothing to do: give --hover-log FILE, --simulated-hover-log, "
               "--steps or --search\n");
    return 2;
  }
  if (!o.hover_log.empty() && o.simulated_hover_log) {
    fmt::print(stderr, "burrow sysid: --hover-log and --simulated-hover-log exclude each other\n");
    return 2;
  }
  // The hover log is read before anything is written.
  std::optional<sysid::HoverLog> log;
  if (!o.hover_log.empty()) {
    auto parsed = sysid::readHoverLogCsv(o.hover_log, o.columns);
    if (!parsed) {
      fmt::print(stderr, "burrow sysid: --hover-log: {}\n", parsed.error());
      return 2;
    }
    log = std::move(*parsed);
  } else if (o.simulated_hover_log) {
    log = sysid::simulateHoverFlight();
  }
  if (auto ready = prepareOutputDirectory(o.out); !ready) {
    fmt::print(stderr, "burrow sysid: --out: {}\n", ready.error());
    return 2;
  }
  nlohmann::json report;
  std::string md = "# System identification (`burrow sysid`, thesis §3.5.2)\n\n";
  int code = 0;
  bool written = true;

  if (log) {
    if (o.simulated_hover_log) {
      std::ofstream csv(o.out + "/hover_log.csv");
      sysid::writeHoverLogCsv(csv, *log);
      written = written && static_cast<bool>(csv);
    }
    const auto e = sysid::estimateThrustRating(*log, o.rating);
    written = written && writeHoverPng(o.out + "/hover_log.png", *log, e ? &*e : nullptr);
    if (!e) {
      fmt::print(stderr, "burrow sysid: --hover-log: {}\n", e.error());
      std::ofstream(o.out + "/report.md") << md << "Thrust rating: " << e.error() << "\n";
      return 2;
    }
    nlohmann::json j;
    j["source"] = log->source;
    j["thrust_rating"] = e->thrust_rating;
    j["standard_error"] = e->standard_error;
    j["ci95"] = {e->ci95_low, e->ci95_high};
    j["command_std_dev"] = e->command_std_dev;
    j["hover_time_s"] = e->hover_time_s;
    j["blocks"] = e->blocks;
    for (const auto& g : e->segments) {
      j["segments"].push_back({{"start_s", g.start_s},
                               {"end_s", g.end_s},
                               {"mean_altitude_m", g.mean_altitude_m},
                               {"mean_thrust_command", g.mean_thrust_command},
                               {"mean_acceleration_mps2", g.mean_acceleration_mps2},
                               {"thrust_rating", g.thrust_rating}});
    }
    report["thrust_rating"] = j;
    md += fmt::format(
        "## Thrust rating\n\n{}: **{:.4f}** (standard error {:.4f}, 95 % interval {:.4f} – {:.4f}; "
        "{} hover segments, {:.1f} s, {} blocks of {:g} s; command spread {:.4f}). Set it as "
        "`vehicle.dynamics.thrust_rating`.\n\n| segment | from [s] | to [s] | altitude [m] | mean "
        "command | v̇_z [m/s²] | rating |\n|---|---|---|---|---|---|---|\n",
        log->source, e->thrust_rating, e->standard_error, e->ci95_low, e->ci95_high,
        e->segments.size(), e->hover_time_s, e->blocks, o.rating.block_s, e->command_std_dev);
    for (std::size_t i = 0; i < e->segments.size(); ++i) {
      const auto& g = e->segments[i];
      md += fmt::format("| {} | {:.2f} | {:.2f} | {:.3f} | {:.4f} | {:.4f} | {:.4f} |\n", i + 1,
                        g.start_s, g.end_s, g.mean_altitude_m, g.mean_thrust_command,
                        g.mean_acceleration_mps2, g.thrust_rating);
    }
    md += "\n![hover log](hover_log.png)\n\n";
    fmt::print("burrow sysid: thrust rating {:.4f} (95 % CI {:.4f} - {:.4f}) from {}\n",
               e->thrust_rating, e->ci95_low, e->ci95_high, log->source);
  }

  const control::RollingControllerParams defaults;
  const control::RollingControllerParams hand_tuned = sysid::handTunedRollingGains();
  if (o.steps && !o.search) {
    md +=
        "## Step tests (the default gains)\n\n| test | gains | rise | overshoot | settling (2 %) "
        "| steady-state error | late RMS error | ITAE | spec |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
    for (const sysid::TuningStage& stage : sysid::defaultStages()) {
      for (const sysid::SpecifiedTest& t : stage.tests) {
        const sysid::StepResult r = sysid::runStepTest(t.test, defaults);
        const bool met = sysid::specExcess(r, t.spec) == 0.0;
        md += metricsRow("default", r, met ? "met" : "not met");
        nlohmann::json j = metricsJson(r);
        j["spec_met"] = met;
        report["steps"].push_back(j);
        written = written && writeStepPng(o.out + "/step_" + t.test.name + ".png", r, nullptr);
        fmt::print("burrow sysid: {:<15} {}{}\n", t.test.name, metricsText(r),
                   met ? "" : " (spec not met)");
      }
    }
    md += "\n";
  }
  if (o.search) {
    sysid::GainSearchOptions so;
    so.max_evaluations_per_stage = o.max_evaluations;
    const std::vector<sysid::TuningStage> stages = sysid::defaultStages();
    const sysid::GainSearchResult r = sysid::searchGains(hand_tuned, stages, so);
    md += fmt::format(
        "## Gain search\n\nNelder-Mead (nlopt) on the log-gains, each within ×/÷ {:g} of its "
        "start, at most {} evaluations per stage; cost J = Σ ITAE + {:g} × Σ relative spec "
        "excesses + {:g} × |Δ log gains|². Stages in the thesis's order, each starting from the "
        "earlier stages' found gains.\n\n",
        so.range_factor, so.max_evaluations_per_stage, so.violation_weight, so.regularisation);
    md +=
        "| stage | specs | gains (start → found) | J | spec met | evaluations |\n"
        "|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < r.stages.size(); ++k) {
      const sysid::StageResult& s = r.stages[k];
      std::string gains;
      nlohmann::json js;
      js["stage"] = std::string(sysid::toString(s.kind));
      for (std::size_t i = 0; i < s.gain_names.size(); ++i) {
        gains += fmt::format("{}{} {:.4g} → {:.4g}", i ? ", " : "", s.gain_names[i], s.before[i],
                             s.after[i]);
        js["before"][s.gain_names[i]] = s.before[i];
        js["after"][s.gain_names[i]] = s.after[i];
      }
      std::string specs;
      for (std::size_t i = 0; i < stages[k].tests.size(); ++i) {
        specs += fmt::format("{}{}: {}", i ? "; " : "", stages[k].tests[i].test.name,
                             specText(stages[k].tests[i].spec));
        js["specs"][stages[k].tests[i].test.name] = specText(stages[k].tests[i].spec);
      }
      md += fmt::format("| {} | {} | {} | {:.4f} → {:.4f} | {} → {} | {} ({}) |\n",
                        sysid::toString(s.kind), specs, gains, s.cost_before, s.cost_after,
                        s.met_before ? "yes" : "no", s.met_after ? "yes" : "no", s.evaluations,
                        s.optimiser_status);
      js["cost_before"] = s.cost_before;
      js["cost_after"] = s.cost_after;
      js["met_before"] = s.met_before;
      js["met_after"] = s.met_after;
      js["evaluations"] = s.evaluations;
      js["optimiser_status"] = s.optimiser_status;
      report["search"].push_back(js);
      code = s.met_after ? code : 1;
    }
    // The whole procedure with all hand-tuned gains and with all found gains.
    std::string table =
        "\n### The procedure with the hand-tuned and the found gains\n\n| test | gains | rise | "
        "overshoot | settling (2 %) | steady-state error | late RMS error | ITAE | spec |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
    for (const sysid::TuningStage& stage : stages) {
      for (const sysid::SpecifiedTest& t : stage.tests) {
        const sysid::StepResult b = sysid::runStepTest(t.test, hand_tuned, so.setup);
        const sysid::StepResult a = sysid::runStepTest(t.test, r.found, so.setup);
        const auto verdict = [&](const sysid::StepResult& x) {
          return sysid::specExcess(x, t.spec) == 0.0 ? std::string("met") : std::string("not met");
        };
        table += metricsRow("hand-tuned", b, verdict(b)) + metricsRow("found", a, verdict(a));
        report["procedure"].push_back({{"hand_tuned", metricsJson(b)}, {"found", metricsJson(a)}});
        written = written && writeStepPng(o.out + "/step_" + b.test.name + ".png", b, &a);
        fmt::print("burrow sysid: {:<15} hand-tuned {}\n{:<29} found {}\n", b.test.name,
                   metricsText(b), "", metricsText(a));
      }
    }
    std::string sets;
    const auto& f = r.found;
    for (const auto& [name, value] : {std::pair{"position_gain_per_s", f.position_gain_per_s},
                                      {"yaw_p_gain_per_s2", f.yaw_p_gain_per_s2},
                                      {"yaw_d_gain_per_s", f.yaw_d_gain_per_s},
                                      {"velocity_gain_per_s", f.velocity_gain_per_s},
                                      {"velocity_i_gain_per_s2", f.velocity_i_gain_per_s2},
                                      {"pitch_p_gain_per_s2", f.pitch_p_gain_per_s2},
                                      {"pitch_d_gain_per_s", f.pitch_d_gain_per_s},
                                      {"pitch_i_gain_per_s3", f.pitch_i_gain_per_s3}}) {
      sets += fmt::format("--set vehicle.dynamics.rolling.{}={:.5g} ", name, value);
      report["found_gains"][name] = value;
    }
    md += table + "\nTo try the found gains in the simulator:\n\n```\n" + sets +
          "\n```\n\nPlots: `step_<test>.png` (orange: hand-tuned, blue: found).\n";
    std::ofstream(o.out + "/found_gains.txt") << sets << "\n";
  }
  std::ofstream(o.out + "/report.md") << md;
  std::ofstream json(o.out + "/report.json");
  json << report.dump(2) << "\n";
  if (!json || !written) {
    fmt::print(stderr, "burrow sysid: cannot write the results into {}\n", o.out);
    return 2;
  }
  fmt::print("burrow sysid: report in {}/report.md\n", o.out);
  return code;
}

}  // namespace

void registerSysidCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<SysidOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sysid",
      "System identification (thesis §3.5.2): the thrust rating from a hover log, the tuning "
      "procedure as simulated step tests, and a gain search against stated specs");
  cmd->add_option("--out", o->out, "output directory (report.md, report.json, PNGs)")
      ->required()
      ->check(nonEmpty());
  cmd->add_option("--hover-log", o->hover_log,
                  "hover log CSV: time, normalised thrust command, altitude [, vertical velocity]")
      ->check(nonEmpty());
  cmd->add_flag("--simulated-hover-log", o->simulated_hover_log,
                "use a simulated manual flight (thrust rating 0.63) as the hover log; written to "
                "DIR/hover_log.csv");
  cmd->add_option("--time-column", o->columns.time, "hover log: time column name")
      ->check(nonEmpty());
  cmd->add_option("--thrust-column", o->columns.thrust, "hover log: thrust command column name")
      ->check(nonEmpty());
  cmd->add_option("--altitude-column", o->columns.altitude, "hover log: altitude column name")
      ->check(nonEmpty());
  cmd->add_option("--vz-column", o->columns.vertical_velocity,
                  "hover log: vertical velocity column name (optional column)")
      ->check(nonEmpty());
  cmd->add_option("--time-scale", o->columns.time_scale,
                  "hover log: the time column times this is seconds (1e-9 for rostopic's %time)")
      ->check(positiveNumber());
  cmd->add_option("--max-vz", o->rating.max_vertical_speed_mps, "hover: |v_z| at most this [m/s]")
      ->check(numberInRange(1e-6, 10.0));
  cmd->add_option("--min-height", o->rating.min_height_m,
                  "hover: at least this above the log's lowest altitude [m]")
      ->check(numberInRange(0.0, 1000.0));
  cmd->add_option("--min-segment", o->rating.min_segment_s,
                  "hover: segments at least this long [s]")
      ->check(numberInRange(1e-3, 3600.0));
  cmd->add_flag("--steps", o->steps,
                "run the tuning procedure's step tests with the default rolling gains");
  cmd->add_flag("--search", o->search,
                "search the rolling gains stage by stage against the specs (also runs the steps)");
  cmd->add_option("--max-evaluations", o->max_evaluations, "gain search: evaluations per stage")
      ->check(integerInRange(1, 10000));
  cmd->callback([o, &action] { action = [o] { return runSysid(*o); }; });
}

}  // namespace burrow::apps
