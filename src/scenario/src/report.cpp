#include "burrow/scenario/report.hpp"

#include <cairo.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "batch_json.hpp"
#include "burrow/scenario/batch.hpp"
#include "burrow/scenario/report_assets.hpp"
#include "html_text.hpp"

namespace burrow::scenario {
namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

using detail::fixed;
using detail::htmlEscape;

std::string pad(const std::string& s, std::size_t w, bool right = false) {
  if (s.size() >= w) {
    return s;
  }
  return right ? std::string(w - s.size(), ' ') + s : s + std::string(w - s.size(), ' ');
}

std::string fileSafe(const std::string& id) {
  std::string s = id;
  for (char& c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) {
      c = '_';
    }
  }
  return s;
}

// --- drawing ---------------------------------------------------------------------------------

/// 5 x 7 pixel glyphs (bit 4 is the left column) for the legends and scale bars of the PNGs:
/// cairo's toy text API would pull in fontconfig's global caches.
const std::array<std::uint8_t, 7>* glyph(char c) {
  static const std::map<char, std::array<std::uint8_t, 7>> font = {
      {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
      {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
      {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
      {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
      {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
      {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
      {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
      {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
      {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
      {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
      {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
      {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
      {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
      {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
      {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
      {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
      {'a', {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F}},
      {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E}},
      {'c', {0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E}},
      {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
      {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
      {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
      {'g', {0x00, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
      {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
      {'i', {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E}},
      {'j', {0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0C}},
      {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}},
      {'l', {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}},
      {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
      {'o', {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E}},
      {'p', {0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10}},
      {'q', {0x00, 0x00, 0x0D, 0x13, 0x0F, 0x01, 0x01}},
      {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
      {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
      {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
      {'u', {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D}},
      {'v', {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04}},
      {'w', {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A}},
      {'x', {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
      {'y', {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
      {'z', {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F}},
  };
  const auto it = font.find(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return it == font.end() ? nullptr : &it->second;
}

constexpr double kGlyphPx = 1.0;  // pixel size of one font dot
constexpr double kGlyphAdvance = 6.0 * kGlyphPx;

double textWidth(std::string_view text) { return static_cast<double>(text.size()) * kGlyphAdvance; }

/// Draws `text` with its top-left corner at (x, y) in the current source colour.
void drawText(cairo_t* cr, double x, double y, std::string_view text) {
  for (const char ch : text) {
    if (const auto* g = glyph(ch)) {
      for (int row = 0; row < 7; ++row) {
        for (int col = 0; col < 5; ++col) {
          if (((*g)[row] >> (4 - col)) & 1U) {
            cairo_rectangle(cr, x + col * kGlyphPx, y + row * kGlyphPx, kGlyphPx, kGlyphPx);
          }
        }
      }
    }
    x += kGlyphAdvance;
  }
  cairo_fill(cr);
}

/// Maps world coordinates (a, b) of a view onto the image, b up; the legend strip lies below
/// `height`.
struct View {
  double a0, b0, scale;
  int width, height;
  [[nodiscard]] double u(double a) const { return 20.0 + (a - a0) * scale; }
  [[nodiscard]] double v(double b) const { return height - 20.0 - (b - b0) * scale; }
};

constexpr int kLegendHeight = 40;  // [px] below the map

View makeView(double a_min, double a_max, double b_min, double b_max, int width_px) {
  const double span_a = std::max(a_max - a_min, 1.0);
  const double span_b = std::max(b_max - b_min, 1.0);
  const double scale = (width_px - 40.0) / span_a;
  const int height = std::clamp(static_cast<int>(span_b * scale + 40.0), 120, 4 * width_px);
  return {a_min, b_min, std::min(scale, (height - 40.0) / span_b), width_px, height};
}

void setModeColour(cairo_t* cr, MobilityMode mode) {
  if (mode == MobilityMode::Ground) {
    cairo_set_source_rgb(cr, 0.10, 0.35, 0.85);
  } else {
    cairo_set_source_rgb(cr, 0.95, 0.50, 0.05);
  }
}

enum class Marker { GroundLine, AirLine, Start, Success, Collided, Stuck, Timeout, Wall, Floor };

/// Draws the symbol of `m` centred at (x, y), as on the map.
void drawMarker(cairo_t* cr, Marker m, double x, double y) {
  switch (m) {
    case Marker::GroundLine:
    case Marker::AirLine:
      setModeColour(cr, m == Marker::GroundLine ? MobilityMode::Ground : MobilityMode::Aerial);
      cairo_set_line_width(cr, 2.0);
      cairo_move_to(cr, x - 8, y);
      cairo_line_to(cr, x + 8, y);
      cairo_stroke(cr);
      break;
    case Marker::Start:
      cairo_set_source_rgb(cr, 0.1, 0.6, 0.1);
      cairo_arc(cr, x, y, 5.0, 0, 2 * M_PI);
      cairo_fill(cr);
      break;
    case Marker::Success:
      cairo_set_source_rgba(cr, 0.2, 0.8, 0.2, 0.25);
      cairo_rectangle(cr, x - 8, y - 6, 16, 12);
      cairo_fill(cr);
      break;
    case Marker::Collided:
      cairo_set_line_width(cr, 3.0);
      cairo_set_source_rgb(cr, 0.85, 0.0, 0.0);
      cairo_move_to(cr, x - 6, y - 6);
      cairo_line_to(cr, x + 6, y + 6);
      cairo_move_to(cr, x - 6, y + 6);
      cairo_line_to(cr, x + 6, y - 6);
      cairo_stroke(cr);
      break;
    case Marker::Stuck:
      cairo_set_line_width(cr, 3.0);
      cairo_set_source_rgb(cr, 0.75, 0.0, 0.75);
      cairo_arc(cr, x, y, 6.0, 0, 2 * M_PI);
      cairo_stroke(cr);
      break;
    case Marker::Timeout:
      cairo_set_line_width(cr, 3.0);
      cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
      cairo_rectangle(cr, x - 6, y - 6, 12, 12);
      cairo_stroke(cr);
      break;
    case Marker::Wall:
      cairo_set_line_width(cr, 1.0);
      cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
      cairo_move_to(cr, x - 8, y);
      cairo_line_to(cr, x + 8, y);
      cairo_stroke(cr);
      break;
    case Marker::Floor:
      cairo_set_line_width(cr, 2.0);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      cairo_move_to(cr, x - 8, y);
      cairo_line_to(cr, x + 8, y);
      cairo_stroke(cr);
      break;
  }
}

/// A round length for a scale bar of about `target_px` pixels at `scale` px/m [m].
double niceLength(double scale, double target_px) {
  const double want = target_px / std::max(scale, 1e-9);
  double best = 0.1;
  for (const double base : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    for (const double f : {1.0, 2.0, 5.0}) {
      if (base * f <= want) {
        best = base * f;
      }
    }
  }
  return best;
}

std::string metres(double m) {
  std::ostringstream s;
  s << m << " m";
  return s.str();
}

/// Legend and scale bar in the strip below the map (white background, a title first).
void drawLegend(cairo_t* cr, const View& view, std::string_view title,
                const std::vector<std::pair<Marker, std::string>>& items) {
  const double y0 = view.height;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, 0, y0, view.width, kLegendHeight);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, 0, y0 + 0.5);
  cairo_line_to(cr, view.width, y0 + 0.5);
  cairo_stroke(cr);
  // Scale bar at the right of the first row.
  const double len_m = niceLength(view.scale, 0.15 * view.width);
  const double len_px = len_m * view.scale;
  const std::string label = metres(len_m);
  const double bx1 = view.width - 14.0 - textWidth(label) - 6.0;
  const double bx0 = bx1 - len_px;
  const double by = y0 + 12.0;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, bx0, by - 4);
  cairo_line_to(cr, bx0, by);
  cairo_line_to(cr, bx1, by);
  cairo_line_to(cr, bx1, by - 4);
  cairo_stroke(cr);
  drawText(cr, bx1 + 6.0, by - 6.0, label);
  // Title, then the items, flowing over two rows.
  double x = 8.0;
  double y = y0 + 12.0;
  cairo_set_source_rgb(cr, 0, 0, 0);
  drawText(cr, x, y - 3.0, title);
  x += textWidth(title) + 14.0;
  for (const auto& [marker, text] : items) {
    const double w = 20.0 + textWidth(text) + 12.0;
    const double limit = y < y0 + 20.0 ? bx0 - 10.0 : view.width - 8.0;
    if (x + w > limit && x > 8.0) {
      x = 8.0;
      y += 16.0;
    }
    drawMarker(cr, marker, x + 8.0, y + 0.5);
    cairo_set_source_rgb(cr, 0, 0, 0);
    drawText(cr, x + 20.0, y - 3.0, text);
    x += w;
  }
}

void drawTrajectory(cairo_t* cr, const View& view, const RunResult& run, int a_axis, int b_axis) {
  cairo_set_line_width(cr, 2.0);
  for (std::size_t i = 1; i < run.trajectory.size(); ++i) {
    const auto& p = run.trajectory[i - 1];
    const auto& q = run.trajectory[i];
    setModeColour(cr, q.mode);
    cairo_move_to(cr, view.u(p.position[a_axis]), view.v(p.position[b_axis]));
    cairo_line_to(cr, view.u(q.position[a_axis]), view.v(q.position[b_axis]));
    cairo_stroke(cr);
  }
  if (!run.trajectory.empty()) {
    const auto& s = run.trajectory.front();
    drawMarker(cr, Marker::Start, view.u(s.position[a_axis]), view.v(s.position[b_axis]));
  }
  if (run.event_position) {
    const Vec3& e = *run.event_position;
    const double x = view.u(e[a_axis]);
    const double y = view.v(e[b_axis]);
    switch (run.status) {
      case Status::Collided:
        drawMarker(cr, Marker::Collided, x, y);
        break;
      case Status::Stuck:
        drawMarker(cr, Marker::Stuck, x, y);
        break;
      case Status::Timeout:
        drawMarker(cr, Marker::Timeout, x, y);
        break;
      default:
        cairo_set_source_rgb(cr, 0.1, 0.6, 0.1);
        cairo_arc(cr, x, y, 6.0, 0, 2 * M_PI);
        cairo_fill(cr);
    }
  }
}

std::vector<std::pair<Marker, std::string>> trajectoryLegend(const RunResult& run) {
  std::vector<std::pair<Marker, std::string>> items = {
      {Marker::GroundLine, "ground"}, {Marker::AirLine, "air"}, {Marker::Start, "start, end"}};
  switch (run.status) {
    case Status::Collided:
      items.emplace_back(Marker::Collided, "collision");
      break;
    case Status::Stuck:
      items.emplace_back(Marker::Stuck, "stuck");
      break;
    case Status::Timeout:
      items.emplace_back(Marker::Timeout, "timeout");
      break;
    default:
      break;
  }
  return items;
}

void writePng(cairo_surface_t* surface, const std::filesystem::path& png) {
  const cairo_status_t st = cairo_surface_write_to_png(surface, png.string().c_str());
  cairo_surface_destroy(surface);
  if (st != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + png.string() + ": " + cairo_status_to_string(st));
  }
}

/// Explored volume [m^3] against simulated time [s] of an exploration run (issue 19).
void writeVolumePlot(const ExplorationResult& x, const std::filesystem::path& png) {
  constexpr int kW = 420;
  constexpr int kH = 260;
  constexpr double kL = 56.0;
  constexpr double kR = 12.0;
  constexpr double kT = 24.0;
  constexpr double kB = 34.0;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, kW, kH);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  double t_max = 1.0;
  double v_max = 1.0;
  for (const auto& [t, v] : x.volume_over_time) {
    t_max = std::max(t_max, t);
    v_max = std::max(v_max, v);
  }
  const auto px = [&](double t) { return kL + (kW - kL - kR) * t / t_max; };
  const auto py = [&](double v) { return kH - kB - (kH - kT - kB) * v / v_max; };
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, kL, kT);
  cairo_line_to(cr, kL, kH - kB);
  cairo_line_to(cr, kW - kR, kH - kB);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11.0);
  const auto label = [&](double x0, double y0, const std::string& text) {
    cairo_move_to(cr, x0, y0);
    cairo_show_text(cr, text.c_str());
  };
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.0f", v_max);
  label(4, kT + 4, buf);
  label(4, kH - kB, "0");
  std::snprintf(buf, sizeof buf, "%.0f s", t_max);
  label(kW - kR - 40, kH - 8, buf);
  label(kL, kH - 8, "0");
  std::snprintf(buf, sizeof buf, "known volume [m^3]: %.0f, centre line seen %.0f %%, %s",
                x.known_volume_m3, 100.0 * x.seen_share, x.outcome.c_str());
  label(kL, 15, buf);
  cairo_set_source_rgb(cr, 0.1, 0.4, 0.8);
  cairo_set_line_width(cr, 2.0);
  bool first = true;
  for (const auto& [t, v] : x.volume_over_time) {
    if (first) {
      cairo_move_to(cr, px(t), py(v));
      first = false;
    } else {
      cairo_line_to(cr, px(t), py(v));
    }
  }
  cairo_stroke(cr);
  cairo_destroy(cr);
  writePng(surface, png);
}

Eigen::AlignedBox3d runBounds(const RunResult& run) {
  Eigen::AlignedBox3d box;
  if (run.environment && !run.environment->mesh.empty()) {
    const auto b = run.environment->mesh.bounds();
    box.extend(b.min().cast<double>());
    box.extend(b.max().cast<double>());
  }
  for (const auto& s : run.trajectory) {
    box.extend(s.position);
  }
  if (box.isEmpty()) {
    box.extend(Vec3(-1, -1, 0));
    box.extend(Vec3(1, 1, 1));
  }
  return box;
}

View topView(const RunResult& run, int width_px) {
  const auto box = runBounds(run);
  return makeView(box.min().x(), box.max().x(), box.min().y(), box.max().y(), width_px);
}

View sideView(const RunResult& run, int width_px) {
  const auto box = runBounds(run);
  return makeView(box.min().x(), box.max().x(), std::min(box.min().z(), 0.0) - 0.2,
                  box.max().z() + 0.2, width_px);
}

}  // namespace

void writeTopView(const RunResult& run, const std::filesystem::path& png, int width_px) {
  const View view = topView(run, width_px);
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, view.width, view.height + kLegendHeight);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  auto legend = trajectoryLegend(run);
  if (run.environment) {
    const auto& env = *run.environment;
    legend.emplace(legend.begin(), Marker::Wall, "walls");
    legend.emplace_back(Marker::Success, "success region");
    // Success region.
    cairo_set_source_rgba(cr, 0.2, 0.8, 0.2, 0.25);
    cairo_rectangle(cr, view.u(env.success.min.x()), view.v(env.success.max.y()),
                    (env.success.max.x() - env.success.min.x()) * view.scale,
                    (env.success.max.y() - env.success.min.y()) * view.scale);
    cairo_fill(cr);
    // Dust.
    for (const auto& d : env.dust) {
      cairo_set_source_rgba(cr, 0.6, 0.45, 0.2, 0.2);
      cairo_arc(cr, view.u(d.center.x()), view.v(d.center.y()), d.radius_m * view.scale, 0,
                2 * M_PI);
      cairo_fill(cr);
    }
    // Walls and obstacle sides: triangles that are not floor or ceiling, projected on x-y.
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    cairo_set_line_width(cr, 1.0);
    const auto& m = env.mesh;
    for (const auto& t : m.triangles) {
      const Vec3f& a = m.vertices[t[0]];
      const Vec3f& b = m.vertices[t[1]];
      const Vec3f& c = m.vertices[t[2]];
      const Vec3f n = (b - a).cross(c - a);
      const float len = n.norm();
      if (len <= 0.0F) {
        continue;
      }
      if (std::abs(n.z()) / len > 0.7F) {
        // Horizontal: only obstacle tops/bottoms are drawn (not the floor and ceiling quads).
        const float z = a.z();
        if (z < 0.02F || z > static_cast<float>(env.ceiling_height_m) - 0.02F) {
          continue;
        }
        cairo_set_source_rgba(cr, 0.45, 0.45, 0.45, 0.35);
      } else {
        cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
      }
      cairo_move_to(cr, view.u(a.x()), view.v(a.y()));
      cairo_line_to(cr, view.u(b.x()), view.v(b.y()));
      cairo_line_to(cr, view.u(c.x()), view.v(c.y()));
      cairo_close_path(cr);
      cairo_stroke(cr);
    }
  }
  drawTrajectory(cr, view, run, 0, 1);
  drawLegend(cr, view, "top view (x-y)", legend);
  cairo_destroy(cr);
  writePng(surface, png);
}

void writeSideView(const RunResult& run, const std::filesystem::path& png, int width_px) {
  const auto box = runBounds(run);
  const View view = sideView(run, width_px);
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, view.width, view.height + kLegendHeight);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  auto legend = trajectoryLegend(run);
  if (run.environment) {
    legend.emplace(legend.begin(), Marker::Floor, "floor, ceiling");
    legend.emplace(legend.begin() + 1, Marker::Wall, "obstacles");
    const auto& env = *run.environment;
    const auto& m = env.mesh;
    // Obstacles and walls across the path: triangles whose normal is not along y, projected on x-z.
    cairo_set_line_width(cr, 1.0);
    for (const auto& t : m.triangles) {
      const Vec3f& a = m.vertices[t[0]];
      const Vec3f& b = m.vertices[t[1]];
      const Vec3f& c = m.vertices[t[2]];
      const Vec3f n = (b - a).cross(c - a);
      const float len = n.norm();
      if (len <= 0.0F || std::abs(n.y()) / len > 0.7F) {
        continue;
      }
      cairo_set_source_rgba(cr, 0.3, 0.3, 0.3, 0.5);
      cairo_move_to(cr, view.u(a.x()), view.v(a.z()));
      cairo_line_to(cr, view.u(b.x()), view.v(b.z()));
      cairo_line_to(cr, view.u(c.x()), view.v(c.z()));
      cairo_close_path(cr);
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, 2.0);
    for (const double z : {0.0, env.ceiling_height_m}) {
      cairo_move_to(cr, view.u(box.min().x()), view.v(z));
      cairo_line_to(cr, view.u(box.max().x()), view.v(z));
      cairo_stroke(cr);
    }
  }
  drawTrajectory(cr, view, run, 0, 2);
  drawLegend(cr, view, "side view (x-z)", legend);
  cairo_destroy(cr);
  writePng(surface, png);
}

std::string formatTable(const SuiteResult& result) {
  std::ostringstream s;
  std::size_t name_w = 11;
  for (const auto& r : result.runs) {
    name_w = std::max(name_w, r.name.size());
  }
  s << pad("environment", name_w) << "  " << pad("mode", 6) << "  " << pad("status", 24) << "  "
    << pad("t_event[s]", 10, true) << "  " << pad("dist[m]", 8, true) << "  "
    << pad("energy[J]", 10, true) << "  " << pad("min_clr[m]", 10, true) << "  "
    << pad("RTF", 7, true) << "\n";
  std::map<Status, int> counts;
  int met = 0;
  for (const auto& r : result.runs) {
    ++counts[r.status];
    met += r.met() ? 1 : 0;
    std::string status(toString(r.status));
    if (!r.met()) {
      status += " (want " + std::string(toString(r.expected)) + ")";
    }
    s << pad(r.name, name_w) << "  " << pad(std::string(toString(r.mode)), 6) << "  "
      << pad(status, 24) << "  " << pad(fixed(r.event_time_s, 1), 10, true) << "  "
      << pad(fixed(r.distance_m, 1), 8, true) << "  " << pad(fixed(r.energy_j, 0), 10, true) << "  "
      << pad(fixed(r.min_clearance_m, 2), 10, true) << "  "
      << pad(fixed(r.real_time_factor, 0), 7, true) << "\n";
  }
  s << met << "/" << result.runs.size() << " met their expected status;";
  for (const auto& [status, n] : counts) {
    s << " " << toString(status) << " " << n << ";";
  }
  double sim = 0.0;
  double cpu = 0.0;
  for (const auto& r : result.runs) {
    sim += r.sim_time_s;
    cpu += r.cpu_time_s;
  }
  s << " wall time " << fixed(result.wall_time_s, 1) << " s on " << result.jobs << " thread(s); "
    << fixed(sim, 0) << " s simulated, real-time factor per core (CPU time) "
    << fixed(cpu > 0.0 ? sim / cpu : 0.0, 0) << "x\n";
  return s.str();
}

std::string resultsJson(const SuiteResult& result, const Suite& suite) {
  json doc;
  doc["suite"] = suite.name;
  doc["file"] = suite.file.string();
  doc["seed"] = suite.seed;
  doc["wall_time_s"] = number(result.wall_time_s);
  doc["jobs"] = result.jobs;
  doc["all_met"] = result.allMet();
  json counts = json::object();
  for (const auto& r : result.runs) {
    const std::string key(toString(r.status));
    counts[key] = counts.value(key, 0) + 1;
  }
  doc["counts"] = counts;
  detail::writeBatchJson(doc, result);
  json records = json::array();
  for (const auto& r : result.runs) {
    json j;
    j["name"] = r.name;
    j["mode"] = std::string(toString(r.mode));
    j["id"] = r.id;
    j["planner"] = r.planner;
    j["status"] = std::string(toString(r.status));
    j["expected"] = std::string(toString(r.expected));
    j["met"] = r.met();
    j["event_time_s"] = number(r.event_time_s);
    j["sim_time_s"] = number(r.sim_time_s);
    j["wall_time_s"] = number(r.wall_time_s);
    j["distance_m"] = number(r.distance_m);
    j["energy_j"] = number(r.energy_j);
    j["min_clearance_m"] = number(r.min_clearance_m);
    j["real_time_factor"] = number(r.real_time_factor);
    j["cpu_time_s"] = number(r.cpu_time_s);
    j["cpu_real_time_factor"] = number(r.cpu_time_s > 0.0 ? r.sim_time_s / r.cpu_time_s : 0.0);
    j["aerial_time_s"] = number(r.aerial_time_s);
    j["planner_cycles"] = r.planner_cycles;
    j["stuck_cycles"] = r.stuck_cycles;
    j["waiting_cycles"] = r.waiting_cycles;
    if (r.mode == RunMode::Hybrid) {
      j["take_offs"] = r.take_offs;
      j["landings"] = r.landings;
      j["replans"] = r.replans;
    }
    if (r.optimal_path_m) {
      j["optimal_path_m"] = number(*r.optimal_path_m);
      j["optimal_time_s"] = number(r.optimal_time_s);
      j["barn_metric"] = number(r.barn_metric);
    }
    j["reason"] = r.reason;
    if (r.exploration) {  // exploration runs (issue 19)
      const ExplorationResult& x = *r.exploration;
      json v = json::array();
      for (const auto& [t, m3] : x.volume_over_time) {
        v.push_back({number(t), number(m3)});
      }
      j["exploration"] = {{"strategy", x.strategy},
                          {"outcome", x.outcome},
                          {"return_reason", x.return_reason},
                          {"returned", x.returned},
                          {"capacity_j", number(x.capacity_j)},
                          {"energy_left_j", number(x.energy_left_j)},
                          {"known_volume_m3", number(x.known_volume_m3)},
                          {"centreline_m", number(x.centreline_m)},
                          {"reachable_centreline_m", number(x.reachable_centreline_m)},
                          {"seen_centreline_m", number(x.seen_centreline_m)},
                          {"seen_share", number(x.seen_share)},
                          {"transitions", x.transitions},
                          {"abandoned_goals", x.abandoned_goals},
                          {"transition_log", x.transition_log},
                          {"volume_over_time", std::move(v)}};
    }
    if (r.estimation) {  // `estimation: ekf` runs (issue 18)
      const EstimationResult& e = *r.estimation;
      j["estimation"] = {{"position_error_rms_m", number(e.position_error_rms_m)},
                         {"position_error_max_m", number(e.position_error_max_m)},
                         {"velocity_error_rms_mps", number(e.velocity_error_rms_mps)},
                         {"velocity_error_max_mps", number(e.velocity_error_max_mps)},
                         {"yaw_error_rms_rad", number(e.yaw_error_rms_rad)},
                         {"samples", e.samples},
                         {"vio_accepted", e.vio_accepted},
                         {"vio_gated", e.vio_gated},
                         {"encoder_accepted", e.encoder_accepted},
                         {"encoder_gated", e.encoder_gated},
                         {"resets", e.resets},
                         {"localisation_lost_s", number(e.localisation_lost_s)}};
    }
    if (r.environment) {
      j["min_width_m"] = number(r.environment->min_width_m);
      if (r.environment->obstacle_count > 0) {
        j["obstacles_per_m2"] = number(r.environment->obstacles_per_m2);
        j["obstacle_count"] = r.environment->obstacle_count;
      }
      const auto& reg = r.environment->success;
      j["success_region"] = {{"min", {reg.min.x(), reg.min.y()}},
                             {"max", {reg.max.x(), reg.max.y()}}};
    }
    if (!r.trajectory.empty()) {
      const Vec3& p0 = r.trajectory.front().position;
      j["start_position"] = {p0.x(), p0.y(), p0.z()};
    }
    if (r.event_position) {
      j["event_position"] = {number(r.event_position->x()), number(r.event_position->y()),
                             number(r.event_position->z())};
    } else {
      j["event_position"] = nullptr;
    }
    if (result.batch) {
      detail::writeRunBatchJson(j, r);
    }
    records.push_back(std::move(j));
  }
  doc["results"] = std::move(records);
  return doc.dump(2) + "\n";
}

namespace {

// --- the replay data -----------------------------------------------------------------------

void putBytes(std::string& out, const void* data, std::size_t n) {
  out.append(static_cast<const char*>(data), n);
}

template <typename T>
void putLe(std::string& out, T v) {
  // Little endian, as the browser's typed arrays read it on every platform burrow runs on.
  static_assert(std::is_integral_v<T>);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<char>((static_cast<std::make_unsigned_t<T>>(v) >> (8 * i)) & 0xFFU));
  }
}

std::int32_t millimetres(double v) {
  const double q = std::round(v * 1000.0);
  return std::isfinite(q) && std::abs(q) < 2.0e9 ? static_cast<std::int32_t>(q)
                                                 : std::numeric_limits<std::int32_t>::min();
}

/// The binary layout report.js decodes (docs/report.md), before compression: for N cycles,
/// P primitives and C cloud cells, int32[N] x (t [ms], x, y, z [mm], each delta coded),
/// int32[N] x (target x, y, z, goal x, y, z [mm], INT32_MIN: none), int16[N] x (yaw [1e-4 rad],
/// selected), uint16[N] x (reason, primitive count, cloud count), int16[2 C] cloud cells,
/// uint8[N] x (mode, status, flags, service), int8[6 P] samples, uint8[P] classes.
std::string encodeReplay(const RunReplay& r) {
  const auto& cy = r.cycles;
  const std::size_t n = cy.size();
  std::string out;
  out.reserve(n * 60 + r.primitive_samples.size() + r.primitive_classes.size() +
              2 * r.cloud_cells.size());
  const auto deltaColumn = [&](auto get) {
    std::int32_t last = 0;
    for (const auto& c : cy) {
      const std::int32_t q = millimetres(get(c));
      putLe(out, static_cast<std::int32_t>(static_cast<std::uint32_t>(q) -
                                           static_cast<std::uint32_t>(last)));
      last = q;
    }
  };
  deltaColumn([](const RunReplay::Cycle& c) { return static_cast<double>(c.t); });
  deltaColumn([](const RunReplay::Cycle& c) { return static_cast<double>(c.x); });
  deltaColumn([](const RunReplay::Cycle& c) { return static_cast<double>(c.y); });
  deltaColumn([](const RunReplay::Cycle& c) { return static_cast<double>(c.z); });
  for (int a = 0; a < 3; ++a) {
    for (const auto& c : cy) {
      putLe(out, millimetres(c.target[a]));
    }
  }
  for (int a = 0; a < 3; ++a) {
    for (const auto& c : cy) {
      putLe(out, millimetres(c.goal[a]));
    }
  }
  for (const auto& c : cy) {
    double yaw = std::remainder(static_cast<double>(c.yaw), 2.0 * M_PI);
    if (!std::isfinite(yaw)) {
      yaw = 0.0;
    }
    putLe(out, static_cast<std::int16_t>(std::clamp(std::round(yaw * 1e4), -32767.0, 32767.0)));
  }
  for (const auto& c : cy) {
    putLe(out, c.selected);
  }
  for (const auto& c : cy) {
    putLe(out, c.reason);
  }
  for (std::size_t i = 0; i < n; ++i) {
    putLe(out, static_cast<std::uint16_t>(std::min<std::uint32_t>(
                   r.primitive_begin[i + 1] - r.primitive_begin[i], 65535U)));
  }
  for (std::size_t i = 0; i < n; ++i) {
    putLe(out, static_cast<std::uint16_t>(
                   std::min<std::uint32_t>(r.cloud_begin[i + 1] - r.cloud_begin[i], 65535U)));
  }
  for (const std::int16_t cell : r.cloud_cells) {
    putLe(out, cell);
  }
  for (const auto& c : cy) {
    out.push_back(static_cast<char>(c.mode));
  }
  for (const auto& c : cy) {
    out.push_back(static_cast<char>(c.status));
  }
  for (const auto& c : cy) {
    out.push_back(static_cast<char>(c.flags));
  }
  for (const auto& c : cy) {
    out.push_back(static_cast<char>(c.service));
  }
  putBytes(out, r.primitive_samples.data(), r.primitive_samples.size());
  putBytes(out, r.primitive_classes.data(), r.primitive_classes.size());
  return out;
}

/// zlib (RFC 1950) stream of `data`, as the browser's DecompressionStream("deflate") reads it.
std::string deflate(const std::string& data) {
  uLongf size = compressBound(static_cast<uLong>(data.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                reinterpret_cast<const Bytef*>(data.data()), static_cast<uLong>(data.size()),
                Z_DEFAULT_COMPRESSION) != Z_OK) {
    throw std::runtime_error("compressing the replay data failed");
  }
  out.resize(size);
  return out;
}

std::string base64(const std::string& data) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < data.size(); i += 3) {
    std::uint32_t v = static_cast<std::uint8_t>(data[i]) << 16U;
    if (i + 1 < data.size())
      v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(data[i + 1])) << 8U;
    if (i + 2 < data.size()) v |= static_cast<std::uint8_t>(data[i + 2]);
    out += kAlphabet[(v >> 18U) & 63U];
    out += kAlphabet[(v >> 12U) & 63U];
    out += i + 1 < data.size() ? kAlphabet[(v >> 6U) & 63U] : '=';
    out += i + 2 < data.size() ? kAlphabet[v & 63U] : '=';
  }
  return out;
}

// --- the summary -----------------------------------------------------------------------------

/// Environment family: the name without trailing numeric parts ("corridor_0.8" -> "corridor",
/// "curve_r2" -> "curve", "cave_051" -> "cave").
std::string family(const std::string& name) {
  static const std::regex tail(R"((_r?[0-9][0-9.]*)+$)");
  std::string f = std::regex_replace(name, tail, "");
  return f.empty() ? name : f;
}

/// Success per family (rows) and mode (columns) as an SVG grid of cells coloured from red
/// (none reached the end) to green (all did), with "successful / runs" in each.
std::string summaryChart(const SuiteResult& result) {
  std::vector<std::string> families;
  std::map<std::pair<std::string, RunMode>, std::pair<int, int>> cells;  // (successful, runs)
  std::set<RunMode> modes;
  for (const auto& r : result.runs) {
    if (r.status == Status::NotTesting) {
      continue;
    }
    const std::string f = family(r.name);
    if (std::find(families.begin(), families.end(), f) == families.end()) {
      families.push_back(f);
    }
    modes.insert(r.mode);
    auto& c = cells[{f, r.mode}];
    c.first += r.status == Status::Successful ? 1 : 0;
    c.second += 1;
  }
  const int label_w = 150;
  const int cell_w = 64;
  const int cell_h = 18;
  const int width = label_w + cell_w * static_cast<int>(modes.size()) + 180;
  const int height = std::max(22 + cell_h * static_cast<int>(families.size()) + 8, 84);
  std::ostringstream s;
  s << "<svg class=\"chart\" width=\"" << width << "\" height=\"" << height
    << "\" role=\"img\" aria-label=\"success per environment family and mode\">"
    << "<style>text{font:12px sans-serif}</style>";
  int col = 0;
  for (const RunMode m : modes) {
    s << "<text x=\"" << label_w + col * cell_w + cell_w / 2
      << "\" y=\"14\" text-anchor=\"middle\">" << toString(m) << "</text>";
    ++col;
  }
  for (std::size_t row = 0; row < families.size(); ++row) {
    const int y = 22 + static_cast<int>(row) * cell_h;
    s << "<text x=\"" << label_w - 6 << "\" y=\"" << y + 13 << "\" text-anchor=\"end\">"
      << htmlEscape(families[row]) << "</text>";
    col = 0;
    for (const RunMode m : modes) {
      const auto it = cells.find({families[row], m});
      const int x = label_w + col * cell_w;
      if (it != cells.end()) {
        const double f = static_cast<double>(it->second.first) / it->second.second;
        const int red = static_cast<int>(std::lround(230 - 130 * f));
        const int green = static_cast<int>(std::lround(110 + 100 * f));
        s << "<rect x=\"" << x + 1 << "\" y=\"" << y + 1 << "\" width=\"" << cell_w - 2
          << "\" height=\"" << cell_h - 2 << "\" fill=\"rgb(" << red << "," << green << ",110)\"/>"
          << "<text x=\"" << x + cell_w / 2 << "\" y=\"" << y + 13 << "\" text-anchor=\"middle\">"
          << it->second.first << "/" << it->second.second << "</text>";
      }
      ++col;
    }
  }
  const int lx = label_w + cell_w * static_cast<int>(modes.size()) + 16;
  s << "<rect x=\"" << lx << "\" y=\"23\" width=\"14\" height=\"14\" fill=\"rgb(100,210,110)\"/>"
    << "<text x=\"" << lx + 20 << "\" y=\"35\">all successful</text>"
    << "<rect x=\"" << lx << "\" y=\"43\" width=\"14\" height=\"14\" fill=\"rgb(230,110,110)\"/>"
    << "<text x=\"" << lx + 20 << "\" y=\"55\">none successful</text>"
    << "<text x=\"" << lx << "\" y=\"75\">cell: successful / runs</text></svg>\n";
  return s.str();
}

json viewJson(const View& v) {
  return {{"a0", v.a0}, {"b0", v.b0}, {"s", v.scale}, {"w", v.width}, {"h", v.height}};
}

double bodyRadius(const Suite& suite, const std::string& name) {
  for (const auto& e : suite.environments) {
    if (e.name == name) {
      return e.vehicle.body.radius_m;
    }
  }
  return 0.25;
}

}  // namespace

void writeReport(const SuiteResult& result, const Suite& suite, const std::filesystem::path& dir,
                 const ReportOptions& options) {
  std::filesystem::create_directories(dir / "img");
  if (options.results_json) {
    std::ofstream f(dir / "results.json");
    f << resultsJson(result, suite);
    if (!f) {
      throw std::runtime_error("cannot write " + (dir / "results.json").string());
    }
  }
  // Failures first: the runs that missed their expected status, then the other unsuccessful ones.
  std::vector<std::size_t> order(result.runs.size());
  std::iota(order.begin(), order.end(), 0);
  const auto rank = [&](std::size_t i) {
    const RunResult& r = result.runs[i];
    return !r.met() ? 0 : r.status != Status::Successful && r.status != Status::NotTesting ? 1 : 2;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });

  std::vector<std::size_t> meta_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    meta_index[order[k]] = k;
  }

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>burrow sim: "
       << htmlEscape(suite.name) << "</title>\n<style>" << kReportCss << "</style></head><body>\n";
  html << "<h1>burrow sim: " << htmlEscape(suite.name) << "</h1>\n<p>"
       << htmlEscape(suite.file.string()) << ", seed " << suite.seed << ", wall time "
       << fixed(result.wall_time_s, 1) << " s on " << result.jobs << " thread(s). "
       << (result.allMet() ? "Every environment met its expected status."
                           : "Some environments did not meet their expected status.")
       << "</p>\n<h2>Summary</h2>\n"
       << summaryChart(result);
  html << "<h3>Failures</h3>\n";
  bool any_failure = false;
  for (const std::size_t i : order) {
    const RunResult& r = result.runs[i];
    if (rank(i) == 2) {
      break;
    }
    if (!any_failure) {
      html << "<ul class=\"failures\">\n";
      any_failure = true;
    }
    html << "<li class=\"" << (r.met() ? "expected" : "unmet") << "\"><a href=\"#" << fileSafe(r.id)
         << "\" data-run=\"" << meta_index[i] << "\">" << htmlEscape(r.id) << "</a>: <b>"
         << toString(r.status) << "</b>"
         << (r.met() ? " (expected)" : " (expected " + std::string(toString(r.expected)) + ")")
         << " at t = " << fixed(r.event_time_s, 1) << " s: " << htmlEscape(r.reason) << "</li>\n";
  }
  html << (any_failure ? "</ul>\n" : "<p>None: every run reached its success region.</p>\n");
  html << "<h2>Runs</h2>\n<table><tr><th>environment</th><th>mode</th><th>planner</th><th>status</"
          "th><th>expected</th><th>event time [s]</th><th>distance [m]</th><th>energy [J]</th>"
          "<th>min clearance [m]</th><th>real-time factor</th></tr>\n";
  for (const std::size_t i : order) {
    const RunResult& r = result.runs[i];
    html << "<tr class=\"" << (r.met() ? "ok" : "bad") << "\"><td class=\"l\"><a href=\"#"
         << fileSafe(r.id) << "\" data-run=\"" << meta_index[i] << "\">" << htmlEscape(r.name)
         << "</a></td><td class=\"l\">" << toString(r.mode) << "</td><td class=\"l\">"
         << htmlEscape(r.planner) << "</td><td class=\"l\">" << toString(r.status)
         << "</td><td class=\"l\">" << toString(r.expected) << "</td><td>"
         << fixed(r.event_time_s, 1) << "</td><td>" << fixed(r.distance_m, 1) << "</td><td>"
         << fixed(r.energy_j, 0) << "</td><td>" << fixed(r.min_clearance_m, 2) << "</td><td>"
         << fixed(r.real_time_factor, 0) << "</td></tr>\n";
  }
  html << "</table>\n" << batchStatisticsHtml(result) << kReportViewerHtml;

  json meta = json::array();
  std::ostringstream data;
  for (const std::size_t i : order) {
    const RunResult& r = result.runs[i];
    const std::string base = fileSafe(r.id);
    html << "<section class=\"run\"><h2 id=\"" << base << "\">" << htmlEscape(r.id) << ": "
         << toString(r.status) << "</h2>\n<p>" << htmlEscape(r.reason) << "</p>\n";
    json m;
    m["id"] = r.id;
    m["mode"] = std::string(toString(r.mode));
    m["status"] = std::string(toString(r.status));
    m["expected"] = std::string(toString(r.expected));
    m["reason"] = r.reason;
    m["event_time_s"] = number(r.event_time_s);
    if (r.status == Status::NotTesting || !r.environment) {
      html << "</section>\n";
      meta.push_back(std::move(m));
      continue;
    }
    // The run's views and replay, as DIR/replay/<run>.json too: `burrow merge` (no trajectory,
    // no environment mesh, draw_images false) takes them from the shard outputs it copies.
    const std::filesystem::path side_file = dir / "replay" / (base + ".json");
    std::string encoded;
    if (options.draw_images) {
      writeTopView(r, dir / "img" / (base + "_top.png"));
      writeSideView(r, dir / "img" / (base + "_side.png"));
      if (r.exploration) {
        writeVolumePlot(*r.exploration, dir / "img" / (base + "_volume.png"));
      }
      m["img"] = base;
      m["top"] = viewJson(topView(r, 900));
      m["side"] = viewJson(sideView(r, 900));
      m["radius_m"] = bodyRadius(suite, r.name);
      if (r.replay && !r.replay->cycles.empty()) {
        const RunReplay& rp = *r.replay;
        m["n"] = rp.cycles.size();
        m["p"] = rp.primitive_classes.size();
        m["c"] = rp.cloud_cells.size() / 2;
        m["reasons"] = rp.reasons;
        encoded = base64(deflate(encodeReplay(rp)));
      }
      std::filesystem::create_directories(side_file.parent_path());
      std::ofstream sf(side_file);
      sf << json{{"meta", m}, {"data", encoded}}.dump() << "\n";
      if (!sf) {
        throw std::runtime_error("cannot write " + side_file.string());
      }
    } else if (std::ifstream sf(side_file); sf) {
      try {
        const json side = json::parse(sf);
        m = side.at("meta");
        encoded = side.at("data").get<std::string>();
      } catch (const json::exception& e) {
        throw std::runtime_error(side_file.string() + ": not a run's replay file (" + e.what() +
                                 ")");
      }
    } else {
      m["img"] = base;
    }
    if (!encoded.empty()) {
      m["data"] = meta.size();
      data << "<script type=\"text/plain\" id=\"burrow-data-" << meta.size() << "\">" << encoded
           << "</script>\n";
      html << "<div class=\"replay-slot\" data-run=\"" << meta.size()
           << "\"><button class=\"replay-open\">replay this run</button></div>\n";
    }
    html << "<img loading=\"lazy\" src=\"img/" << base
         << "_top.png\" alt=\"top view\"> <img loading=\"lazy\" src=\"img/" << base
         << "_side.png\" alt=\"side view\">";
    if (r.exploration) {
      html << " <img loading=\"lazy\" src=\"img/" << base
           << "_volume.png\" alt=\"explored volume against time\">";
    }
    html << "\n</section>\n";
    meta.push_back(std::move(m));
  }
  // "</" cannot end the script early: nlohmann escapes no slash, so break "</" by hand.
  std::string meta_text = meta.dump();
  for (std::size_t p = meta_text.find("</"); p != std::string::npos; p = meta_text.find("</", p)) {
    meta_text.replace(p, 2, "<\\/");
  }
  html << "<script type=\"application/json\" id=\"burrow-meta\">" << meta_text << "</script>\n"
       << data.str() << "<script>" << kReportJs << "</script>\n</body></html>\n";
  std::ofstream f(dir / "index.html");
  f << html.str();
  if (!f) {
    throw std::runtime_error("cannot write " + (dir / "index.html").string());
  }
}

}  // namespace burrow::scenario
