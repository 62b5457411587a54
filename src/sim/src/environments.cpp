#include "burrow/sim/environments.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"
#include "burrow/sim/world.hpp"
#include "layout.hpp"
#include "text.hpp"

namespace burrow::sim {

using detail::Layout;
using detail::uniform01;

namespace {

constexpr double kGridResolution = 0.05;     // [m] marching-squares grid
constexpr double kContourTolerance = 0.005;  // [m] collinear merge
constexpr double kStartOffset = 1.0;         // start distance from the closed end [m]

void require(bool ok, std::string_view structure, std::string_view field, double value,
             std::string_view rule) {
  if (!ok) {
    throw ConfigError(detail::format("{}.{} = {}: must be {}", structure, field, value, rule));
  }
}

Vec2 direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

/// A box around the last metres of a passage ending at `end` heading `dir`, clipped to the mesh.
Region endRegion(const TriangleMesh& mesh, const Vec2& end, const Vec2& dir, double width) {
  const Vec2 c = end - dir * kStartOffset;
  const double half = std::max(0.5 * width, 1.0);
  const Eigen::AlignedBox3f box = mesh.bounds();
  const Vec2 lo = box.min().head<2>().cast<double>();
  const Vec2 hi = box.max().head<2>().cast<double>();
  return Region{(c - Vec2(half, half)).cwiseMax(lo), (c + Vec2(half, half)).cwiseMin(hi),
                std::nullopt, std::nullopt};
}

Vec3 startAt(const Vec2& xy) { return {xy.x(), xy.y(), kStartHeight}; }

struct Sampled {
  std::vector<Vec2> points;
  std::vector<double> widths;
};

/// Samples y = amplitude sin(2 pi x / wavelength) for x in [0, length] every `step`.
Sampled sineCentreLine(double length, double amplitude, double wavelength, double width,
                       double step = 0.25) {
  Sampled s;
  const int n = std::max(2, static_cast<int>(std::ceil(length / step)) + 1);
  for (int k = 0; k < n; ++k) {
    const double x = length * k / (n - 1);
    s.points.emplace_back(x, amplitude * std::sin(2.0 * std::numbers::pi * x / wavelength));
    s.widths.push_back(width);
  }
  return s;
}

double sineHeading(double x, double amplitude, double wavelength) {
  const double k = 2.0 * std::numbers::pi / wavelength;
  return std::atan(amplitude * k * std::cos(k * x));
}

Vec2 sinePoint(double x, double amplitude, double wavelength) {
  return {x, amplitude * std::sin(2.0 * std::numbers::pi * x / wavelength)};
}

Environment finish(std::string name, const Layout& layout, const detail::WallOptions& walls,
                   const TriangleMesh& obstacles) {
  Environment env;
  env.name = std::move(name);
  env.ceiling_height_m = walls.height;
  env.min_headroom_m = walls.height;
  env.mesh = detail::extrudeWalls(layout.contours(kGridResolution, kContourTolerance), walls);
  Eigen::AlignedBox2d box = layout.bounds();
  const double margin = 0.5 + 2.0 * walls.roughness;
  box.min() -= Vec2(margin, margin);
  box.max() += Vec2(margin, margin);
  env.mesh.append(detail::enclosure(box, walls.height));
  env.mesh.append(obstacles);
  return env;
}

detail::WallOptions flatWalls(double height) {
  detail::WallOptions w;
  w.height = height;
  return w;
}

/// Fisher-Yates with the library-independent uniform01.
template <class T>
void shuffle(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(i));
    std::swap(v[i - 1], v[std::min(j, i - 1)]);
  }
}

}  // namespace

bool Region::contains(const Vec3& p) const {
  return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y() &&
         (!z_min || p.z() >= *z_min) && (!z_max || p.z() <= *z_max);
}

// --- validation -------------------------------------------------------------------------------

void CorridorParams::validate() const {
  require(width_m >= 0.5 && std::isfinite(width_m), "CorridorParams", "width_m", width_m, ">= 0.5");
  require(length_m >= 4.0 && length_m <= 1000.0, "CorridorParams", "length_m", length_m,
          "in [4, 1000]");
  require(height_m >= 1.5 && height_m <= 100.0, "CorridorParams", "height_m", height_m,
          "in [1.5, 100]");
}

void CornerParams::validate() const {
  require(angle_deg >= 10.0 && angle_deg <= 150.0, "CornerParams", "angle_deg", angle_deg,
          "in [10, 150]");
  require(width_m >= 0.5 && width_m <= 20.0, "CornerParams", "width_m", width_m, "in [0.5, 20]");
  require(leg1_m >= 3.0 && leg1_m <= 500.0, "CornerParams", "leg1_m", leg1_m, "in [3, 500]");
  require(leg2_m >= 3.0 && leg2_m <= 500.0, "CornerParams", "leg2_m", leg2_m, "in [3, 500]");
  require(height_m >= 1.5 && height_m <= 100.0, "CornerParams", "height_m", height_m,
          "in [1.5, 100]");
}

void CurveParams::validate() const {
  require(width_m >= 0.5 && width_m <= 20.0, "CurveParams", "width_m", width_m, "in [0.5, 20]");
  require(radius_m > 0.5 * width_m + 0.05 && radius_m <= 500.0, "CurveParams", "radius_m", radius_m,
          "> width_m / 2 + 0.05 and <= 500");
  require(sweep_deg >= 10.0 && sweep_deg <= 180.0, "CurveParams", "sweep_deg", sweep_deg,
          "in [10, 180]");
  require(lead_m >= 2.0 && lead_m <= 500.0, "CurveParams", "lead_m", lead_m, "in [2, 500]");
  require(height_m >= 1.5 && height_m <= 100.0, "CurveParams", "height_m", height_m,
          "in [1.5, 100]");
}

