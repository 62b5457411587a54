#include "burrow/terrain/terrain_params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "burrow/core/error.hpp"
#include "burrow/terrain/landing.hpp"
#include "burrow/terrain/ransac_terrain_analyzer.hpp"

namespace burrow::terrain {
namespace {

std::string errorOf(const TerrainParams& p) {
  try {
    p.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(TerrainParams, DefaultsAreValid) {
  EXPECT_NO_THROW(TerrainParams{}.validate());
  EXPECT_NO_THROW(RansacParams{}.validate("ransac"));
  EXPECT_NO_THROW(LandingParams{}.validate());
}

TEST(TerrainParams, ErrorsNameTheFieldAndValue) {
  TerrainParams p;
  p.resolution_m = -0.1;
  EXPECT_NE(errorOf(p).find("terrain.resolution_m"), std::string::npos) << errorOf(p);
  EXPECT_NE(errorOf(p).find("-0.1"), std::string::npos);
  p = {};
  p.resolution_m = std::nan("");
  EXPECT_NE(errorOf(p).find("resolution_m"), std::string::npos);
  p = {};
  p.min_points_per_cell = 2;
  EXPECT_NE(errorOf(p).find("terrain.min_points_per_cell"), std::string::npos);
  p = {};
  p.vehicle.wheel_radius_m = 0.0;
  EXPECT_NE(errorOf(p).find("terrain.vehicle.wheel_radius_m"), std::string::npos);
  p = {};
  p.vehicle.max_roll_slope_rad = deg2rad(95.0);
  EXPECT_NE(errorOf(p).find("terrain.vehicle.max_roll_slope_rad"), std::string::npos);
  EXPECT_NE(errorOf(p).find("95 deg"), std::string::npos) << errorOf(p);
  p = {};
  p.ground.max_z_m = p.ground.min_z_m - 1.0;
  EXPECT_NE(errorOf(p).find("terrain.ground.max_z_m"), std::string::npos);
  p = {};
  p.classes.easy_step_fraction = 1.5;
  EXPECT_NE(errorOf(p).find("terrain.classes.easy_step_fraction"), std::string::npos);
  p = {};
  p.max_cells = 0;
  EXPECT_NE(errorOf(p).find("terrain.max_cells"), std::string::npos);
}

TEST(TerrainParams, ThresholdsFollowTheHardwareCapability) {
  TerrainParams p;
  p.vehicle.wheel_radius_m = 0.1;
  p.vehicle.max_roll_slope_rad = deg2rad(30.0);
  p.vehicle.max_step_fraction = 0.5;
  p.vehicle.max_roughness_fraction = 0.2;
  p.classes.easy_slope_fraction = 0.5;
  p.classes.easy_roughness_fraction = 0.25;
  p.classes.easy_step_fraction = 0.2;
  const ClassThresholds t = p.thresholds();
  EXPECT_NEAR(t.max_slope_rad, deg2rad(30.0), 1e-12);
  EXPECT_NEAR(t.easy_max_slope_rad, deg2rad(15.0), 1e-12);
  EXPECT_NEAR(t.max_step_m, 0.05, 1e-12);
  EXPECT_NEAR(t.easy_max_step_m, 0.01, 1e-12);
  EXPECT_NEAR(t.max_roughness_m, 0.02, 1e-12);
  EXPECT_NEAR(t.easy_max_roughness_m, 0.005, 1e-12);
}

TEST(TerrainParams, ClassNames) {
  EXPECT_EQ(toString(TerrainClass::Unknown), "unknown");
  EXPECT_EQ(toString(TerrainClass::Easy), "easy");
  EXPECT_EQ(toString(TerrainClass::Difficult), "difficult");
  EXPECT_EQ(toString(TerrainClass::Untraversable), "untraversable");
}

TEST(RansacParams, ConstructorRejectsBadParams) {
  RansacParams p;
  p.distance_threshold_m = 0.0;
  EXPECT_THROW(RansacTerrainAnalyzer{p}, ConfigError);
}

}  // namespace
}  // namespace burrow::terrain
