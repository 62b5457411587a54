#pragma once
/// @file
/// The floors of the heading test of thesis §3.5.2 ("maintain a constant heading while moving
/// forward on different terrain types, such as flat tile, dirt, and gravel"), simulated: each
/// sets the wheels' rolling resistance and lateral friction and the roughness of the surface
/// (a seeded random height field). The values are chosen to differ as those floors do, not
/// measured; docs/vehicle.md ("System identification") lists them.

#include <cstdint>
#include <memory>
#include <string>

#include "burrow/core/types.hpp"
#include "burrow/vehicle/ground.hpp"
#include "burrow/vehicle/rigid_body.hpp"

namespace burrow::sysid {

/// A test floor.
struct Floor {
  std::string name{"flat"};
  double rolling_resistance{0.05};   ///< WheelParams::rolling_resistance C_rr, >= 0
  double friction_coefficient{0.6};  ///< WheelParams::friction_coefficient mu, >= 0
  /// Heights uniform in [-bump_height_m, bump_height_m] at every grid node [m], >= 0; 0 = a
  /// plane through the origin.
  double bump_height_m{0.0};
  double bump_cell_m{0.1};  ///< grid spacing of the bumps [m], > 0
  std::uint64_t seed{1};    ///< of the heights

  /// @throws ConfigError naming the field and the value.
  void validate() const;
};

/// Flat tile: C_rr 0.05, mu 0.6, no bumps (the wheels' defaults).
[[nodiscard]] Floor flatFloor();
/// Dirt: C_rr 0.10, mu 0.5, +-5 mm bumps on a 0.2 m grid.
[[nodiscard]] Floor dirtFloor();
/// Gravel-like: C_rr 0.15, mu 0.45, +-6 mm bumps on a 0.05 m grid.
[[nodiscard]] Floor gravelFloor();

/// The wheels on `floor`: `base` with its rolling resistance and friction replaced.
[[nodiscard]] vehicle::WheelParams wheelsOn(const Floor& floor, vehicle::WheelParams base = {});

/// The surface of `floor` over the rectangle [min_xy, max_xy] (world frame, metres): a
/// PlaneGround without bumps, else a HeightfieldGround (no surface outside the rectangle).
/// Deterministic given the floor's seed (the heights do not depend on the standard library).
/// @throws ConfigError if the floor or the rectangle is invalid.
[[nodiscard]] std::unique_ptr<vehicle::GroundQuery> makeGround(const Floor& floor,
                                                               const Vec2& min_xy_m,
                                                               const Vec2& max_xy_m);

}  // namespace burrow::sysid
