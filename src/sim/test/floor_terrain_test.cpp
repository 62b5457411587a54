// The floor features seen by the terrain analysis (issue 5): the ground of each environment,
// sampled straight down on a jittered 2 cm lattice, classified by FastTerrainAnalyzer with the
// default capability (0.12 m wheels, 20 deg) at 0.2 m cells, TerrainMapper's default.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

#include "burrow/sim/environments.hpp"
#include "burrow/sim/world.hpp"
#include "burrow/terrain/terrain_analyzer.hpp"

namespace burrow::sim {
namespace {

using terrain::TerrainClass;

// Fractions of the analysed cells (with a plane) per class over x in [x0, x1], |y| <= 0.8.
std::array<double, 4> classFractions(const std::string& name, double x0, double x1,
                                     double resolution_m = 0.2, double wheel_radius_m = 0.12) {
  const auto env = makeBuiltinEnvironment(name, 7);
  EXPECT_TRUE(env.has_value());
  const World world(env->mesh);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::vector<Vec3f> cloud;
  for (double x = x0; x < x1; x += 0.02) {
    for (double y = -0.8; y < 0.8; y += 0.02) {
      const double px = x + jitter(rng);
      const double py = y + jitter(rng);
      const auto g = groundHeightBelow(world, Vec3(px, py, env->ceiling_height_m - 0.01), 20.0);
      if (g) {
        cloud.emplace_back(static_cast<float>(px), static_cast<float>(py),
                           static_cast<float>(*g));
      }
    }
  }
  terrain::TerrainParams params;
  params.resolution_m = resolution_m;
  params.vehicle.wheel_radius_m = wheel_radius_m;
  params.ground.min_z_m = -1.0;
  params.ground.max_z_m = 2.0;
  terrain::GridSpec grid;
  grid.resolution_m = resolution_m;
  grid.origin_x_m = x0;
  grid.origin_y_m = -0.8;
  grid.cols = static_cast<std::uint32_t>((x1 - x0) / resolution_m + 0.5);
  grid.rows = static_cast<std::uint32_t>(1.6 / resolution_m + 0.5);
  const auto map = terrain::FastTerrainAnalyzer().analyze(cloud, params, grid);
  EXPECT_TRUE(map.has_value());
  const auto counts = map->classCounts();
  const double known = static_cast<double>(counts[1] + counts[2] + counts[3]);
  EXPECT_GT(known, 0.9 * static_cast<double>(grid.cellCount())) << name;
  return {0.0, counts[1] / known, counts[2] / known, counts[3] / known};
}

TEST(FloorTerrain, ClassesMatchTheIntent) {
  // Flat floor before the features: easy.
  EXPECT_GT(classFractions("rock_field", 2.0, 6.0)[1], 0.99);
  // Gravel: rough but rollable, mostly difficult, (almost) never untraversable.
  const auto gravel = classFractions("gravel_bumps", 7.2, 11.8);
  EXPECT_GT(gravel[2], 0.7) << gravel[1] << " " << gravel[2] << " " << gravel[3];
  EXPECT_LT(gravel[3], 0.02);
  // At 0.1 m cells the flanks of single pebbles read as too steep in a few cells.
  const auto fine = classFractions("gravel_bumps", 7.2, 11.8, 0.1);
  EXPECT_GT(fine[2], 0.4);
  EXPECT_LT(fine[3], 0.1);
  // Rocks and rubble: mostly untraversable.
  EXPECT_GT(classFractions("rock_field", 7.2, 11.8)[3], 0.6);
  EXPECT_GT(classFractions("rubble_field", 7.2, 11.8)[3], 0.6);
  // Ramps (the slope itself, away from the foot and the top edge).
  const auto gentle = classFractions("gentle_ramp", 6.5, 11.5);
  EXPECT_GT(gentle[1] + gentle[2], 0.95);
  EXPECT_GT(classFractions("steep_ramp", 6.2, 7.2)[3], 0.95);
  // The step edge is untraversable, the raised floor easy.
  const auto step = classFractions("step_up_down", 6.5, 7.5);
  EXPECT_GT(step[3], 0.1);
  EXPECT_GT(classFractions("step_up_down", 8.0, 12.0)[1], 0.99);
}

}  // namespace
}  // namespace burrow::sim
