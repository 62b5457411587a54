#include "burrow/sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"
#include "layout.hpp"
#include "text.hpp"

namespace burrow::sim {

namespace {

void require(bool ok, std::string_view structure, std::string_view field, double value,
             std::string_view rule) {
  if (!ok) {
    throw ConfigError(detail::format("{}.{} = {}: must be {}", structure, field, value, rule));
  }
}

/// SplitMix64 (Steele, Lea, Flood 2014): a 64-bit generator of a few cycles per draw, seeded
/// with one draw of the caller's engine per scan, so a scan stays a deterministic function of
/// that engine's state while the per-ray noise and dust draws skip the Mersenne Twister (which
/// cost ~5 % of the simulator loop).
class FastRng {
 public:
  explicit FastRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t operator()() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }

 private:
  std::uint64_t state_;
};

/// Unit-variance noise from raw engine output: the sum of four 16-bit uniforms of one draw
/// (Irwin-Hall, n = 4), centred and scaled. Close to Gaussian within +-3.46 sigma (no tails
/// beyond), several times faster than std::normal_distribution, and identical across standard
/// libraries.
template <typename Engine>
float irwinHall4(Engine& rng) {
  const std::uint64_t bits = rng();
  const auto sum = static_cast<float>((bits & 0xFFFFU) + ((bits >> 16) & 0xFFFFU) +
                                      ((bits >> 32) & 0xFFFFU) + (bits >> 48));
  // Each term is uniform on [0, 65535]: mean 2 * 65535, variance 4 * 65536^2 / 12.
  constexpr float kMean = 2.0F * 65535.0F;
  constexpr float kScale = 1.7320508F / 65536.0F;  // sqrt(3) / 65536
  return (sum - kMean) * kScale;
}

template <typename Engine>
float uniformFloat(Engine& rng) {
  return static_cast<float>(rng() >> 40) * 0x1.0p-24F;
}

struct DustSphere {
  Vec3f center;
  float radius2;
  float density;
};

float wallIntensity(float abs_cos) { return 20.0F + 80.0F * std::clamp(abs_cos, 0.0F, 1.0F); }

}  // namespace

void LidarParams::validate() const {
  const std::string_view s = "LidarParams";
  require(rings >= 1 && rings <= 4096, s, "rings", rings, "in [1, 4096]");
  require(azimuth_steps >= 1 && azimuth_steps <= 100000, s, "azimuth_steps", azimuth_steps,
          "in [1, 100000]");
  require(std::isfinite(min_elevation_rad) && min_elevation_rad >= -0.5 * std::numbers::pi, s,
          "min_elevation_rad", min_elevation_rad, ">= -pi/2");
  require(std::isfinite(max_elevation_rad) && max_elevation_rad <= 0.5 * std::numbers::pi &&
              max_elevation_rad >= min_elevation_rad,
          s, "max_elevation_rad", max_elevation_rad, "in [min_elevation_rad, pi/2]");
  require(rings == 1 || max_elevation_rad > min_elevation_rad, s, "max_elevation_rad",
          max_elevation_rad, "> min_elevation_rad when rings > 1");
  require(horizontal_fov_rad > 0.0 && horizontal_fov_rad <= 2.0 * std::numbers::pi + 1e-9, s,
          "horizontal_fov_rad", horizontal_fov_rad, "in (0, 2 pi]");
  require(rate_hz > 0.0 && std::isfinite(rate_hz), s, "rate_hz", rate_hz, "> 0");
  require(min_range_m >= 0.0, s, "min_range_m", min_range_m, ">= 0");
  require(max_range_m > min_range_m && max_range_m <= 1e4, s, "max_range_m", max_range_m,
          "> min_range_m and <= 1e4");
  require(range_noise_std_m >= 0.0 && std::isfinite(range_noise_std_m), s, "range_noise_std_m",
          range_noise_std_m, ">= 0");
}