void SinusoidMazeParams::validate() const {
  const std::string_view s = "SinusoidMazeParams";
  require(length_m >= 20.0 && length_m <= 1000.0, s, "length_m", length_m, "in [20, 1000]");
  require(wavelength_m >= 4.0, s, "wavelength_m", wavelength_m, ">= 4");
  require(width_m >= 2.0 && width_m <= 20.0, s, "width_m", width_m, "in [2, 20]");
  require(amplitude_m >= 0.0, s, "amplitude_m", amplitude_m, ">= 0");
  const double k = 2.0 * std::numbers::pi / wavelength_m;
  require(amplitude_m * k * k * 0.5 * width_m < 0.8, s, "amplitude_m", amplitude_m,
          "small enough that the curvature radius exceeds width / 1.6");
  require(height_m >= 1.5 && height_m <= 100.0, s, "height_m", height_m, "in [1.5, 100]");
  require(doorway_width_m >= 0.8 && doorway_width_m <= width_m - 0.4, s, "doorway_width_m",
          doorway_width_m, ">= 0.8 and <= width_m - 0.4");
  require(narrow_width_m >= 0.8 && narrow_width_m < width_m, s, "narrow_width_m", narrow_width_m,
          ">= 0.8 and < width_m");
  require(narrow_length_m > 0.0 && narrow_length_m <= station_spacing_m, s, "narrow_length_m",
          narrow_length_m, "> 0 and <= station_spacing_m");
  require(pillar_radius_m > 0.0 && 0.5 * width_m - pillar_radius_m >= 0.9, s, "pillar_radius_m",
          pillar_radius_m, "> 0 and leave >= 0.9 m on each side");
  require(station_spacing_m >= 3.0, s, "station_spacing_m", station_spacing_m, ">= 3");
}

void VerticalSinusoidParams::validate() const {
  const std::string_view s = "VerticalSinusoidParams";
  require(length_m >= 10.0 && length_m <= 1000.0, s, "length_m", length_m, "in [10, 1000]");
  require(width_m >= 1.0 && width_m <= 20.0, s, "width_m", width_m, "in [1, 20]");
  require(height_m >= 2.0 && height_m <= 100.0, s, "height_m", height_m, "in [2, 100]");
  require(path_amplitude_m >= 0.0, s, "path_amplitude_m", path_amplitude_m, ">= 0");
  require(path_wavelength_m >= 4.0, s, "path_wavelength_m", path_wavelength_m, ">= 4");
  const double k = 2.0 * std::numbers::pi / path_wavelength_m;
  require(path_amplitude_m * k * k * (0.5 * width_m + 0.6) < 0.8, s, "path_amplitude_m",
          path_amplitude_m, "small enough for the obstacle boxes to fit the bends");
  require(obstacle_height_m > 0.0 && obstacle_height_m <= height_m - 0.8, s, "obstacle_height_m",
          obstacle_height_m, "> 0 and <= height_m - 0.8");
  require(obstacle_depth_m > 0.0 && obstacle_depth_m < spacing_m, s, "obstacle_depth_m",
          obstacle_depth_m, "> 0 and < spacing_m");
  require(spacing_m >= 2.0, s, "spacing_m", spacing_m, ">= 2");
}

void JunctionParams::validate() const {
  const std::string_view s = "JunctionParams";
  require(arm_angle_deg >= 15.0 && arm_angle_deg <= 80.0, s, "arm_angle_deg", arm_angle_deg,
          "in [15, 80]");
  require(width_m >= 0.8 && width_m <= 20.0, s, "width_m", width_m, "in [0.8, 20]");
  require(stem_m >= 3.0 && stem_m <= 500.0, s, "stem_m", stem_m, "in [3, 500]");
  require(arm_m >= 3.0 && arm_m <= 500.0, s, "arm_m", arm_m, "in [3, 500]");
  require(height_m >= 1.5 && height_m <= 100.0, s, "height_m", height_m, "in [1.5, 100]");
}

void MultiPathParams::validate() const {
  const std::string_view s = "MultiPathParams";
  require(entry_m >= 3.0 && entry_m <= 500.0, s, "entry_m", entry_m, "in [3, 500]");
  require(loop_length_m >= 6.0 && loop_length_m <= 500.0, s, "loop_length_m", loop_length_m,
          "in [6, 500]");
  require(wide_width_m >= 0.8, s, "wide_width_m", wide_width_m, ">= 0.8");
  require(medium_width_m >= 0.8, s, "medium_width_m", medium_width_m, ">= 0.8");
  require(narrow_width_m >= 0.8, s, "narrow_width_m", narrow_width_m, ">= 0.8");
  require(block_width_m >= 1.0, s, "block_width_m", block_width_m, ">= 1");
  require(width_m >= 0.8 && width_m <= 20.0, s, "width_m", width_m, "in [0.8, 20]");
  require(height_m >= 1.5 && height_m <= 100.0, s, "height_m", height_m, "in [1.5, 100]");
}

void RoughTunnelParams::validate() const {
  const std::string_view s = "RoughTunnelParams";
  require(length_m >= 10.0 && length_m <= 1000.0, s, "length_m", length_m, "in [10, 1000]");
  require(width_m >= 1.5 && width_m <= 20.0, s, "width_m", width_m, "in [1.5, 20]");
  require(height_m >= 1.5 && height_m <= 100.0, s, "height_m", height_m, "in [1.5, 100]");
  require(winding_amplitude_m >= 0.0, s, "winding_amplitude_m", winding_amplitude_m, ">= 0");
  require(winding_wavelength_m >= 4.0, s, "winding_wavelength_m", winding_wavelength_m, ">= 4");
  const double k = 2.0 * std::numbers::pi / winding_wavelength_m;
  require(winding_amplitude_m * k * k * 0.5 * width_m < 0.8, s, "winding_amplitude_m",
          winding_amplitude_m, "small enough that the curvature radius exceeds width / 1.6");
  require(roughness_m >= 0.0 && width_m - 4.0 * roughness_m >= 0.8, s, "roughness_m", roughness_m,
          ">= 0 and width_m - 4 * roughness_m >= 0.8");
  require(feature_size_m > 0.2, s, "feature_size_m", feature_size_m, "> 0.2");
  require(wall_resolution_m >= 0.05 && wall_resolution_m <= 1.0, s, "wall_resolution_m",
          wall_resolution_m, "in [0.05, 1]");
}

