#pragma once
/// @file
/// Procedural test environments of the unit-test simulator (thesis ch. 9, §7.3, §6.3.2).
///
/// Every generator lays the free space out in 2D (a union of thick paths and polygons minus solid
/// pillars and door frames), samples its signed distance on a 5 cm grid, extracts the wall contours
/// with marching squares, merges collinear runs and extrudes them into walls between the floor
/// (z = 0) and the ceiling. Floor and ceiling are single quads over the bounds, so the walls close
/// the free space: no ray from inside escapes. Obstacles on the floor or ceiling are boxes.
/// The world frame is x forward along the first leg, y left, z up; the start is near x = 0.
/// See docs/environments.md for the parameters and the built-in suite.

#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "burrow/core/types.hpp"
#include "burrow/sim/mesh.hpp"

namespace burrow::sim {

class World;

/// An x-y box with optional z limits, world frame [m].
struct Region {
  Vec2 min{Vec2::Zero()};
  Vec2 max{Vec2::Zero()};
  std::optional<double> z_min;  ///< no lower z limit when empty
  std::optional<double> z_max;  ///< no upper z limit when empty

  /// True when `p` [m] is inside (bounds inclusive).
  [[nodiscard]] bool contains(const Vec3& p) const;
};

/// A sphere of airborne dust seen by the LIDAR (thesis §6.3.2).
struct DustVolume {
  Vec3 center{Vec3::Zero()};  ///< world frame [m]
  double radius_m{1.0};       ///< [m]
  double density{1.0};        ///< hit probability per metre of travel [1/m]
};

/// A generated environment.
struct Environment {
  std::string name;
  TriangleMesh mesh;                  ///< world frame [m]
  Vec3 start_position{Vec3::Zero()};  ///< body origin at the start, world frame [m]; z is a
                                      ///< body height above the floor (kStartHeight)
  double start_yaw_rad{0.0};          ///< [rad]
  Region success;                     ///< reaching it ends the run successfully
  double ceiling_height_m{3.0};       ///< floor to ceiling [m] (the floor is z = 0)
  std::vector<DustVolume> dust;       ///< empty for a clear environment
  bool requires_flight{false};        ///< true when rolling alone cannot reach `success`
  double min_width_m{0.0};            ///< narrowest free width along the route [m]
};

/// Height of the start position above the floor [m].
inline constexpr double kStartHeight = 0.6;

/// Straight corridor along +x.
struct CorridorParams {
  double width_m{2.0};    ///< [m] (>= 0.5)
  double length_m{20.0};  ///< [m] (>= 4)
  double height_m{2.5};   ///< floor to ceiling [m] (>= 1.5)
  /// @throws ConfigError naming the bad field.
  void validate() const;
};

/// Two straight legs joined by a sharp (mitred) corner turning left.
struct CornerParams {
  double angle_deg{90.0};  ///< heading change at the corner [deg] in [10, 150]
  double width_m{2.0};     ///< [m] (>= 0.5)
  double leg1_m{8.0};      ///< first leg, start to corner [m] (>= 3)
  double leg2_m{8.0};      ///< second leg, corner to end [m] (>= 3)
  double height_m{2.5};    ///< [m] (>= 1.5)
  void validate() const;   ///< @throws ConfigError
};

/// Straight lead-in, circular arc turning left, straight lead-out.
struct CurveParams {
  double radius_m{4.0};    ///< radius of the centre line [m] (> width / 2)
  double sweep_deg{90.0};  ///< heading change over the arc [deg] in [10, 270]
  double width_m{2.0};     ///< [m] (>= 0.5)
  double lead_m{5.0};      ///< length of each straight [m] (>= 2)
  double height_m{2.5};    ///< [m] (>= 1.5)
  void validate() const;   ///< @throws ConfigError
};

/// Horizontal sine-wave maze (thesis §7.3, fig. "Horizontal sine wave schematic"): a corridor whose
/// centre line is y = amplitude * sin(2 pi x / wavelength), with doorways, narrow passages and
/// pillars in the middle of the space placed at seeded stations.
struct SinusoidMazeParams {
  double length_m{48.0};          ///< along x [m] (>= 20)
  double amplitude_m{3.0};        ///< of the centre line [m] (>= 0)
  double wavelength_m{16.0};      ///< [m] (>= 4)
  double width_m{3.0};            ///< nominal width [m] (>= 2)
  double height_m{2.5};           ///< [m] (>= 1.5)
  double doorway_width_m{1.0};    ///< gap of a doorway [m] (>= 0.8, < width)
  double narrow_width_m{1.2};     ///< width of a narrow passage [m] (>= 0.8, < width)
  double narrow_length_m{3.0};    ///< [m] (> 0)
  double pillar_radius_m{0.25};   ///< [m] (> 0)
  double station_spacing_m{5.0};  ///< between obstacles [m] (>= 3)
  std::uint64_t seed{1};          ///< obstacle order and offsets
  void validate() const;          ///< @throws ConfigError
};

/// Vertical sine wave (thesis §7.3): a corridor with obstacles alternately on the floor and hanging
/// from the ceiling, so the vehicle must climb and descend. Requires flight.
struct VerticalSinusoidParams {
  double length_m{30.0};           ///< [m] (>= 10)
  double width_m{2.5};             ///< [m] (>= 1)
  double height_m{3.0};            ///< [m] (>= 2)
  double path_amplitude_m{1.0};    ///< lateral sine of the centre line [m] (>= 0)
  double path_wavelength_m{20.0};  ///< [m] (>= 4)
  double obstacle_height_m{1.2};   ///< how far each obstacle reaches in [m] (< height - 0.8)
  double obstacle_depth_m{0.6};    ///< along the path [m] (> 0)
  double spacing_m{5.0};           ///< between obstacles [m] (>= 2)
  std::uint64_t seed{1};           ///< which comes first (floor or ceiling) and jitter
  void validate() const;           ///< @throws ConfigError
};

/// A 'T' (arms at +-90 degrees) or 'Y' (arms at +-arm_angle) junction for frontier exploration.
/// Success is at the end of the left (+y side) arm.
struct JunctionParams {
  bool y_shape{false};         ///< false: T, true: Y
  double arm_angle_deg{45.0};  ///< Y only: angle of each arm from the stem direction [deg] (15-80)
  double width_m{2.0};         ///< [m] (>= 0.8)
  double stem_m{8.0};          ///< start to junction [m] (>= 3)
  double arm_m{8.0};           ///< junction to each arm end [m] (>= 3)
  double height_m{2.5};        ///< [m] (>= 1.5)
  void validate() const;       ///< @throws ConfigError
};

/// Entry corridor, three parallel paths around two solid blocks (a wide one, a medium one and a
/// narrow one through the middle), and an exit corridor: several routes and loops.
struct MultiPathParams {
  double entry_m{6.0};         ///< [m] (>= 3)
  double loop_length_m{16.0};  ///< length of the parallel section [m] (>= 6)
  double wide_width_m{2.0};    ///< right path (-y) [m] (>= 0.8)
  double medium_width_m{1.4};  ///< left path (+y) [m] (>= 0.8)
  double narrow_width_m{0.9};  ///< middle path [m] (>= 0.8)
  double block_width_m{3.0};   ///< y size of each solid block [m] (>= 1)
  double width_m{2.0};         ///< entry and exit corridors [m] (>= 0.8)
  double height_m{2.5};        ///< [m] (>= 1.5)
  void validate() const;       ///< @throws ConfigError
};

/// A mine-like tunnel: a gently winding corridor whose walls are displaced (in 3D) by seeded smooth
/// value noise. Floor and ceiling stay flat so the vehicle can roll.
struct RoughTunnelParams {
  double length_m{30.0};              ///< [m] (>= 10)
  double width_m{3.0};                ///< nominal width [m] (>= 1.5)
  double height_m{3.0};               ///< [m] (>= 1.5)
  double winding_amplitude_m{1.5};    ///< lateral sine of the centre line [m] (>= 0)
  double winding_wavelength_m{20.0};  ///< [m] (>= 4)
  double roughness_m{0.3};     ///< wall displacement amplitude [m] (>= 0, width - 4 * it >= 0.8)
  double feature_size_m{1.5};  ///< noise correlation length [m] (> 0.2)
  double wall_resolution_m{0.25};  ///< wall mesh spacing [m] (in [0.05, 1])
  std::uint64_t seed{1};
  void validate() const;  ///< @throws ConfigError
};

/// A straight tunnel with dust clouds along it (thesis §6.3.2).
struct DustyTunnelParams {
  CorridorParams corridor{3.0, 30.0, 3.0};
  int clouds{3};               ///< number of dust spheres (>= 0)
  double cloud_radius_m{1.5};  ///< [m] (> 0)
  double density{2.0};         ///< hit probability per metre [1/m] (>= 0)
  std::uint64_t seed{1};       ///< jitter of the cloud positions
  void validate() const;       ///< @throws ConfigError
};

/// A straight tunnel closed by a floor-standing barrier across its full width; only flying over it
/// reaches the far end (requires_flight = true).
struct BarrierTunnelParams {
  CorridorParams corridor{2.5, 20.0, 3.0};
  double barrier_x_m{10.0};         ///< distance from the start end [m]
  double barrier_height_m{1.5};     ///< [m] (ceiling gap = height - barrier_height >= 0.8)
  double barrier_thickness_m{0.3};  ///< [m] (> 0)
  void validate() const;            ///< @throws ConfigError
};

/// @name Generators. Each validates its parameters (throws ConfigError) and is deterministic for a
/// given seed.
///@{
Environment corridor(const CorridorParams& params = {});
Environment corner(const CornerParams& params = {});
Environment curve(const CurveParams& params = {});
Environment sinusoidMaze(const SinusoidMazeParams& params = {});
Environment verticalSinusoid(const VerticalSinusoidParams& params = {});
Environment junction(const JunctionParams& params = {});
Environment multiPath(const MultiPathParams& params = {});
Environment roughTunnel(const RoughTunnelParams& params = {});
Environment dustyTunnel(const DustyTunnelParams& params = {});
Environment barrierTunnel(const BarrierTunnelParams& params = {});
///@}

/// Names of the built-in suite, in a stable order.
std::vector<std::string> builtinEnvironmentNames();

/// Builds a built-in environment by name; `seed` feeds the seeded generators.
/// @return the environment or an error listing the known names.
std::expected<Environment, std::string> makeBuiltinEnvironment(std::string_view name,
                                                               std::uint64_t seed = 1);

/// Height of the highest surface below (x, y) seen from just under the ceiling: the floor, or the
/// top of a floor obstacle [m]. Empty when the vertical ray misses (outside the mesh).
std::optional<double> groundHeight(const Environment& env, const World& world, const Vec2& xy);

}  // namespace burrow::sim
