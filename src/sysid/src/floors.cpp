#include "burrow/sysid/floors.hpp"

#include <cmath>
#include <random>
#include <vector>

#include "burrow/core/validation.hpp"

namespace burrow::sysid {

void Floor::validate() const {
  const std::string prefix = "Floor(" + name + ")";
  validation::requireNonNegative(prefix, "rolling_resistance", rolling_resistance);
  validation::requireNonNegative(prefix, "friction_coefficient", friction_coefficient);
  validation::requireNonNegative(prefix, "bump_height_m", bump_height_m);
  validation::requirePositive(prefix, "bump_cell_m", bump_cell_m);
}

Floor flatFloor() { return Floor{}; }

Floor dirtFloor() {
  Floor f;
  f.name = "dirt";
  f.rolling_resistance = 0.10;
  f.friction_coefficient = 0.5;
  f.bump_height_m = 0.005;
  f.bump_cell_m = 0.2;
  f.seed = 2;
  return f;
}

Floor gravelFloor() {
  Floor f;
  f.name = "gravel";
  f.rolling_resistance = 0.15;
  f.friction_coefficient = 0.45;
  f.bump_height_m = 0.006;
  f.bump_cell_m = 0.05;
  f.seed = 3;
  return f;
}

vehicle::WheelParams wheelsOn(const Floor& floor, vehicle::WheelParams base) {
  base.rolling_resistance = floor.rolling_resistance;
  base.friction_coefficient = floor.friction_coefficient;
  return base;
}

std::unique_ptr<vehicle::GroundQuery> makeGround(const Floor& floor, const Vec2& min_xy_m,
                                                 const Vec2& max_xy_m) {
  floor.validate();
  if (!min_xy_m.allFinite() || !max_xy_m.allFinite() || !(max_xy_m.x() > min_xy_m.x()) ||
      !(max_xy_m.y() > min_xy_m.y())) {
    throw ConfigError("makeGround: the rectangle must be finite with max > min");
  }
  if (floor.bump_height_m == 0.0) {
    return std::make_unique<vehicle::PlaneGround>();
  }
  const Vec2 size = max_xy_m - min_xy_m;
  const int columns = static_cast<int>(std::ceil(size.x() / floor.bump_cell_m)) + 1;
  const int rows = static_cast<int>(std::ceil(size.y() / floor.bump_cell_m)) + 1;
  std::mt19937_64 engine(floor.seed);
  std::vector<double> heights(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows));
  for (double& h : heights) {
    const double unit = static_cast<double>(engine() >> 11U) * 0x1.0p-53;  // [0, 1)
    h = floor.bump_height_m * (2.0 * unit - 1.0);
  }
  return std::make_unique<vehicle::HeightfieldGround>(min_xy_m, floor.bump_cell_m, columns,
                                                      std::move(heights));
}

}  // namespace burrow::sysid
