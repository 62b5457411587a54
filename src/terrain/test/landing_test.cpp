#include "burrow/terrain/landing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "burrow/core/error.hpp"

namespace burrow::terrain {
namespace {

// An 8 x 8 grid of returns like the downward height sensor's, `height` below the body origin on
// ground with the given slope (rising along x) and vertical noise.
std::vector<Vec3f> sensorCloud(double height, double slope_deg, double sigma, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
  std::vector<Vec3f> cloud;
  const double half_fov = 0.25;  // footprint ~ +-0.26 m at 1 m
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      const double x = height * std::tan(-half_fov + i * 2.0 * half_fov / 7.0);
      const double y = height * std::tan(-half_fov + j * 2.0 * half_fov / 7.0);
      const double z = -height + std::tan(deg2rad(slope_deg)) * x + (sigma > 0 ? noise(rng) : 0.0);
      cloud.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
  }
  return cloud;
}

TEST(Landing, FlatGroundIsAccepted) {
  const auto v = checkLandingSite(sensorCloud(1.0, 0.0, 0.002, 1), LandingParams{});
  EXPECT_TRUE(v.ok) << v.reason;
  EXPECT_EQ(v.refusal, LandingRefusal::None);
  EXPECT_TRUE(v.reason.empty());
  EXPECT_EQ(v.points_used, 64U);
  EXPECT_NEAR(v.ground_distance_m, 1.0, 0.01);
  EXPECT_LT(rad2deg(v.slope_rad), 1.0);
  EXPECT_NEAR(v.roughness_m, 0.002, 0.001);
}

TEST(Landing, SteepGroundIsRefusedWithTheSlope) {
  const auto v = checkLandingSite(sensorCloud(1.0, 15.0, 0.0, 2), LandingParams{});
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.refusal, LandingRefusal::TooSteep);
  EXPECT_NEAR(rad2deg(v.slope_rad), 15.0, 0.01);
  EXPECT_NE(v.reason.find("slope 15.0 deg > 10.0 deg"), std::string::npos) << v.reason;
}

TEST(Landing, RoughGroundIsRefused) {
  const auto v = checkLandingSite(sensorCloud(1.0, 0.0, 0.04, 3), LandingParams{});
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.refusal, LandingRefusal::TooRough);
  EXPECT_NE(v.reason.find("roughness"), std::string::npos) << v.reason;
}

TEST(Landing, ARockUnderTheVehicleIsRefused) {
  auto cloud = sensorCloud(1.0, 0.0, 0.0, 4);
  cloud[27].z() += 0.15F;  // one return on a rock
  const auto v = checkLandingSite(cloud, LandingParams{});
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.refusal, LandingRefusal::Obstacle);
  EXPECT_GT(v.max_deviation_m, 0.1);
}

TEST(Landing, TooFewPointsAreRefused) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto cloud = sensorCloud(1.0, 0.0, 0.0, 5);
  for (std::size_t i = 0; i < 54; ++i) {
    cloud[i] = Vec3f(nan, nan, nan);  // no return (out of range)
  }
  const auto v = checkLandingSite(cloud, LandingParams{});
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.refusal, LandingRefusal::TooFewPoints);
  EXPECT_EQ(v.points_used, 10U);
  EXPECT_NE(v.reason.find("too few points: 10"), std::string::npos) << v.reason;
  EXPECT_TRUE(std::isnan(v.slope_rad));
  EXPECT_FALSE(checkLandingSite({}, LandingParams{}).ok);
}

TEST(Landing, CollinearReturnsAreRefused) {
  std::vector<Vec3f> line;
  for (int i = 0; i < 20; ++i) {
    line.emplace_back(0.02F * i, 0.0F, -1.0F);
  }
  const auto v = checkLandingSite(line, LandingParams{});
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.refusal, LandingRefusal::Degenerate);
}

TEST(Landing, SlopeIsMeasuredAgainstGravityNotTheBody) {
  // Level ground seen from a body pitched by 12 deg: in the body frame it looks sloped.
  const Mat3 R_gravity_body = Eigen::AngleAxisd(deg2rad(12.0), Vec3::UnitY()).toRotationMatrix();
  std::vector<Vec3f> body;
  for (const Vec3f& p : sensorCloud(1.0, 0.0, 0.0, 6)) {
    body.push_back((R_gravity_body.transpose() * p.cast<double>()).cast<float>());
  }
  EXPECT_FALSE(checkLandingSite(body, LandingParams{}).ok);
  const auto v = checkLandingSite(body, LandingParams{}, R_gravity_body);
  EXPECT_TRUE(v.ok) << v.reason;
  EXPECT_LT(rad2deg(v.slope_rad), 0.01);
}

TEST(Landing, AllFailedChecksAreListed) {
  auto cloud = sensorCloud(1.0, 20.0, 0.04, 7);
  const auto v = checkLandingSite(cloud, LandingParams{});
  EXPECT_EQ(v.refusal, LandingRefusal::TooSteep);
  EXPECT_NE(v.reason.find("slope"), std::string::npos);
  EXPECT_NE(v.reason.find("; roughness"), std::string::npos) << v.reason;
}

TEST(Landing, BadParamsThrow) {
  LandingParams p;
  p.max_roughness_m = -1.0;
  EXPECT_THROW((void)checkLandingSite(sensorCloud(1.0, 0.0, 0.0, 8), p), ConfigError);
  EXPECT_EQ(toString(LandingRefusal::TooSteep), "too_steep");
}

}  // namespace
}  // namespace burrow::terrain
