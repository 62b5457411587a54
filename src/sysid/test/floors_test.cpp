// The test floors: they differ as stated, are deterministic, and the surface is where it says.
#include "burrow/sysid/floors.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "burrow/core/error.hpp"

namespace burrow::sysid {
namespace {

TEST(Floors, RougherFloorsResistMoreAndGripLess) {
  const Floor flat = flatFloor();
  const Floor dirt = dirtFloor();
  const Floor gravel = gravelFloor();
  EXPECT_LT(flat.rolling_resistance, dirt.rolling_resistance);
  EXPECT_LT(dirt.rolling_resistance, gravel.rolling_resistance);
  EXPECT_GT(flat.friction_coefficient, gravel.friction_coefficient);
  EXPECT_EQ(flat.bump_height_m, 0.0);
  EXPECT_LT(dirt.bump_height_m, gravel.bump_height_m);
  const vehicle::WheelParams w = wheelsOn(gravel);
  EXPECT_EQ(w.rolling_resistance, gravel.rolling_resistance);
  EXPECT_EQ(w.friction_coefficient, gravel.friction_coefficient);
  EXPECT_EQ(w.radius_m, vehicle::WheelParams{}.radius_m);
}

TEST(Floors, FlatIsThePlaneAndBumpsStayInTheirBand) {
  const auto flat = makeGround(flatFloor(), Vec2(-1, -1), Vec2(1, 1));
  const auto q = flat->closestPoint(Vec3(0.3, 0.2, 0.15), 1.0);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->z(), 0.0, 1e-12);

  const Floor g = gravelFloor();
  const auto gravel = makeGround(g, Vec2(-1, -1), Vec2(3, 1));
  double lo = 1.0;
  double hi = -1.0;
  for (double x = -0.9; x < 2.9; x += 0.013) {
    const auto p = gravel->closestPoint(Vec3(x, 0.1, 0.2), 0.5);
    ASSERT_TRUE(p.has_value()) << x;
    lo = std::min(lo, p->z());
    hi = std::max(hi, p->z());
  }
  EXPECT_GE(lo, -g.bump_height_m - 1e-12);
  EXPECT_LE(hi, g.bump_height_m + 1e-12);
  EXPECT_GT(hi - lo, g.bump_height_m);  // it is rough
  // Outside the rectangle there is no surface.
  EXPECT_FALSE(gravel->closestPoint(Vec3(10.0, 0.0, 0.1), 0.5).has_value());
}

TEST(Floors, SameSeedSameSurface) {
  const auto a = makeGround(dirtFloor(), Vec2(0, 0), Vec2(2, 2));
  const auto b = makeGround(dirtFloor(), Vec2(0, 0), Vec2(2, 2));
  Floor other = dirtFloor();
  other.seed = 99;
  const auto c = makeGround(other, Vec2(0, 0), Vec2(2, 2));
  const Vec3 p(1.03, 0.77, 0.2);
  EXPECT_EQ(a->closestPoint(p, 0.5)->z(), b->closestPoint(p, 0.5)->z());
  EXPECT_NE(a->closestPoint(p, 0.5)->z(), c->closestPoint(p, 0.5)->z());
}

TEST(Floors, BadFloorsAndRectanglesAreConfigErrors) {
  Floor f = gravelFloor();
  f.bump_cell_m = 0.0;
  EXPECT_THROW((void)makeGround(f, Vec2(0, 0), Vec2(1, 1)), ConfigError);
  f = gravelFloor();
  f.rolling_resistance = -0.1;
  EXPECT_THROW(f.validate(), ConfigError);
  EXPECT_THROW((void)makeGround(gravelFloor(), Vec2(1, 0), Vec2(0, 1)), ConfigError);
}

}  // namespace
}  // namespace burrow::sysid
