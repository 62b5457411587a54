#include "burrow/cloud/synthetic_scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace burrow {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kDustIntensity = 230.0F;  // dust returns are strong (thesis §6.3.2)

// Nearest t > 0 where o + t d crosses an infinite plane x_axis = value.
double planeHit(double o, double d, double value) {
  if (d == 0.0) {
    return kInf;
  }
  const double t = (value - o) / d;
  return t > 0.0 ? t : kInf;
}

// Slab test: entry and exit parameters of the ray in the box, or nullopt-like (tin > tout).
void slab(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& tin, double& tout) {
  tin = -kInf;
  tout = kInf;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) {
        tin = kInf;
        tout = -kInf;
        return;
      }
      continue;
    }
    double t0 = (lo[a] - o[a]) / d[a];
    double t1 = (hi[a] - o[a]) / d[a];
    if (t0 > t1) {
      std::swap(t0, t1);
    }
    tin = std::max(tin, t0);
    tout = std::min(tout, t1);
  }
}

// Intensity of a diffuse surface: falls with the incidence angle.
float surfaceIntensity(const Vec3& d, const Vec3& normal) {
  return static_cast<float>(20.0 + 80.0 * std::abs(d.dot(normal)));
}

}  // namespace

PointCloud syntheticScan(const SyntheticScene& scene, const Transform3& T_world_sensor,
                         const LidarModel& lidar, std::uint64_t seed, double stamp) {
  PointCloud cloud;
  cloud.stamp = stamp;
  cloud.frame = Frame::Sensor;
  if (lidar.rings == 0 || lidar.azimuth_steps == 0) {
    return cloud;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, std::max(0.0, lidar.range_noise_std_m));
  const bool noisy = lidar.range_noise_std_m > 0.0;

  const bool full_circle = lidar.horizontal_fov_rad >= 2.0 * std::numbers::pi - 1e-9;
  const double az_step = full_circle || lidar.azimuth_steps < 2
                             ? lidar.horizontal_fov_rad / lidar.azimuth_steps
                             : lidar.horizontal_fov_rad / (lidar.azimuth_steps - 1);
  const double el_step = lidar.rings > 1 ? (lidar.max_elevation_rad - lidar.min_elevation_rad) /
                                               static_cast<double>(lidar.rings - 1)
                                         : 0.0;
  const Mat3 r_ws = T_world_sensor.linear();
  const Vec3 o = T_world_sensor.translation();
  const double half_w = scene.tunnel_width_m / 2.0;
  cloud.points.reserve(static_cast<std::size_t>(lidar.rings) * lidar.azimuth_steps *
                       (scene.dual_return ? 2 : 1));

  // Azimuth-major like a spinning sensor: every ring fires at one azimuth, then it turns.
  for (std::uint32_t j = 0; j < lidar.azimuth_steps; ++j) {
    const double az = -lidar.horizontal_fov_rad / 2.0 + j * az_step;
    for (std::uint32_t ring = 0; ring < lidar.rings; ++ring) {
      const double el = lidar.min_elevation_rad + ring * el_step;
      const Vec3 d_sensor(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Vec3 d = r_ws * d_sensor;

      double t_solid = kInf;
      Vec3 normal = Vec3::UnitZ();
      if (scene.tunnel) {
        const double walls[4] = {planeHit(o.y(), d.y(), half_w), planeHit(o.y(), d.y(), -half_w),
                                 planeHit(o.z(), d.z(), 0.0),
                                 planeHit(o.z(), d.z(), scene.tunnel_height_m)};
        for (int k = 0; k < 4; ++k) {
          if (walls[k] < t_solid) {
            t_solid = walls[k];
            normal = k < 2 ? Vec3::UnitY() : Vec3::UnitZ();
          }
        }
      }
      for (const auto& [lo, hi] : scene.boxes) {
        double tin = 0.0;
        double tout = 0.0;
        slab(o, d, lo, hi, tin, tout);
        if (tin > tout || tout <= 0.0) {
          continue;
        }
        const double t = tin > 0.0 ? tin : tout;  // sensor inside the box: its far side
        if (t < t_solid) {
          t_solid = t;
          // Normal of the face hit: the axis whose slab boundary equals t.
          const Vec3 p = o + t * d;
          const Vec3 dist_lo = (p - lo).cwiseAbs();
          const Vec3 dist_hi = (p - hi).cwiseAbs();
          Eigen::Index axis = 0;
          dist_lo.cwiseMin(dist_hi).minCoeff(&axis);
          normal = Vec3::Unit(axis);
        }
      }

      // Dust: each sphere crossed before the solid hit returns with its probability, at a
      // random depth inside the sphere (the particles are spread through it).
      double t_dust = kInf;
      for (const DustVolume& dust : scene.dust) {
        const Vec3 oc = o - dust.center;
        const double b = oc.dot(d);
        const double c = oc.squaredNorm() - dust.radius_m * dust.radius_m;
        const double disc = b * b - c;
        if (disc <= 0.0) {
          continue;
        }
        const double sq = std::sqrt(disc);
        const double t0 = std::max(-b - sq, 0.0);
        const double t1 = std::min(-b + sq, t_solid);
        if (t1 <= t0) {
          continue;
        }
        const double u_hit = uniform(rng);
        const double u_depth = uniform(rng);
        if (u_hit < dust.hit_probability) {
          t_dust = std::min(t_dust, t0 + u_depth * (t1 - t0));
        }
      }

      const auto emit = [&](double t, float intensity, ReturnType type) {
        if (noisy) {
          t = std::max(0.0, t + noise(rng));
        }
        if (!(t >= lidar.min_range_m && t <= lidar.max_range_m)) {
          return;
        }
        const Vec3 p = t * d_sensor;
        cloud.points.push_back(Point{static_cast<float>(p.x()), static_cast<float>(p.y()),
                                     static_cast<float>(p.z()), intensity,
                                     static_cast<std::uint16_t>(ring), type, 0});
      };
      const bool solid = std::isfinite(t_solid);
      const float solid_intensity = surfaceIntensity(d, normal);
      if (std::isfinite(t_dust)) {
        if (scene.dual_return && solid) {
          emit(t_dust, kDustIntensity, ReturnType::Strongest);
          emit(t_solid, solid_intensity, ReturnType::Last);
        } else {
          emit(t_dust, kDustIntensity, scene.dual_return ? ReturnType::Both : ReturnType::Single);
        }
      } else if (solid) {
        emit(t_solid, solid_intensity, scene.dual_return ? ReturnType::Both : ReturnType::Single);
      }
    }
  }
  return cloud;
}

}  // namespace burrow