std::size_t LidarParams::raysPerScan() const {
  return static_cast<std::size_t>(std::max(rings, 0)) *
         static_cast<std::size_t>(std::max(azimuth_steps, 0));
}

LidarParams depthCameraParams() {
  LidarParams p;
  p.rings = 96;
  p.min_elevation_rad = deg2rad(-28.5);
  p.max_elevation_rad = deg2rad(28.5);
  p.azimuth_steps = 144;
  p.horizontal_fov_rad = deg2rad(86.0);
  p.rate_hz = 15.0;
  p.min_range_m = 0.3;
  p.max_range_m = 10.0;
  p.range_noise_std_m = 0.02;
  p.dual_return = false;
  return p;
}

Lidar::Lidar(LidarParams params) : params_(params) {
  params_.validate();
  const int rings = params_.rings;
  for (int r = 0; r < rings; ++r) {
    elevations_.push_back(rings == 1 ? 0.5 * (params_.min_elevation_rad + params_.max_elevation_rad)
                                     : params_.min_elevation_rad +
                                           (params_.max_elevation_rad - params_.min_elevation_rad) *
                                               r / (rings - 1));
  }
  const bool full_circle = params_.horizontal_fov_rad >= 2.0 * std::numbers::pi - 1e-9;
  const int steps = params_.azimuth_steps;
  directions_.reserve(params_.raysPerScan());
  rings_.reserve(params_.raysPerScan());
  for (int a = 0; a < steps; ++a) {
    double azimuth = 0.0;
    if (full_circle) {
      azimuth = -std::numbers::pi + 2.0 * std::numbers::pi * a / steps;
    } else if (steps > 1) {
      azimuth = -0.5 * params_.horizontal_fov_rad + params_.horizontal_fov_rad * a / (steps - 1);
    }
    for (int r = 0; r < rings; ++r) {
      const double e = elevations_[static_cast<std::size_t>(r)];
      directions_.emplace_back(static_cast<float>(std::cos(e) * std::cos(azimuth)),
                               static_cast<float>(std::cos(e) * std::sin(azimuth)),
                               static_cast<float>(std::sin(e)));
      rings_.push_back(static_cast<std::uint16_t>(r));
    }
  }
  // Casting order: ring by ring, azimuth ascending. A packet of 16 neighbouring azimuths of one
  // ring is far more coherent than one column (16 rays fanned over the whole elevation range):
  // Embree traverses it about twice as fast, and consecutive output points then fall into the
  // same voxel of the planner's voxel grid.
  scan_dirs_.reserve(directions_.size());
  scan_rings_.reserve(directions_.size());
  for (int r = 0; r < rings; ++r) {
    for (int a = 0; a < steps; ++a) {
      const auto i = static_cast<std::size_t>(a) * static_cast<std::size_t>(rings) +
                     static_cast<std::size_t>(r);
      scan_dirs_.push_back(directions_[i]);
      scan_rings_.push_back(rings_[i]);
    }
  }
}

PointCloud Lidar::scan(const World& world, const Transform3& T_world_sensor, double stamp,
                       std::span<const DustVolume> dust, std::mt19937_64& rng) const {
  PointCloud cloud;
  scan(world, T_world_sensor, stamp, dust, rng, cloud);
  return cloud;
}

