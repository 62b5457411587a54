#include "burrow/cloud/synthetic_scan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "burrow/core/angles.hpp"
#include "burrow/core/transform.hpp"

namespace burrow {
namespace {

Transform3 sensorAt(double x, double y, double z, double yaw = 0.0) {
  return makeTransform({0.0, 0.0, yaw}, Vec3(x, y, z));
}

double rangeOf(const Point& p) { return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z); }

// Elevation of ring r for the default VLP-16 model: -15 deg + 2 deg * r.
double elevationOf(std::uint16_t ring) { return deg2rad(-15.0 + 2.0 * ring); }

TEST(SyntheticScan, EmptyTunnelGivesEveryReturn) {
  const SyntheticScene scene;  // 4 m x 3 m tunnel
  const PointCloud cloud = syntheticScan(scene, sensorAt(0.0, 0.0, 1.5));
  EXPECT_EQ(cloud.size(), 28800U);
  EXPECT_EQ(cloud.frame, Frame::Sensor);
  for (const Point& p : cloud.points) {
    ASSERT_LT(p.ring, 16);
    EXPECT_EQ(p.return_type, ReturnType::Single);
    // In the sensor frame the tunnel spans y in [-2, 2], z in [-1.5, 1.5].
    EXPECT_LE(std::abs(p.y), 2.0F + 1e-3F);
    EXPECT_GE(p.z, -1.5F - 1e-3F);
    EXPECT_LE(p.z, 1.5F + 1e-3F);
  }
}

TEST(SyntheticScan, RangesMatchAnalyticGeometry) {
  const SyntheticScene scene;
  const PointCloud cloud = syntheticScan(scene, sensorAt(0.0, 0.0, 1.5));
  // Azimuth-major order: point index = azimuth step * 16 + ring; azimuth = -pi + step * 0.2 deg.
  const auto at = [&](std::uint32_t step, std::uint16_t ring) {
    return cloud.points.at(step * 16U + ring);
  };
  // Straight left (azimuth +90 deg, step 1350), ring 7 (-1 deg): the wall at y = 2.
  {
    const Point p = at(1350, 7);
    EXPECT_EQ(p.ring, 7);
    EXPECT_NEAR(rangeOf(p), 2.0 / std::cos(elevationOf(7)), 1e-4);
    EXPECT_NEAR(p.y, 2.0F, 1e-4F);
  }
  // Straight ahead (azimuth 0, step 900), lowest ring (-15 deg): the floor 1.5 m below.
  {
    const Point p = at(900, 0);
    EXPECT_NEAR(rangeOf(p), 1.5 / std::sin(deg2rad(15.0)), 1e-4);
    EXPECT_NEAR(p.z, -1.5F, 1e-4F);
  }
  // Straight ahead, highest ring (+15 deg): the ceiling 1.5 m above.
  {
    const Point p = at(900, 15);
    EXPECT_NEAR(rangeOf(p), 1.5 / std::sin(deg2rad(15.0)), 1e-4);
    EXPECT_NEAR(p.z, 1.5F, 1e-4F);
  }
  // Backwards-right at -135 deg (step 225), ring 8 (+1 deg): wall y = -2 at 2 / (cos 1 sin 45).
  {
    const Point p = at(225, 8);
    EXPECT_NEAR(rangeOf(p), 2.0 / (std::cos(deg2rad(1.0)) * std::sin(deg2rad(45.0))), 1e-4);
  }
}

TEST(SyntheticScan, RingsAreOrderedByElevation) {
  const PointCloud cloud = syntheticScan(SyntheticScene{}, sensorAt(0.0, 0.0, 1.5));
  for (const Point& p : cloud.points) {
    const double horizontal = std::hypot(p.x, p.y);
    EXPECT_NEAR(std::atan2(p.z, horizontal), elevationOf(p.ring), 1e-5);
  }
}

TEST(SyntheticScan, BoxOccludesTheWall) {
  SyntheticScene scene;
  scene.boxes.emplace_back(Vec3(2.0, -0.5, 0.0), Vec3(3.0, 0.5, 3.0));  // pillar ahead
  const PointCloud cloud = syntheticScan(scene, sensorAt(0.0, 0.0, 1.5));
  const Point p = cloud.points.at(900 * 16 + 8);  // ahead, +1 deg
  EXPECT_NEAR(p.x, 2.0F, 1e-4F);
}

TEST(SyntheticScan, SensorPoseIsApplied) {
  // Yawed by +90 deg: sensor +x points along world +y, so straight ahead is the wall at 2 m.
  const PointCloud cloud =
      syntheticScan(SyntheticScene{}, sensorAt(5.0, 0.0, 1.5, std::numbers::pi / 2.0));
  const Point p = cloud.points.at(900 * 16 + 7);
  EXPECT_NEAR(rangeOf(p), 2.0 / std::cos(elevationOf(7)), 1e-4);
}

TEST(SyntheticScan, DustGivesNearStrongReturnsAndDualReturnKeepsTheWall) {
  SyntheticScene scene;
  scene.dust.push_back({Vec3(1.2, 1.2, 1.5), 0.6, 0.6});
  scene.dual_return = true;
  const PointCloud cloud = syntheticScan(scene, sensorAt(0.0, 0.0, 1.5), {}, 42);
  std::size_t strongest = 0;
  std::size_t last = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Point& p = cloud.points[i];
    if (p.return_type == ReturnType::Strongest) {
      ++strongest;
      EXPECT_GT(p.intensity, 200.0F);
      ASSERT_LT(i + 1, cloud.size());
      const Point& wall = cloud.points[i + 1];  // the Last return of the same firing follows
      EXPECT_EQ(wall.return_type, ReturnType::Last);
      EXPECT_EQ(wall.ring, p.ring);
      EXPECT_GT(rangeOf(wall), rangeOf(p));
    } else if (p.return_type == ReturnType::Last) {
      ++last;
    }
  }
  EXPECT_GT(strongest, 50U);
  EXPECT_EQ(strongest, last);
  EXPECT_EQ(cloud.size(), 28800U + last);

  scene.dual_return = false;
  const PointCloud single = syntheticScan(scene, sensorAt(0.0, 0.0, 1.5), {}, 42);
  EXPECT_EQ(single.size(), 28800U);  // dust replaces the wall return
}

TEST(SyntheticScan, DeterministicForASeed) {
  SyntheticScene scene;
  scene.dust.push_back({Vec3(2.0, 0.0, 1.5), 0.8, 0.5});
  LidarModel lidar;
  lidar.range_noise_std_m = 0.02;
  const auto a = syntheticScan(scene, sensorAt(0.0, 0.0, 1.5), lidar, 7);
  const auto b = syntheticScan(scene, sensorAt(0.0, 0.0, 1.5), lidar, 7);
  const auto c = syntheticScan(scene, sensorAt(0.0, 0.0, 1.5), lidar, 8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.points[i].x, b.points[i].x);
    ASSERT_EQ(a.points[i].y, b.points[i].y);
    ASSERT_EQ(a.points[i].z, b.points[i].z);
  }
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) {
    differs = a.points[i].x != c.points[i].x;
  }
  EXPECT_TRUE(differs);
}

TEST(SyntheticScan, RangeLimitsDropReturns) {
  LidarModel lidar;
  lidar.max_range_m = 3.0;
  const auto cloud = syntheticScan(SyntheticScene{}, sensorAt(0.0, 0.0, 1.5), lidar);
  EXPECT_LT(cloud.size(), 28800U);
  for (const Point& p : cloud.points) {
    EXPECT_LE(rangeOf(p), 3.0 + 1e-4);
  }
}

}  // namespace
}  // namespace burrow