void DustyTunnelParams::validate() const {
  corridor.validate();
  require(clouds >= 0 && clouds <= 100, "DustyTunnelParams", "clouds", clouds, "in [0, 100]");
  require(cloud_radius_m > 0.0, "DustyTunnelParams", "cloud_radius_m", cloud_radius_m, "> 0");
  require(density >= 0.0 && std::isfinite(density), "DustyTunnelParams", "density", density,
          ">= 0");
}

void BarrierTunnelParams::validate() const {
  corridor.validate();
  const std::string_view s = "BarrierTunnelParams";
  require(barrier_x_m >= 2.0 && barrier_x_m <= corridor.length_m - 2.0, s, "barrier_x_m",
          barrier_x_m, "at least 2 m from both ends");
  require(barrier_height_m > 0.0 && corridor.height_m - barrier_height_m >= 0.8, s,
          "barrier_height_m", barrier_height_m, "> 0 and leave >= 0.8 m below the ceiling");
  require(barrier_thickness_m > 0.0 && barrier_thickness_m < 2.0, s, "barrier_thickness_m",
          barrier_thickness_m, "in (0, 2)");
}

// --- generators -------------------------------------------------------------------------------

Environment corridor(const CorridorParams& p) {
  p.validate();
  Layout layout;
  layout.addFreeRect({0.0, 0.0}, {p.length_m, 0.0}, p.width_m);
  Environment env =
      finish(detail::format("corridor_{}", p.width_m), layout, flatWalls(p.height_m), {});
  env.start_position = startAt({kStartOffset, 0.0});
  env.success = endRegion(env.mesh, {p.length_m, 0.0}, {1.0, 0.0}, p.width_m);
  env.min_width_m = p.width_m;
  return env;
}

Environment corner(const CornerParams& p) {
  p.validate();
  const double turn = deg2rad(p.angle_deg);
  const Vec2 p0(0.0, 0.0);
  const Vec2 p1(p.leg1_m, 0.0);
  const Vec2 p2 = p1 + p.leg2_m * direction(turn);
  Layout layout;
  layout.addFreePath({p0, p1, p2}, {p.width_m, p.width_m, p.width_m}, true);
  Environment env =
      finish(detail::format("corner_{}", p.angle_deg), layout, flatWalls(p.height_m), {});
  env.start_position = startAt({kStartOffset, 0.0});
  env.success = endRegion(env.mesh, p2, direction(turn), p.width_m);
  env.min_width_m = p.width_m;
  return env;
}

Environment curve(const CurveParams& p) {
  p.validate();
  const double sweep = deg2rad(p.sweep_deg);
  std::vector<Vec2> centre{{0.0, 0.0}, {p.lead_m, 0.0}};
  const Vec2 arc_centre(p.lead_m, p.radius_m);
  const double step = std::min(deg2rad(5.0), 0.2 / p.radius_m);
  const int n = std::max(2, static_cast<int>(std::ceil(sweep / step)));
  for (int k = 1; k <= n; ++k) {
    const double a = -0.5 * std::numbers::pi + sweep * k / n;
    centre.push_back(arc_centre + p.radius_m * direction(a));
  }
  const Vec2 end = centre.back() + p.lead_m * direction(sweep);
  centre.push_back(end);
  Layout layout;
  layout.addFreePath(centre, std::vector<double>(centre.size(), p.width_m), false);
  Environment env =
      finish(detail::format("curve_r{}", p.radius_m), layout, flatWalls(p.height_m), {});
  env.start_position = startAt({kStartOffset, 0.0});
  env.success = endRegion(env.mesh, end, direction(sweep), p.width_m);
  env.min_width_m = p.width_m;
  return env;
}

Environment sinusoidMaze(const SinusoidMazeParams& p) {
  p.validate();
  std::mt19937_64 rng(p.seed);
  enum class Kind { Doorway, Pillar, Narrow };
  std::vector<double> stations;
  for (double x = 6.0; x <= p.length_m - 5.0; x += p.station_spacing_m) {
    stations.push_back(x);
  }
  std::vector<Kind> kinds;
  while (kinds.size() < stations.size()) {
    std::vector<Kind> triple{Kind::Doorway, Kind::Pillar, Kind::Narrow};
    shuffle(triple, rng);
    kinds.insert(kinds.end(), triple.begin(), triple.end());
  }

  Sampled line = sineCentreLine(p.length_m, p.amplitude_m, p.wavelength_m, p.width_m);
  Layout layout;
  double min_width = p.width_m;
  // Narrow passages: the width drops to narrow_width over narrow_length, tapering over 1 m.
  for (std::size_t s = 0; s < stations.size(); ++s) {
    if (kinds[s] != Kind::Narrow) {
      continue;
    }
    min_width = std::min(min_width, p.narrow_width_m);
    for (std::size_t k = 0; k < line.points.size(); ++k) {
      const double dx = std::abs(line.points[k].x() - stations[s]) - 0.5 * p.narrow_length_m;
      const double blend = std::clamp(dx, 0.0, 1.0);
      line.widths[k] =
          std::min(line.widths[k], p.narrow_width_m + blend * (p.width_m - p.narrow_width_m));
    }
  }
  layout.addFreePath(line.points, line.widths, false);

  for (std::size_t s = 0; s < stations.size(); ++s) {
    const double x = stations[s];
    const Vec2 c = sinePoint(x, p.amplitude_m, p.wavelength_m);
    const Vec2 t = direction(sineHeading(x, p.amplitude_m, p.wavelength_m));
    const Vec2 n(-t.y(), t.x());
    const double u = uniform01(rng);
    if (kinds[s] == Kind::Doorway) {
      // A 0.2 m thick wall across the corridor with a gap of doorway_width.
      const double max_offset = 0.5 * (p.width_m - p.doorway_width_m) - 0.2;
      const double o = (2.0 * u - 1.0) * max_offset;
      const double reach = 0.5 * p.width_m + 1.0;
      layout.addSolidRect(c + n * (o + 0.5 * p.doorway_width_m), c + n * reach, 0.2);
      layout.addSolidRect(c + n * (o - 0.5 * p.doorway_width_m), c - n * reach, 0.2);
      min_width = std::min(min_width, p.doorway_width_m);
    } else if (kinds[s] == Kind::Pillar) {
      const double max_offset = std::min(0.3, 0.5 * p.width_m - p.pillar_radius_m - 0.9);
      const double o = (2.0 * u - 1.0) * max_offset;
      layout.addSolidDisc(c + n * o, p.pillar_radius_m);
      min_width = std::min(min_width, 0.5 * p.width_m - std::abs(o) - p.pillar_radius_m);
    }
  }

  Environment env = finish("sinusoid_maze", layout, flatWalls(p.height_m), {});
  const Vec2 start = sinePoint(kStartOffset, p.amplitude_m, p.wavelength_m);
  env.start_position = startAt(start);
  env.start_yaw_rad = sineHeading(kStartOffset, p.amplitude_m, p.wavelength_m);
  env.success =
      endRegion(env.mesh, sinePoint(p.length_m, p.amplitude_m, p.wavelength_m),
                direction(sineHeading(p.length_m, p.amplitude_m, p.wavelength_m)), p.width_m);
  env.min_width_m = min_width;
  return env;
}

