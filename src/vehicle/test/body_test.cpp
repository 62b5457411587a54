#include "burrow/vehicle/body.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "burrow/core/error.hpp"

namespace burrow::sim {
namespace {

bool inside(const BodyBox& box, const Vec3& p) {
  return (p.array() >= box.first.array()).all() && (p.array() <= box.second.array()).all();
}

TEST(VehicleBody, CropBoxesContainTheWholeWheelButNotTheBody) {
  const VehicleBody body;
  const auto boxes = body.wheelCropBoxes();
  ASSERT_EQ(boxes.size(), 2U);
  for (std::size_t w = 0; w < 2; ++w) {
    const double y_mid = (w == 0 ? 1.0 : -1.0) * body.wheel_offset_y_m;
    for (int i = 0; i < 72; ++i) {
      const double angle = 2.0 * std::numbers::pi * i / 72.0;
      for (const double r : {0.0, 0.5 * body.wheel_radius_m, body.wheel_radius_m}) {
        for (const double dy : {-0.5, 0.0, 0.5}) {
          const Vec3 p{r * std::cos(angle), y_mid + dy * body.wheel_width_m, r * std::sin(angle)};
          EXPECT_TRUE(inside(boxes[w], p)) << "wheel " << w << " point " << p.transpose();
          EXPECT_FALSE(inside(boxes[1 - w], p));
        }
      }
    }
    EXPECT_FALSE(inside(boxes[w], Vec3::Zero()));  // the body origin is not cropped
    EXPECT_FALSE(inside(boxes[w], Vec3{0.0, y_mid, body.wheel_radius_m + 0.01}));
  }
}

TEST(VehicleBody, MarginGrowsTheBoxesOnEverySide) {
  const VehicleBody body;
  const auto tight = body.wheelCropBoxes();
  const auto loose = body.wheelCropBoxes(0.05);
  for (std::size_t w = 0; w < 2; ++w) {
    EXPECT_TRUE(((tight[w].first - loose[w].first).array() - 0.05).abs().maxCoeff() < 1e-12);
    EXPECT_TRUE(((loose[w].second - tight[w].second).array() - 0.05).abs().maxCoeff() < 1e-12);
  }
  const auto negative = body.wheelCropBoxes(-1.0);
  EXPECT_TRUE(negative[0].first.isApprox(tight[0].first));
}

TEST(VehicleBody, SonarsAtTheBottomOfEachWheel) {
  VehicleBody body;
  body.wheel_offset_y_m = 0.28;
  body.wheel_radius_m = 0.18;
  const auto sonars = body.sonarPositions();
  ASSERT_EQ(sonars.size(), 2U);
  EXPECT_TRUE(sonars[0].isApprox(Vec3{0.0, 0.28, -0.18}));
  EXPECT_TRUE(sonars[1].isApprox(Vec3{0.0, -0.28, -0.18}));
  const auto boxes = body.wheelCropBoxes();
  EXPECT_TRUE(inside(boxes[0], sonars[0]));
  EXPECT_TRUE(inside(boxes[1], sonars[1]));
}

TEST(VehicleBody, BottomClearanceIsEquation9Point1) {
  const VehicleBody body;
  const std::array<double, 2> ranges{0.31, 0.27};
  EXPECT_DOUBLE_EQ(*body.bottomClearanceFromSonar(ranges), 0.27 + body.wheel_radius_m);
  const std::array<double, 2> one_lost{std::numeric_limits<double>::quiet_NaN(), 0.4};
  EXPECT_DOUBLE_EQ(*body.bottomClearanceFromSonar(one_lost), 0.4 + body.wheel_radius_m);
  const std::array<double, 2> none{-1.0, std::numeric_limits<double>::infinity()};
  EXPECT_FALSE(body.bottomClearanceFromSonar(none).has_value());
  EXPECT_FALSE(body.bottomClearanceFromSonar({}).has_value());
}

TEST(VehicleBody, InvalidDimensionsThrow) {
  const auto message = [](const VehicleBody& b) -> std::string {
    try {
      b.validate();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return {};
  };
  EXPECT_TRUE(message(VehicleBody{}).empty());
  VehicleBody b;
  b.radius_m = 0.0;
  EXPECT_NE(message(b).find("VehicleBody.radius_m"), std::string::npos);
  b = VehicleBody{};
  b.wheel_offset_y_m = 0.02;  // less than half the wheel width
  EXPECT_NE(message(b).find("wheel_offset_y_m"), std::string::npos);
  b = VehicleBody{};
  b.wheel_width_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(b).find("wheel_width_m"), std::string::npos);
}

}  // namespace
}  // namespace burrow::sim
