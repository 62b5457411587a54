#pragma once
/// @file
/// Simulated range sensors: a spinning multi-beam LIDAR (VLP-16 by default, thesis §9.2), a
/// depth-camera variant, LIDAR height (clearance) sensors and the sonar bottom clearance (§9.2.2).
///
/// All sensors are const after construction; scan() and the free functions may run concurrently
/// on the same objects provided each thread passes its own random engine.

#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "burrow/core/point_cloud.hpp"
#include "burrow/core/types.hpp"
#include "burrow/sim/environments.hpp"
#include "burrow/sim/world.hpp"

namespace burrow::sim {

/// Parameters of a spinning LIDAR. Defaults: Velodyne VLP-16 (16 rings over +-15 deg, 0.2 deg
/// azimuth steps at 10 Hz, 0.5 m blind zone observed in the thesis, 100 m range).
struct LidarParams {
  int rings{16};                                  ///< number of beams (>= 1)
  double min_elevation_rad{-0.2617993877991494};  ///< lowest beam, ring 0 [rad] (-15 deg)
  double max_elevation_rad{0.2617993877991494};   ///< highest beam [rad] (+15 deg)
  int azimuth_steps{1800};                        ///< firings per revolution (or per FOV) (>= 1)
  double horizontal_fov_rad{6.283185307179586};   ///< (0, 2 pi]; < 2 pi: centred on +x [rad]
  double rate_hz{10.0};                           ///< scans per second [Hz] (> 0)
  double min_range_m{0.5};         ///< returns closer than this are dropped [m] (>= 0)
  double max_range_m{100.0};       ///< [m] (> min_range_m)
  double range_noise_std_m{0.01};  ///< range noise std [m] (>= 0); near-Gaussian
                                   ///< (Irwin-Hall n = 4, bounded at +-3.46 std)
  bool dual_return{false};         ///< emit strongest and last returns (§6.3.2)

  /// @throws ConfigError naming the bad field.
  void validate() const;
  /// Rays per scan: rings * azimuth_steps.
  [[nodiscard]] std::size_t raysPerScan() const;
};

/// An Intel RealSense D435-like depth camera as a LIDAR: 86 x 57 deg field of view sampled on a
/// 144 x 96 grid of rays, 0.3-10 m, 15 Hz. Rows are cones of constant elevation (a simplification
/// of the pinhole model).
LidarParams depthCameraParams();

/// Simulated LIDAR. The unit directions are computed once at construction; directions() lists
/// them column by column (all rings of one azimuth are consecutive), the firing order.
///
/// Output points are in the SENSOR frame (x forward, y left, z up), ordered ring by ring (ring
/// 0 first), azimuth ascending within a ring (rays are cast in that order: packets of 16
/// neighbouring azimuths are coherent), with:
/// - ring: 0 = lowest elevation;
/// - intensity: walls 20 + 80 |cos(incidence)| (20-100), dust 200-255 (strong near returns);
/// - return_type: Single in single-return mode (the strongest return: dust if it is hit); in
///   dual-return mode Both when only a wall is hit, otherwise the dust point as Strongest and the
///   wall behind it (if in range) as Last.
/// Returns closer than min_range_m (after noise) are dropped; misses produce no point.
/// Dust model: a ray crossing a dust sphere along a chord of length l is scattered with
/// probability 1 - exp(-density * l), at a uniformly random distance along the chord.
class Lidar {
 public:
  /// @throws ConfigError when the parameters are invalid.
  explicit Lidar(LidarParams params = {});

  /// One full scan (all rays cast from the same pose; motion during the sweep is ignored).
  /// @param world geometry
  /// @param T_world_sensor sensor pose
  /// @param stamp written to the cloud [s]
  /// @param dust dust volumes in the world frame (may be empty)
  /// @param rng random engine for noise and dust: one draw seeds the scan's own fast generator,
  ///        so the output is a deterministic function of the engine's state
  /// @return cloud in Frame::Sensor
  [[nodiscard]] PointCloud scan(const World& world, const Transform3& T_world_sensor, double stamp,
                                std::span<const DustVolume> dust, std::mt19937_64& rng) const;

  /// As scan(), into `out` (its points are replaced): a caller scanning every 100 ms reuses the
  /// cloud's storage instead of allocating 28,800 points each time. Same output as scan().
  void scan(const World& world, const Transform3& T_world_sensor, double stamp,
            std::span<const DustVolume> dust, std::mt19937_64& rng, PointCloud& out) const;

  [[nodiscard]] const LidarParams& params() const { return params_; }
  /// Unit ray directions in the sensor frame (raysPerScan() of them).
  [[nodiscard]] std::span<const Vec3f> directions() const { return directions_; }
  /// Ring of each ray, parallel to directions().
  [[nodiscard]] std::span<const std::uint16_t> rings() const { return rings_; }
  /// Elevation of each ring [rad], ring 0 first.
  [[nodiscard]] const std::vector<double>& ringElevations() const { return elevations_; }

 private:
  LidarParams params_;
  std::vector<double> elevations_;
  std::vector<Vec3f> directions_;
  std::vector<std::uint16_t> rings_;
  std::vector<Vec3f> scan_dirs_;  // directions_ ring by ring: the casting and output order
  std::vector<std::uint16_t> scan_rings_;
};

/// LIDAR-based height sensor looking straight up or down from the body (the clearance sensors of
/// the real vehicle): `points` rays spread over a cone in a sunflower pattern.
struct HeightSensorParams {
  int points{64};                             ///< rays (>= 1)
  double half_angle_rad{0.2617993877991494};  ///< cone half angle [rad] in [0, 1.2] (15 deg)
  double min_range_m{0.05};                   ///< [m] (>= 0)
  double max_range_m{10.0};                   ///< [m] (> min_range_m)
  double range_noise_std_m{0.01};             ///< [m] (>= 0)
  void validate() const;                      ///< @throws ConfigError
};

/// Height-sensor cloud in the BODY frame (Frame::Body): rays around -z (`up` false) or +z of the
/// body, from the body origin.
/// @param T_world_body body pose
/// @throws ConfigError when the parameters are invalid.
PointCloud heightCloud(const World& world, const Transform3& T_world_body, bool up,
                       const HeightSensorParams& params, std::mt19937_64& rng);

/// Clearance from a height cloud: median of |z| of the points [m]; empty when there is none.
std::optional<double> clearance(const PointCloud& height_cloud);

/// heightCloud + clearance: bottom (up = false) or top (up = true) clearance [m].
std::optional<double> clearance(const World& world, const Transform3& T_world_body, bool up,
                                const HeightSensorParams& params, std::mt19937_64& rng);

/// Sonar bottom clearance of the thesis simulator (§9.2.2, eq. sim_bottom_clearance):
/// d_bc = min(d_s1, d_s2) + r_wheel, with one noiseless downward (-z world) ray from the sonar at
/// the bottom of each wheel.
/// @param wheel1_world, wheel2_world sonar positions (lowest point of each wheel), world [m]
/// @param wheel_radius [m]
/// @param max_range sonar range [m]
/// @return the clearance [m]; a sonar that sees nothing is ignored; empty when both see nothing.
std::optional<double> sonarBottomClearance(const World& world, const Vec3& wheel1_world,
                                           const Vec3& wheel2_world, double wheel_radius,
                                           double max_range);

/// Top clearance by one upward (+z world) ray from `p_world` [m]; empty on a miss within
/// max_range.
std::optional<double> topClearance(const World& world, const Vec3& p_world, double max_range);

}  // namespace burrow::sim