Environment verticalSinusoid(const VerticalSinusoidParams& p) {
  p.validate();
  std::mt19937_64 rng(p.seed);
  const Sampled line =
      sineCentreLine(p.length_m, p.path_amplitude_m, p.path_wavelength_m, p.width_m);
  Layout layout;
  layout.addFreePath(line.points, line.widths, false);

  TriangleMesh obstacles;
  bool on_floor = uniform01(rng) < 0.5;
  for (double x0 = 5.0; x0 <= p.length_m - 4.0; x0 += p.spacing_m) {
    const double x = x0 + (uniform01(rng) - 0.5) * std::min(1.0, p.spacing_m - p.obstacle_depth_m);
    const Vec2 c = sinePoint(x, p.path_amplitude_m, p.path_wavelength_m);
    const double yaw = sineHeading(x, p.path_amplitude_m, p.path_wavelength_m);
    const double zc = on_floor ? 0.5 * p.obstacle_height_m : p.height_m - 0.5 * p.obstacle_height_m;
    Transform3 T = Transform3::Identity();
    T.translation() = Vec3(c.x(), c.y(), zc);
    T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    addOrientedBox(
        obstacles, T,
        Vec3(0.5 * p.obstacle_depth_m, 0.5 * p.width_m + 0.6, 0.5 * p.obstacle_height_m));
    on_floor = !on_floor;
  }

  Environment env = finish("vertical_sinusoid", layout, flatWalls(p.height_m), obstacles);
  env.start_position = startAt(sinePoint(kStartOffset, p.path_amplitude_m, p.path_wavelength_m));
  env.start_yaw_rad = sineHeading(kStartOffset, p.path_amplitude_m, p.path_wavelength_m);
  env.success = endRegion(
      env.mesh, sinePoint(p.length_m, p.path_amplitude_m, p.path_wavelength_m),
      direction(sineHeading(p.length_m, p.path_amplitude_m, p.path_wavelength_m)), p.width_m);
  env.requires_flight = true;
  env.min_width_m = p.width_m;
  env.min_headroom_m = p.height_m - p.obstacle_height_m;
  return env;
}

Environment junction(const JunctionParams& p) {
  p.validate();
  Layout layout;
  const Vec2 start(0.0, 0.0);
  const Vec2 joint(p.stem_m, 0.0);
  Vec2 left_end;
  Vec2 left_dir;
  if (!p.y_shape) {
    layout.addFreeRect(start, joint, p.width_m);
    left_end = joint + Vec2(0.0, p.arm_m);
    left_dir = Vec2(0.0, 1.0);
    layout.addFreeRect(joint - Vec2(0.0, p.arm_m), left_end, p.width_m);
  } else {
    const double a = deg2rad(p.arm_angle_deg);
    left_dir = direction(a);
    left_end = joint + p.arm_m * left_dir;
    const Vec2 right_end = joint + p.arm_m * direction(-a);
    const std::vector<double> w(3, p.width_m);
    layout.addFreePath({start, joint, left_end}, w, true);
    layout.addFreePath({start, joint, right_end}, w, true);
  }
  Environment env =
      finish(p.y_shape ? "y_junction" : "t_junction", layout, flatWalls(p.height_m), {});
  env.start_position = startAt({kStartOffset, 0.0});
  env.success = endRegion(env.mesh, left_end, left_dir, p.width_m);
  env.min_width_m = p.width_m;
  return env;
}

Environment multiPath(const MultiPathParams& p) {
  p.validate();
  Layout layout;
  const double x0 = p.entry_m;
  const double x1 = x0 + p.loop_length_m;
  const double x_end = x1 + p.entry_m;
  // Entry and exit overlap the loop section so the shapes join.
  layout.addFreeRect({0.0, 0.0}, {x0 + 0.5, 0.0}, p.width_m);
  layout.addFreeRect({x1 - 0.5, 0.0}, {x_end, 0.0}, p.width_m);
  // Across y, from -y: wide path, block, narrow path (on the axis), block, medium path.
  const double y_lo = -0.5 * p.narrow_width_m - p.block_width_m - p.wide_width_m;
  const double y_hi = 0.5 * p.narrow_width_m + p.block_width_m + p.medium_width_m;
  layout.addFreePolygon({{x0, y_lo}, {x1, y_lo}, {x1, y_hi}, {x0, y_hi}});
  const double plenum = std::max(p.width_m, 1.5);  // room to turn before the blocks
  const double bx0 = x0 + plenum;
  const double bx1 = x1 - plenum;
  const double n2 = 0.5 * p.narrow_width_m;
  layout.addSolidPolygon(
      {{bx0, -n2 - p.block_width_m}, {bx1, -n2 - p.block_width_m}, {bx1, -n2}, {bx0, -n2}});
  layout.addSolidPolygon(
      {{bx0, n2}, {bx1, n2}, {bx1, n2 + p.block_width_m}, {bx0, n2 + p.block_width_m}});
  Environment env = finish("multi_path", layout, flatWalls(p.height_m), {});
  env.start_position = startAt({kStartOffset, 0.0});
  env.success = endRegion(env.mesh, {x_end, 0.0}, {1.0, 0.0}, p.width_m);
  env.min_width_m = std::min({p.width_m, p.wide_width_m, p.medium_width_m, p.narrow_width_m});
  return env;
}

