#include "burrow/terrain/plane_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "burrow/core/angles.hpp"

namespace burrow::terrain {
namespace {

TEST(PlaneFit, FewerThanThreePointsHasNoPlane) {
  PlaneMoments m;
  m.add(0, 0, 0);
  m.add(1, 0, 0);
  EXPECT_FALSE(m.fit().has_value());
}

TEST(PlaneFit, ExactPlaneRecoversNormalSlopeAndZeroVariance) {
  // z = 0.2 x - 0.1 y + 1: normal ~ (-0.2, 0.1, 1).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PlaneMoments m;
  for (int i = 0; i < 200; ++i) {
    const double x = u(rng);
    const double y = u(rng);
    m.add(x, y, 0.2 * x - 0.1 * y + 1.0);
  }
  const auto fit = m.fit();
  ASSERT_TRUE(fit);
  const Vec3 expected = Vec3(-0.2, 0.1, 1.0).normalized();
  EXPECT_NEAR((fit->normal - expected).norm(), 0.0, 1e-9);
  EXPECT_NEAR(fit->variance_m2, 0.0, 1e-12);
  EXPECT_NEAR(fit->slope_rad, std::acos(expected.z()), 1e-9);
  EXPECT_NEAR(fit->heightAt(0.5, 0.5), 0.2 * 0.5 - 0.1 * 0.5 + 1.0, 1e-9);
  EXPECT_EQ(fit->count, 200U);
}

TEST(PlaneFit, VarianceIsNoiseVarianceAboutTheRightPlane) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  PlaneMoments m;
  for (int i = 0; i < 20000; ++i) {
    m.add(u(rng), u(rng), noise(rng));
  }
  const auto fit = m.fit();
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->variance_m2, 1e-4, 3e-6);  // 3 % of sigma^2 (sampling error ~1 %)
  EXPECT_LT(fit->slope_rad, deg2rad(0.2));
}

TEST(PlaneFit, MergeWithOffsetEqualsAddingShiftedPoints) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PlaneMoments a;
  PlaneMoments b;
  PlaneMoments all;
  const Vec3 offset(2.0, -1.0, 0.3);
  for (int i = 0; i < 50; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng) * 0.1);
    a.add(p.x(), p.y(), p.z());
    all.add(p.x(), p.y(), p.z());
    const Vec3 q(u(rng), u(rng), u(rng) * 0.1);
    b.add(q.x(), q.y(), q.z());
    all.add(q.x() + offset.x(), q.y() + offset.y(), q.z() + offset.z());
  }
  a.merge(b, offset);
  EXPECT_DOUBLE_EQ(a.n, all.n);
  for (const auto& [x, y] : {std::pair{a.sx, all.sx},
                             {a.sy, all.sy},
                             {a.sz, all.sz},
                             {a.sxx, all.sxx},
                             {a.sxy, all.sxy},
                             {a.sxz, all.sxz},
                             {a.syy, all.syy},
                             {a.syz, all.syz},
                             {a.szz, all.szz}}) {
    EXPECT_NEAR(x, y, 1e-9);
  }
}

TEST(PlaneFit, CollinearPointsHaveNoMinorSpread) {
  PlaneMoments m;
  for (int i = 0; i < 10; ++i) {
    m.add(0.01 * i, 0.0, -0.5);
  }
  const auto fit = m.fit();
  ASSERT_TRUE(fit);
  EXPECT_LT(fit->minor_spread_m, 1e-9);
}

TEST(PlaneFit, SlopeOfNormalIsTheCorrectedThesisFormula) {
  EXPECT_NEAR(slopeOfNormal(Vec3::UnitZ()), 0.0, 1e-12);
  EXPECT_NEAR(slopeOfNormal(-Vec3::UnitZ()), 0.0, 1e-12);
  EXPECT_NEAR(slopeOfNormal(Vec3(1, 0, 1)), std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(slopeOfNormal(Vec3(0, 3, 0)), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(slopeOfNormal(Vec3(std::sin(0.3), 0, std::cos(0.3)) * 5.0), 0.3, 1e-12);
}

}  // namespace
}  // namespace burrow::terrain