void Lidar::scan(const World& world, const Transform3& T_world_sensor, double stamp,
                 std::span<const DustVolume> dust, std::mt19937_64& rng, PointCloud& cloud) const {
  const std::size_t n = scan_dirs_.size();
  // Scratch buffers reused by each thread across scans.
  thread_local std::vector<Vec3f> dirs_world;
  thread_local std::vector<float> ranges;
  thread_local std::vector<float> abs_cos;
  dirs_world.resize(n);
  ranges.resize(n);
  abs_cos.resize(n);

  const Eigen::Matrix3f R = T_world_sensor.linear().cast<float>();
  const Vec3f origin = T_world_sensor.translation().cast<float>();
  for (std::size_t i = 0; i < n; ++i) {
    dirs_world[i] = R * scan_dirs_[i];
  }
  const auto max_range = static_cast<float>(params_.max_range_m);
  world.castRays(origin, dirs_world, max_range, ranges, abs_cos);

  thread_local std::vector<DustSphere> spheres;
  spheres.clear();
  for (const auto& d : dust) {
    if (d.density > 0.0 && d.radius_m > 0.0 &&
        (d.center - T_world_sensor.translation()).norm() < params_.max_range_m + d.radius_m) {
      spheres.push_back({d.center.cast<float>() - origin,
                         static_cast<float>(d.radius_m * d.radius_m),
                         static_cast<float>(d.density)});
    }
  }

  cloud.stamp = stamp;
  cloud.frame = Frame::Sensor;
  // Points are written through a pointer (no push_back capacity check in the loop) and the
  // cloud cut to the count at the end; growing to `capacity` initialises only the points the
  // previous scan did not already hold.
  const std::size_t capacity = params_.dual_return && !spheres.empty() ? 2 * n : n;
  cloud.points.resize(capacity);
  Point* out = cloud.points.data();
  std::size_t m = 0;
  const auto min_range = static_cast<float>(params_.min_range_m);
  const auto noise_std = static_cast<float>(params_.range_noise_std_m);
  const bool noisy = noise_std > 0.0F;
  FastRng fast(rng());

  auto emit = [&](std::size_t i, float range, float intensity, ReturnType type) {
    if (noisy) {
      range += noise_std * irwinHall4(fast);
    }
    if (range < min_range || range > max_range) {
      return;
    }
    const Vec3f& d = scan_dirs_[i];
    out[m++] =
        Point{d.x() * range, d.y() * range, d.z() * range, intensity, scan_rings_[i], type, 0};
  };

  const ReturnType wall_type = params_.dual_return ? ReturnType::Both : ReturnType::Single;
  if (spheres.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(ranges[i])) {
        emit(i, ranges[i], wallIntensity(abs_cos[i]), wall_type);
      }
    }
    cloud.points.resize(m);
    return;
  }

  for (std::size_t i = 0; i < n; ++i) {
    const float wall = ranges[i];
    const bool wall_hit = std::isfinite(wall);
    float dust_range = std::numeric_limits<float>::infinity();
    const Vec3f& d = dirs_world[i];
    const float t_end = wall_hit ? wall : max_range;
    for (const auto& s : spheres) {
      // Chord of the ray through the sphere (origin at the sensor).
      const float b = d.dot(s.center);
      const float disc = b * b - (s.center.squaredNorm() - s.radius2);
      if (disc <= 0.0F) {
        continue;
      }
      const float root = std::sqrt(disc);
      const float t0 = std::max(b - root, min_range);
      const float t1 = std::min(b + root, t_end);
      if (t1 <= t0) {
        continue;
      }
      const float length = t1 - t0;
      if (uniformFloat(fast) < 1.0F - std::exp(-s.density * length)) {
        dust_range = std::min(dust_range, t0 + uniformFloat(fast) * length);
      }
    }
    if (std::isfinite(dust_range)) {
      const float intensity = 200.0F + 55.0F * uniformFloat(fast);
      if (params_.dual_return) {
        emit(i, dust_range, intensity, ReturnType::Strongest);
        if (wall_hit) {
          emit(i, wall, wallIntensity(abs_cos[i]), ReturnType::Last);
        }
      } else {
        emit(i, dust_range, intensity, ReturnType::Single);
      }
    } else if (wall_hit) {
      emit(i, wall, wallIntensity(abs_cos[i]), wall_type);
    }
  }
  cloud.points.resize(m);
}

// --- clearance sensors ------------------------------------------------------------------------