Environment roughTunnel(const RoughTunnelParams& p) {
  p.validate();
  const Sampled line =
      sineCentreLine(p.length_m, p.winding_amplitude_m, p.winding_wavelength_m, p.width_m);
  Layout layout;
  layout.addFreePath(line.points, line.widths, false);
  detail::WallOptions walls = flatWalls(p.height_m);
  walls.roughness = p.roughness_m;
  walls.feature_size = p.feature_size_m;
  walls.resolution = p.wall_resolution_m;
  walls.seed = p.seed;
  Environment env = finish("rough_tunnel", layout, walls, {});
  env.start_position =
      startAt(sinePoint(kStartOffset, p.winding_amplitude_m, p.winding_wavelength_m));
  env.start_yaw_rad = sineHeading(kStartOffset, p.winding_amplitude_m, p.winding_wavelength_m);
  env.success = endRegion(
      env.mesh, sinePoint(p.length_m, p.winding_amplitude_m, p.winding_wavelength_m),
      direction(sineHeading(p.length_m, p.winding_amplitude_m, p.winding_wavelength_m)), p.width_m);
  env.min_width_m = p.width_m - 2.0 * p.roughness_m;
  return env;
}

Environment dustyTunnel(const DustyTunnelParams& p) {
  p.validate();
  Environment env = corridor(p.corridor);
  env.name = "dusty_tunnel";
  std::mt19937_64 rng(p.seed);
  const double z = std::min(1.2, 0.5 * p.corridor.height_m);
  for (int i = 0; i < p.clouds; ++i) {
    const double x = p.corridor.length_m * (i + 1) / (p.clouds + 1) + (uniform01(rng) - 0.5) * 2.0;
    const double y = (uniform01(rng) - 0.5) * 0.3 * p.corridor.width_m;
    const double r = p.cloud_radius_m * (0.8 + 0.4 * uniform01(rng));
    env.dust.push_back(DustVolume{Vec3(x, y, z), r, p.density});
  }
  return env;
}

Environment barrierTunnel(const BarrierTunnelParams& p) {
  p.validate();
  Environment env = corridor(p.corridor);
  env.name = "barrier_tunnel";
  const double half_t = 0.5 * p.barrier_thickness_m;
  const double half_w = 0.5 * p.corridor.width_m + 0.5;  // into the walls: no gap at the sides
  addBox(env.mesh, Vec3(p.barrier_x_m - half_t, -half_w, 0.0),
         Vec3(p.barrier_x_m + half_t, half_w, p.barrier_height_m));
  env.requires_flight = true;
  env.min_headroom_m = p.corridor.height_m - p.barrier_height_m;
  return env;
}

// --- floors that are not flat ------------------------------------------------------------------

namespace {

/// The corridor, validated by the caller, as the base of the floor-feature generators.
Environment baseCorridor(const CorridorParams& c, std::string name) {
  Environment env = corridor(c);
  env.name = std::move(name);
  return env;
}

/// Half width of a full-width floor or ceiling feature: 0.5 m into each wall, no gap at the sides.
double acrossHalf(const CorridorParams& c) { return 0.5 * c.width_m + 0.5; }

/// Checks that [start, start + length] leaves >= 3 m at the start and at the far end.
void requireSection(std::string_view s, std::string_view start_field, double start,
                    std::string_view length_field, double length, double total) {
  require(start >= 3.0 && std::isfinite(start), s, start_field, start, ">= 3");
  require(length > 0.0 && start + length <= total - 3.0, s, length_field, length,
          "> 0 and end >= 3 m before the far end of the corridor");
}

}  // namespace

RockFieldParams rubbleFieldParams() {
  RockFieldParams p;
  p.spacing_m = 0.75;
  p.min_size_m = 0.5;
  p.max_size_m = 0.75;
  p.min_height_m = 0.35;
  p.max_height_m = 0.7;
  p.max_tilt_deg = 25.0;
  return p;
}

void RockFieldParams::validate() const {
  corridor.validate();
  const std::string_view s = "RockFieldParams";
  requireSection(s, "field_start_m", field_start_m, "field_length_m", field_length_m,
                 corridor.length_m);
  require(spacing_m >= 0.2 && spacing_m <= 2.0, s, "spacing_m", spacing_m, "in [0.2, 2]");
  require(min_size_m > 0.0 && min_size_m >= spacing_m - 0.35, s, "min_size_m", min_size_m,
          "> 0 and >= spacing_m - 0.35 (gaps narrower than the vehicle)");
  require(max_size_m >= min_size_m && max_size_m <= 1.5 * spacing_m, s, "max_size_m", max_size_m,
          ">= min_size_m and <= 1.5 * spacing_m");
  require(min_height_m > kMaxRollableStepM, s, "min_height_m", min_height_m,
          "> kMaxRollableStepM (0.1 m)");
  require(max_height_m >= min_height_m && max_height_m <= corridor.height_m - 1.2, s,
          "max_height_m", max_height_m, ">= min_height_m and <= height_m - 1.2");
  require(max_tilt_deg >= 0.0 && max_tilt_deg <= 30.0, s, "max_tilt_deg", max_tilt_deg,
          "in [0, 30]");
}

void LowCeilingParams::validate() const {
  corridor.validate();
  const std::string_view s = "LowCeilingParams";
  requireSection(s, "section_start_m", section_start_m, "section_length_m", section_length_m,
                 corridor.length_m);
  require(gap_m >= 0.45 && gap_m < kMinFlightHeadroomM, s, "gap_m", gap_m,
          "in [0.45, kMinFlightHeadroomM = 1.0)");
}

