#pragma once
/// @file
/// Analytic VLP-16-like scans of simple scenes (boxes, a straight tunnel, dust spheres), for
/// tests, benchmarks and the demo. The full simulator (burrow::sim) ray casts meshes instead.

#include <cstdint>
#include <vector>

#include "burrow/core/point_cloud.hpp"
#include "burrow/core/types.hpp"

namespace burrow {

/// A spinning multi-beam LIDAR. Defaults: Velodyne VLP-16.
struct LidarModel {
  std::uint32_t rings{16};
  double min_elevation_rad{-0.2617993877991494};  ///< -15 deg
  double max_elevation_rad{0.2617993877991494};   ///< +15 deg
  std::uint32_t azimuth_steps{1800};              ///< 0.2 deg
  double horizontal_fov_rad{6.283185307179586};   ///< centred on +x
  double min_range_m{
      0.0};  ///< the synthetic scan reports everything; filtering is the planner's job
  double max_range_m{100.0};
  double range_noise_std_m{0.0};
};

/// Dust: spheres of particles; a ray through one returns a strong near point with probability
/// `hit_probability` per sphere.
struct DustVolume {
  Vec3 center{Vec3::Zero()};
  double radius_m{0.5};
  double hit_probability{0.6};
};

/// Scene in the world frame: a straight tunnel along +x (walls at y = +-width/2, floor z = 0,
/// ceiling z = height), plus solid axis-aligned boxes and dust volumes.
struct SyntheticScene {
  bool tunnel{true};
  double tunnel_width_m{4.0};
  double tunnel_height_m{3.0};
  std::vector<std::pair<Vec3, Vec3>> boxes;  ///< (min, max) corners [m]
  std::vector<DustVolume> dust;
  bool dual_return{false};  ///< emit strongest + last returns when dust is hit
};

/// Casts one sweep from `T_world_sensor`. Points are in the sensor frame with ring and return
/// type set; misses produce no point. Deterministic for a given seed.
PointCloud syntheticScan(const SyntheticScene& scene, const Transform3& T_world_sensor,
                         const LidarModel& lidar = {}, std::uint64_t seed = 1, double stamp = 0.0);

}  // namespace burrow