void HeightSensorParams::validate() const {
  const std::string_view s = "HeightSensorParams";
  require(points >= 1 && points <= 100000, s, "points", points, "in [1, 100000]");
  require(half_angle_rad >= 0.0 && half_angle_rad <= 1.2, s, "half_angle_rad", half_angle_rad,
          "in [0, 1.2]");
  require(min_range_m >= 0.0, s, "min_range_m", min_range_m, ">= 0");
  require(max_range_m > min_range_m, s, "max_range_m", max_range_m, "> min_range_m");
  require(range_noise_std_m >= 0.0, s, "range_noise_std_m", range_noise_std_m, ">= 0");
}

PointCloud heightCloud(const World& world, const Transform3& T_world_body, bool up,
                       const HeightSensorParams& params, std::mt19937_64& rng) {
  params.validate();
  const auto n = static_cast<std::size_t>(params.points);
  std::vector<Vec3f> dirs_body(n);
  std::vector<Vec3f> dirs_world(n);
  const double tan_max = std::tan(params.half_angle_rad);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const Eigen::Matrix3f R = T_world_body.linear().cast<float>();
  for (std::size_t i = 0; i < n; ++i) {
    // Sunflower pattern over the disc of tangents: even coverage for any count.
    const double rho = n == 1 ? 0.0 : tan_max * std::sqrt((i + 0.5) / static_cast<double>(n));
    const double phi = golden * static_cast<double>(i);
    const Vec3 d(rho * std::cos(phi), rho * std::sin(phi), up ? 1.0 : -1.0);
    dirs_body[i] = d.normalized().cast<float>();
    dirs_world[i] = R * dirs_body[i];
  }
  std::vector<float> ranges(n);
  world.castRays(T_world_body.translation().cast<float>(), dirs_world,
                 static_cast<float>(params.max_range_m), ranges);
  PointCloud cloud;
  cloud.frame = Frame::Body;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(ranges[i])) {
      continue;
    }
    float r = ranges[i];
    if (params.range_noise_std_m > 0.0) {
      r += static_cast<float>(params.range_noise_std_m) * irwinHall4(rng);
    }
    if (r < params.min_range_m || r > params.max_range_m) {
      continue;
    }
    const Vec3f p = dirs_body[i] * r;
    cloud.points.push_back(Point{p.x(), p.y(), p.z(), 100.0F, 0, ReturnType::Single, 0});
  }
  return cloud;
}

std::optional<double> clearance(const PointCloud& height_cloud) {
  if (height_cloud.points.empty()) {
    return std::nullopt;
  }
  std::vector<double> z;
  z.reserve(height_cloud.points.size());
  for (const auto& p : height_cloud.points) {
    z.push_back(std::abs(static_cast<double>(p.z)));
  }
  const std::size_t mid = z.size() / 2;
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(mid), z.end());
  if (z.size() % 2 == 1) {
    return z[mid];
  }
  const double upper = z[mid];
  const double lower = *std::max_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

std::optional<double> clearance(const World& world, const Transform3& T_world_body, bool up,
                                const HeightSensorParams& params, std::mt19937_64& rng) {
  return clearance(heightCloud(world, T_world_body, up, params, rng));
}

std::optional<double> sonarBottomClearance(const World& world, const Vec3& wheel1_world,
                                           const Vec3& wheel2_world, double wheel_radius,
                                           double max_range) {
  const Vec3f down(0.0F, 0.0F, -1.0F);
  const float d1 = world.castRay(wheel1_world.cast<float>(), down, static_cast<float>(max_range));
  const float d2 = world.castRay(wheel2_world.cast<float>(), down, static_cast<float>(max_range));
  const float d = std::min(d1, d2);
  if (!std::isfinite(d)) {
    return std::nullopt;
  }
  return static_cast<double>(d) + wheel_radius;
}

std::optional<double> topClearance(const World& world, const Vec3& p_world, double max_range) {
  const float d =
      world.castRay(p_world.cast<float>(), Vec3f(0.0F, 0.0F, 1.0F), static_cast<float>(max_range));
  if (!std::isfinite(d)) {
    return std::nullopt;
  }
  return static_cast<double>(d);
}

}  // namespace burrow::sim