void StepParams::validate() const {
  corridor.validate();
  const std::string_view s = "StepParams";
  require(step_length_m >= 1.0, s, "step_length_m", step_length_m, ">= 1");
  requireSection(s, "step_start_m", step_start_m, "step_length_m", step_length_m,
                 corridor.length_m);
  require(step_height_m >= 0.02 && step_height_m <= corridor.height_m - 1.5, s, "step_height_m",
          step_height_m, "in [0.02, height_m - 1.5]");
}

void RampParams::validate() const {
  corridor.validate();
  const std::string_view s = "RampParams";
  require(slope_deg >= 2.0 && slope_deg <= 60.0, s, "slope_deg", slope_deg, "in [2, 60]");
  require(rise_m >= 0.1 && rise_m <= corridor.height_m - 1.5, s, "rise_m", rise_m,
          "in [0.1, height_m - 1.5]");
  requireSection(s, "ramp_start_m", ramp_start_m, "rise_m", rise_m / std::tan(deg2rad(slope_deg)),
                 corridor.length_m);
}

void GravelBumpsParams::validate() const {
  corridor.validate();
  const std::string_view s = "GravelBumpsParams";
  requireSection(s, "patch_start_m", patch_start_m, "patch_length_m", patch_length_m,
                 corridor.length_m);
  require(min_bump_height_m > 0.0, s, "min_bump_height_m", min_bump_height_m, "> 0");
  require(max_bump_height_m >= min_bump_height_m && max_bump_height_m <= 0.5 * kMaxRollableStepM,
          s, "max_bump_height_m", max_bump_height_m,
          ">= min_bump_height_m and <= kMaxRollableStepM / 2 (0.05 m)");
  require(min_bump_radius_m >= 1.25 * max_bump_height_m, s, "min_bump_radius_m",
          min_bump_radius_m, ">= 1.25 * max_bump_height_m");
  require(max_bump_radius_m >= min_bump_radius_m && max_bump_radius_m <= 1.0, s,
          "max_bump_radius_m", max_bump_radius_m, ">= min_bump_radius_m and <= 1");
  require(bumps_per_m2 >= 0.0 && bumps_per_m2 <= 200.0, s, "bumps_per_m2", bumps_per_m2,
          "in [0, 200]");
  require(mesh_resolution_m >= 0.01 && mesh_resolution_m <= 0.2, s, "mesh_resolution_m",
          mesh_resolution_m, "in [0.01, 0.2]");
}

void VerticalShaftParams::validate() const {
  const std::string_view s = "VerticalShaftParams";
  require(width_m >= 1.0 && width_m <= 20.0, s, "width_m", width_m, "in [1, 20]");
  require(lower_length_m >= 3.0 && lower_length_m <= 500.0, s, "lower_length_m", lower_length_m,
          "in [3, 500]");
  require(lower_height_m >= 1.5 && lower_height_m <= 100.0, s, "lower_height_m", lower_height_m,
          "in [1.5, 100]");
  require(shaft_length_m >= 1.0 && shaft_length_m <= 20.0, s, "shaft_length_m", shaft_length_m,
          "in [1, 20]");
  require(upper_floor_m >= lower_height_m + 0.5 && upper_floor_m <= 200.0, s, "upper_floor_m",
          upper_floor_m, ">= lower_height_m + 0.5 and <= 200");
  require(upper_height_m >= 1.5 && upper_height_m <= 100.0, s, "upper_height_m", upper_height_m,
          "in [1.5, 100]");
  require(upper_length_m >= 3.0 && upper_length_m <= 500.0, s, "upper_length_m", upper_length_m,
          "in [3, 500]");
}

Environment rockField(const RockFieldParams& p) {
  p.validate();
  Environment env = baseCorridor(p.corridor, "rock_field");
  std::mt19937_64 rng(p.seed);
  const double half_w = 0.5 * p.corridor.width_m;
  const int nx = std::max(1, static_cast<int>(std::round(p.field_length_m / p.spacing_m)));
  const int ny = static_cast<int>(std::ceil(2.0 * half_w / p.spacing_m)) + 1;
  const double jitter = 0.1 * p.spacing_m;
  const double tilt = deg2rad(p.max_tilt_deg);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * uniform01(rng); };
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      // Cell centres from wall to wall; the outer rows reach into the walls.
      const double x = p.field_start_m + (i + 0.5) * p.field_length_m / nx;
      const double y = -half_w + 2.0 * half_w * j / std::max(1, ny - 1);
      const Vec3 half(0.5 * between(p.min_size_m, p.max_size_m),
                      0.5 * between(p.min_size_m, p.max_size_m), 0.0);
      const double top = between(p.min_height_m, p.max_height_m);
      const double yaw = between(-std::numbers::pi, std::numbers::pi);
      const double roll = between(-tilt, tilt);
      const double pitch = between(-tilt, tilt);
      const double dx = between(-jitter, jitter);
      const double dy = between(-jitter, jitter);
      Transform3 T = Transform3::Identity();
      T.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                    Eigen::AngleAxisd(roll, Vec3::UnitX()))
                       .toRotationMatrix();
      // Vertical half extent so that, tilted, the block spans from 5 cm under the floor to `top`:
      // the extent of a unit half-height along z is |R(2,2)|, the footprint adds the rest.
      const auto& R = T.linear();
      const double foot = std::abs(R(2, 0)) * half.x() + std::abs(R(2, 1)) * half.y();
      const double span = 0.5 * (top + 0.05);
      Vec3 he = half;
      he.z() = std::max(0.02, (span - foot) / std::max(0.2, std::abs(R(2, 2))));
      const double extent = foot + std::abs(R(2, 2)) * he.z();
      T.translation() = Vec3(x + dx, y + dy, top - extent);
      addOrientedBox(env.mesh, T, he);
    }
  }
  env.requires_flight = true;
  env.min_headroom_m = p.corridor.height_m - p.max_height_m;
  return env;
}

