#include "burrow/terrain/terrain_map.hpp"

#include <limits>

namespace burrow::terrain {

void TerrainMap::reset(const GridSpec& spec) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  grid = spec;
  const std::size_t cells = spec.cellCount();
  count.assign(cells, 0U);
  elevation_m.assign(cells, kNaN);
  plane_z_m.assign(cells, kNaN);
  plane_dzdx.assign(cells, kNaN);
  plane_dzdy.assign(cells, kNaN);
  roughness_m2.assign(cells, kNaN);
  slope_rad.assign(cells, kNaN);
  step_m.assign(cells, kNaN);
  cls.assign(cells, TerrainClass::Unknown);
  cost.assign(cells, kNaN);
  stats = {};
}

std::array<std::size_t, 4> TerrainMap::classCounts() const {
  std::array<std::size_t, 4> counts{};
  for (const TerrainClass c : cls) {
    ++counts[static_cast<std::size_t>(c)];
  }
  return counts;
}

}  // namespace burrow::terrain