Environment lowCeiling(const LowCeilingParams& p) {
  p.validate();
  Environment env = baseCorridor(p.corridor, "low_ceiling");
  const double half = acrossHalf(p.corridor);
  addBox(env.mesh, Vec3(p.section_start_m, -half, p.gap_m),
         Vec3(p.section_start_m + p.section_length_m, half, p.corridor.height_m));
  env.requires_rolling = true;
  env.min_headroom_m = p.gap_m;
  return env;
}

Environment stepUpDown(const StepParams& p) {
  p.validate();
  Environment env = baseCorridor(p.corridor, "step_up_down");
  const double half = acrossHalf(p.corridor);
  addBox(env.mesh, Vec3(p.step_start_m, -half, 0.0),
         Vec3(p.step_start_m + p.step_length_m, half, p.step_height_m));
  env.requires_flight = p.step_height_m > kMaxRollableStepM;
  env.min_headroom_m = p.corridor.height_m - p.step_height_m;
  return env;
}

Environment ramp(const RampParams& p) {
  p.validate();
  Environment env = baseCorridor(p.corridor, "ramp");
  const double half = acrossHalf(p.corridor);
  const double top_x = p.ramp_start_m + p.rise_m / std::tan(deg2rad(p.slope_deg));
  const double end_x = p.corridor.length_m + 0.5;  // into the end wall
  detail::addPrismY(env.mesh,
                    {{p.ramp_start_m, 0.0}, {end_x, 0.0}, {end_x, p.rise_m}, {top_x, p.rise_m}},
                    -half, half);
  env.requires_flight = p.slope_deg > kMaxRollableSlopeDeg;
  env.min_headroom_m = p.corridor.height_m - p.rise_m;
  return env;
}

Environment gravelBumps(const GravelBumpsParams& p) {
  p.validate();
  Environment env = baseCorridor(p.corridor, "gravel_bumps");
  std::mt19937_64 rng(p.seed);
  const double half = 0.5 * p.corridor.width_m;
  const double area = p.patch_length_m * p.corridor.width_m;
  const auto count = static_cast<int>(std::round(p.bumps_per_m2 * area));
  struct Bump {
    Vec2 c;
    double a;       // base radius
    double h;       // height
    double sphere;  // radius of the sphere the cap is cut from
  };
  std::vector<Bump> bumps;
  for (int k = 0; k < count; ++k) {
    Bump b;
    const double a_max = p.max_bump_radius_m;
    b.a = p.min_bump_radius_m + (a_max - p.min_bump_radius_m) * uniform01(rng);
    b.h = p.min_bump_height_m + (p.max_bump_height_m - p.min_bump_height_m) * uniform01(rng);
    // Whole caps inside the patch, so its border stays at z = 0.
    const double x = p.patch_start_m + b.a + (p.patch_length_m - 2.0 * b.a) * uniform01(rng);
    const double y = -half + 2.0 * half * uniform01(rng);
    b.c = Vec2(x, y);
    b.sphere = (b.a * b.a + b.h * b.h) / (2.0 * b.h);
    bumps.push_back(b);
  }
  const Eigen::AlignedBox2d box(Vec2(p.patch_start_m, -half - 0.5),
                                Vec2(p.patch_start_m + p.patch_length_m, half + 0.5));
  // Bumps bucketed by x in strips of the largest diameter: a sample only tests its neighbours.
  const double strip = 2.0 * p.max_bump_radius_m;
  const auto strips = static_cast<std::size_t>(std::ceil(p.patch_length_m / strip)) + 1;
  std::vector<std::vector<const Bump*>> by_strip(strips);
  for (const Bump& b : bumps) {
    const auto k = static_cast<std::size_t>((b.c.x() - p.patch_start_m) / strip);
    by_strip[std::min(k, strips - 1)].push_back(&b);
  }
  detail::addHeightfield(env.mesh, box, p.mesh_resolution_m, [&](const Vec2& q) {
    double z = 0.0;
    const double u = (q.x() - p.patch_start_m) / strip;
    const auto k = static_cast<std::ptrdiff_t>(std::floor(u));
    for (std::ptrdiff_t s = k - 1; s <= k + 1; ++s) {
      if (s < 0 || s >= static_cast<std::ptrdiff_t>(strips)) {
        continue;
      }
      for (const Bump* b : by_strip[static_cast<std::size_t>(s)]) {
        const double r2 = (q - b->c).squaredNorm();
        if (r2 < b->a * b->a) {
          z = std::max(z, b->h - b->sphere + std::sqrt(b->sphere * b->sphere - r2));
        }
      }
    }
    return z;
  });
  env.min_headroom_m = p.corridor.height_m - p.max_bump_height_m;
  return env;
}

Environment verticalShaft(const VerticalShaftParams& p) {
  p.validate();
  const double hw = 0.5 * p.width_m;
  const double shaft_x0 = p.lower_length_m;
  const double shaft_x1 = shaft_x0 + p.shaft_length_m;
  const double end_x = shaft_x1 + p.upper_length_m;
  const double top = p.upper_floor_m + p.upper_height_m;
  Environment env;
  env.name = "vertical_shaft";
  env.mesh = detail::boxSpace({
      Eigen::AlignedBox3d(Vec3(0.0, -hw, 0.0), Vec3(shaft_x1, hw, p.lower_height_m)),
      Eigen::AlignedBox3d(Vec3(shaft_x0, -hw, 0.0), Vec3(shaft_x1, hw, top)),
      Eigen::AlignedBox3d(Vec3(shaft_x0, -hw, p.upper_floor_m), Vec3(end_x, hw, top)),
  });
  env.ceiling_height_m = top;
  env.start_position = startAt({kStartOffset, 0.0});
  env.success = endRegion(env.mesh, {end_x, 0.0}, {1.0, 0.0}, p.width_m);
  env.success.z_min = p.upper_floor_m;
  env.requires_flight = true;
  env.min_width_m = p.width_m;
  env.min_headroom_m = std::min(p.lower_height_m, p.upper_height_m);
  return env;
}

// --- built-in suite ---------------------------------------------------------------------------

namespace {

struct Builtin {
  std::string_view name;
  std::function<Environment(std::uint64_t)> make;
};

const std::vector<Builtin>& builtins() {
  static const std::vector<Builtin> table = [] {
    std::vector<Builtin> t;
    for (const double w : {0.8, 1.2, 2.0, 4.0}) {
      t.push_back({"", [w](std::uint64_t) {
                     CorridorParams p;
                     p.width_m = w;
                     return corridor(p);
                   }});
    }
    t[0].name = "corridor_0.8";
    t[1].name = "corridor_1.2";
    t[2].name = "corridor_2";
    t[3].name = "corridor_4";
    const std::array<std::pair<std::string_view, double>, 4> corners{
        {{"corner_30", 30.0}, {"corner_60", 60.0}, {"corner_90", 90.0}, {"corner_120", 120.0}}};
    for (const auto& [name, angle] : corners) {
      t.push_back({name, [angle](std::uint64_t) {
                     CornerParams p;
                     p.angle_deg = angle;
                     return corner(p);
                   }});
    }
    for (const auto& [name, radius] : std::array<std::pair<std::string_view, double>, 2>{
             {{"curve_r2", 2.0}, {"curve_r4", 4.0}}}) {
      t.push_back({name, [radius](std::uint64_t) {
                     CurveParams p;
                     p.radius_m = radius;
                     return curve(p);
                   }});
    }
    t.push_back({"sinusoid_maze", [](std::uint64_t seed) {
                   SinusoidMazeParams p;
                   p.seed = seed;
                   return sinusoidMaze(p);
                 }});
    t.push_back({"vertical_sinusoid", [](std::uint64_t seed) {
                   VerticalSinusoidParams p;
                   p.seed = seed;
                   return verticalSinusoid(p);
                 }});
    t.push_back({"t_junction", [](std::uint64_t) { return junction({}); }});
    t.push_back({"y_junction", [](std::uint64_t) {
                   JunctionParams p;
                   p.y_shape = true;
                   return junction(p);
                 }});
    t.push_back({"multi_path", [](std::uint64_t) { return multiPath({}); }});
    t.push_back({"rough_tunnel", [](std::uint64_t seed) {
                   RoughTunnelParams p;
                   p.seed = seed;
                   return roughTunnel(p);
                 }});
    t.push_back({"dusty_tunnel", [](std::uint64_t seed) {
                   DustyTunnelParams p;
                   p.seed = seed;
                   return dustyTunnel(p);
                 }});
    t.push_back({"barrier_tunnel", [](std::uint64_t) { return barrierTunnel({}); }});
    t.push_back({"rubble_field", [](std::uint64_t seed) {
                   RockFieldParams p = rubbleFieldParams();
                   p.seed = seed;
                   return rockField(p);
                 }});
    t.push_back({"low_ceiling", [](std::uint64_t) { return lowCeiling({}); }});
    t.push_back({"step_up_down", [](std::uint64_t) { return stepUpDown({}); }});
    t.push_back({"vertical_shaft", [](std::uint64_t) { return verticalShaft({}); }});
    t.push_back({"rock_field", [](std::uint64_t seed) {
                   RockFieldParams p;
                   p.seed = seed;
                   return rockField(p);
                 }});
    t.push_back({"steep_ramp", [](std::uint64_t) { return ramp({}); }});
    t.push_back({"gentle_ramp", [](std::uint64_t) {
                   RampParams p;
                   p.slope_deg = 9.0;
                   return ramp(p);
                 }});
    t.push_back({"gravel_bumps", [](std::uint64_t seed) {
                   GravelBumpsParams p;
                   p.seed = seed;
                   return gravelBumps(p);
                 }});
    return t;
  }();
  return table;
}

}  // namespace

std::vector<std::string> builtinEnvironmentNames() {
  std::vector<std::string> names;
  for (const auto& b : builtins()) {
    names.emplace_back(b.name);
  }
  return names;
}

std::expected<Environment, std::string> makeBuiltinEnvironment(std::string_view name,
                                                               std::uint64_t seed) {
  for (const auto& b : builtins()) {
    if (b.name == name) {
      Environment env = b.make(seed);
      env.name = std::string(name);
      return env;
    }
  }
  std::string known;
  for (const auto& b : builtins()) {
    known += known.empty() ? "" : ", ";
    known += b.name;
  }
  return std::unexpected(detail::format("unknown environment '{}'; known: {}", name, known));
}

std::optional<double> groundHeight(const Environment& env, const World& world, const Vec2& xy) {
  // Down from just under the ceiling to below the mesh; faces whose normal points down (the
  // undersides of ceiling obstacles, which the ray starts inside) are passed.
  const auto z = static_cast<float>(env.ceiling_height_m - 1e-3);
  const float z_stop = world.bounds().min().z() - 1.0F;
  if (!(z > z_stop)) {
    return std::nullopt;
  }
  return groundHeightBelow(world, Vec3(xy.x(), xy.y(), z), z - z_stop);
}

}  // namespace burrow::sim

namespace burrow::sim {

namespace {

/// First face along +-z from `p` within `range` whose normal points against the ray (a floor
/// seen from above, a ceiling seen from below); faces the ray leaves through are passed.
std::optional<double> firstFacing(const World& world, const Vec3& p, double range, float dir) {
  if (!(range > 0.0) || !p.allFinite()) {
    return std::nullopt;
  }
  const Vec3f origin = p.cast<float>();
  const auto hit = world.intersectFacing(origin, Vec3f(0.0F, 0.0F, dir), static_cast<float>(range));
  if (!hit) {
    return std::nullopt;
  }
  return static_cast<double>(origin.z() + dir * hit->distance);
}

}  // namespace

std::optional<double> groundHeightBelow(const World& world, const Vec3& p, double max_drop) {
  return firstFacing(world, p, max_drop, -1.0F);
}

std::optional<double> ceilingHeightAbove(const World& world, const Vec3& p, double max_rise) {
  return firstFacing(world, p, max_rise, 1.0F);
}

}  // namespace burrow::sim
