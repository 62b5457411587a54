#include "burrow/sim/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"
#include "burrow/core/transform.hpp"

namespace burrow::sim {
namespace {

LidarParams noiseless() {
  LidarParams p;
  p.range_noise_std_m = 0.0;
  return p;
}

// First exit distance of a ray from the origin out of the box [lo, hi] (origin inside).
double boxExit(const Vec3& lo, const Vec3& hi, const Vec3& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 0.0) {
      t = std::min(t, hi[k] / d[k]);
    } else if (d[k] < 0.0) {
      t = std::min(t, lo[k] / d[k]);
    }
  }
  return t;
}

TEST(LidarTest, RingElevationsAreExact) {
  const Lidar lidar;
  ASSERT_EQ(lidar.ringElevations().size(), 16U);
  EXPECT_DOUBLE_EQ(lidar.ringElevations().front(), deg2rad(-15.0));
  EXPECT_DOUBLE_EQ(lidar.ringElevations().back(), deg2rad(15.0));
  EXPECT_NEAR(lidar.ringElevations()[1] - lidar.ringElevations()[0], deg2rad(2.0), 1e-12);
  ASSERT_EQ(lidar.directions().size(), 28800U);
  for (std::size_t i = 0; i < lidar.directions().size(); ++i) {
    const Vec3f& d = lidar.directions()[i];
    EXPECT_NEAR(d.norm(), 1.0F, 1e-6F);
    EXPECT_NEAR(std::asin(d.z()), lidar.ringElevations()[lidar.rings()[i]], 1e-6);
  }
  // 0.2 degree azimuth steps: rays of one ring two columns apart.
  const Vec3f a = lidar.directions()[0];
  const Vec3f b = lidar.directions()[16];
  EXPECT_NEAR(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x()), deg2rad(0.2), 1e-6);
}

TEST(LidarTest, FullScanInClosedTunnelMatchesGeometry) {
  const Vec3 lo(-20.0, -2.0, -1.5);
  const Vec3 hi(20.0, 2.0, 1.5);
  TriangleMesh mesh;
  addBox(mesh, lo, hi);
  const World world(mesh);
  const Lidar lidar(noiseless());
  std::mt19937_64 rng(1);
  const PointCloud cloud = lidar.scan(world, Transform3::Identity(), 4.5, {}, rng);
  EXPECT_EQ(cloud.size(), 28800U);
  EXPECT_DOUBLE_EQ(cloud.stamp, 4.5);
  EXPECT_EQ(cloud.frame, Frame::Sensor);
  for (const Point& p : cloud.points) {
    const Vec3 v(p.x, p.y, p.z);
    const double analytic = boxExit(lo, hi, v.normalized());
    EXPECT_NEAR(v.norm(), analytic, 2e-4 * analytic) << v.transpose();
    EXPECT_EQ(p.return_type, ReturnType::Single);
    EXPECT_GE(p.intensity, 20.0F);
    EXPECT_LE(p.intensity, 100.0F);
    EXPECT_NEAR(std::asin(v.normalized().z()), lidar.ringElevations()[p.ring], 1e-5);
  }
}

TEST(LidarTest, PointsInSensorFrame) {
  TriangleMesh mesh;
  addBox(mesh, {-30.0, -30.0, -3.0}, {30.0, 30.0, 3.0});
  const World world(mesh);
  const Lidar lidar(noiseless());
  std::mt19937_64 rng(1);
  // Sensor 10 m along +x, yawed 90 deg: the +x wall (at 20 m) is on the sensor's right (-y).
  const Transform3 T = makeYawTransform(0.5 * std::numbers::pi, Vec3(10.0, 0.0, 0.0));
  const PointCloud cloud = lidar.scan(world, T, 0.0, {}, rng);
  ASSERT_EQ(cloud.size(), 28800U);
  for (const Point& p : cloud.points) {
    const Vec3 p_world = T * Vec3(p.x, p.y, p.z);
    const double on_wall = std::min(
        {30.0 - std::abs(p_world.x()), 30.0 - std::abs(p_world.y()), 3.0 - std::abs(p_world.z())});
    EXPECT_NEAR(on_wall, 0.0, 2e-3) << p_world.transpose();
  }
}

TEST(LidarTest, ReturnsInsideMinRangeAreDropped) {
  // A wall 0.4 m in front (+x) of the sensor, the rest far away.
  TriangleMesh mesh;
  addBox(mesh, {-10.0, -10.0, -3.0}, {0.4, 10.0, 3.0});
  const World world(mesh);
  const Lidar lidar(noiseless());
  std::mt19937_64 rng(1);
  const PointCloud cloud = lidar.scan(world, Transform3::Identity(), 0.0, {}, rng);
  EXPECT_LT(cloud.size(), 28800U);
  EXPECT_GT(cloud.size(), 28800U / 3);
  for (const Point& p : cloud.points) {
    EXPECT_GE(Vec3f(p.x, p.y, p.z).norm(), 0.5F);
    EXPECT_LE(p.x, 0.4001F);
  }
}

TEST(LidarTest, MissesProduceNoPoints) {
  TriangleMesh mesh;
  addQuad(mesh, {-50, -50, -1}, {50, -50, -1}, {50, 50, -1}, {-50, 50, -1});  // floor only
  const World world(mesh);
  LidarParams p = noiseless();
  p.max_range_m = 10.0;
  const Lidar lidar(p);
  std::mt19937_64 rng(1);
  const PointCloud cloud = lidar.scan(world, Transform3::Identity(), 0.0, {}, rng);
  // Only downward rings reach the floor within 10 m: elevation <= -asin(0.1) ~ -5.7 deg, so
  // rings 0..4 (-15..-7 deg) hit and ring 5 (-5 deg) at 11.5 m does not.
  EXPECT_EQ(cloud.size(), 5U * 1800U);
  for (const Point& pt : cloud.points) {
    EXPECT_LE(pt.ring, 4);
    EXPECT_NEAR(pt.z, -1.0F, 1e-4F);
  }
}

TEST(LidarTest, DualReturnInDust) {
  TriangleMesh mesh;
  addBox(mesh, {-20.0, -20.0, -3.0}, {20.0, 20.0, 3.0});
  const World world(mesh);
  LidarParams p = noiseless();
  p.dual_return = true;
  const Lidar lidar(p);
  // A very dense cloud ahead: almost every ray through it is scattered.
  const std::vector<DustVolume> dust{{Vec3(5.0, 0.0, 0.0), 1.5, 50.0}};
  std::mt19937_64 rng(3);
  const PointCloud cloud = lidar.scan(world, Transform3::Identity(), 0.0, dust, rng);
  int strongest = 0;
  int last = 0;
  int both = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Point& pt = cloud.points[i];
    const Vec3 v(pt.x, pt.y, pt.z);
    if (pt.return_type == ReturnType::Strongest) {
      ++strongest;
      EXPECT_GE(pt.intensity, 200.0F);
      EXPECT_LE((v - Vec3(5.0, 0.0, 0.0)).norm(), 1.5 + 1e-4);
      // The wall behind follows along the same ray.
      ASSERT_LT(i + 1, cloud.size());
      const Point& wall = cloud.points[i + 1];
      EXPECT_EQ(wall.return_type, ReturnType::Last);
      EXPECT_EQ(wall.ring, pt.ring);
      const Vec3 w(wall.x, wall.y, wall.z);
      EXPECT_GT(w.norm(), v.norm());
      EXPECT_NEAR(w.normalized().dot(v.normalized()), 1.0, 1e-5);
      EXPECT_LE(wall.intensity, 100.0F);
    } else if (pt.return_type == ReturnType::Last) {
      ++last;
    } else {
      EXPECT_EQ(pt.return_type, ReturnType::Both);
      ++both;
    }
  }
  // The sphere subtends ~2 * asin(1.5 / 5) = 35 deg: ~9.7 % of the azimuths, and the rings within
  // +-15 deg of it.
  EXPECT_GT(strongest, 1000);
  EXPECT_EQ(strongest, last);
  EXPECT_EQ(static_cast<std::size_t>(both + strongest + last), cloud.size());
  EXPECT_EQ(static_cast<std::size_t>(both + strongest), 28800U);
}

TEST(LidarTest, SingleReturnSeesDustAsStrongReturn) {
  TriangleMesh mesh;
  addBox(mesh, {-20.0, -20.0, -3.0}, {20.0, 20.0, 3.0});
  const World world(mesh);
  const Lidar lidar(noiseless());
  const std::vector<DustVolume> dust{{Vec3(0.0, 0.0, 0.0), 3.0, 100.0}};  // around the sensor
  std::mt19937_64 rng(5);
  const PointCloud cloud = lidar.scan(world, Transform3::Identity(), 0.0, dust, rng);
  ASSERT_EQ(cloud.size(), 28800U);
  int dusty = 0;
  for (const Point& pt : cloud.points) {
    EXPECT_EQ(pt.return_type, ReturnType::Single);
    const float r = Vec3f(pt.x, pt.y, pt.z).norm();
    if (pt.intensity >= 200.0F) {
      ++dusty;
      EXPECT_GE(r, 0.5F);
      EXPECT_LE(r, 3.0F + 1e-4F);
    }
  }
  // Density 100 / m over >= 2.5 m of chord: every ray is scattered.
  EXPECT_EQ(dusty, 28800);
}

TEST(LidarTest, DustProbabilityMatchesBeerLambert) {
  TriangleMesh mesh;
  addBox(mesh, {-20.0, -20.0, -3.0}, {20.0, 20.0, 3.0});
  const World world(mesh);
  const Lidar lidar(noiseless());
  // Sensor at the centre of a sphere of radius 2: chord from 0.5 (min range) to 2 = 1.5 m.
  const double density = 0.4;
  const std::vector<DustVolume> dust{{Vec3::Zero(), 2.0, density}};
  std::mt19937_64 rng(9);
  int dusty = 0;
  const int scans = 5;
  for (int s = 0; s < scans; ++s) {
    for (const Point& pt : lidar.scan(world, Transform3::Identity(), 0.0, dust, rng).points) {
      dusty += pt.intensity >= 200.0F ? 1 : 0;
    }
  }
  const double expected = 1.0 - std::exp(-density * 1.5);
  const double n = 28800.0 * scans;
  const double sigma = std::sqrt(n * expected * (1.0 - expected));
  EXPECT_NEAR(dusty, n * expected, 5.0 * sigma);
}

TEST(LidarTest, DeterministicForASeed) {
  TriangleMesh mesh;
  addBox(mesh, {-10.0, -3.0, -2.0}, {10.0, 3.0, 2.0});
  const World world(mesh);
  const Lidar lidar;  // with noise
  const std::vector<DustVolume> dust{{Vec3(3.0, 0.0, 0.0), 1.0, 1.0}};
  std::mt19937_64 a(42);
  std::mt19937_64 b(42);
  std::mt19937_64 c(43);
  const PointCloud ca = lidar.scan(world, Transform3::Identity(), 0.0, dust, a);
  const PointCloud cb = lidar.scan(world, Transform3::Identity(), 0.0, dust, b);
  const PointCloud cc = lidar.scan(world, Transform3::Identity(), 0.0, dust, c);
  ASSERT_EQ(ca.size(), cb.size());
  bool differs = ca.size() != cc.size();
  for (std::size_t i = 0; i < ca.size(); ++i) {
    EXPECT_EQ(ca.points[i].x, cb.points[i].x);
    EXPECT_EQ(ca.points[i].y, cb.points[i].y);
    EXPECT_EQ(ca.points[i].z, cb.points[i].z);
    EXPECT_EQ(ca.points[i].intensity, cb.points[i].intensity);
    if (!differs && i < cc.size()) {
      differs = ca.points[i].x != cc.points[i].x;
    }
  }
  EXPECT_TRUE(differs);
}

// The reusing overload gives the returning one's output whatever the cloud held before: a
// dusty dual-return scan (more points than rays), then clear scans from other poses.
TEST(LidarTest, ScanIntoAReusedCloudEqualsAFreshScan) {
  TriangleMesh mesh;
  addBox(mesh, {-10.0, -3.0, -2.0}, {10.0, 3.0, 2.0});
  const World world(mesh);
  LidarParams p;
  p.dual_return = true;
  const Lidar lidar(p);
  const std::vector<DustVolume> dust{{Vec3(3.0, 0.0, 0.0), 1.0, 1.0}};
  std::mt19937_64 a(42);
  std::mt19937_64 b(42);
  PointCloud reused;
  reused.points.assign(5, Point{1.0F, 2.0F, 3.0F, 4.0F, 5, ReturnType::Last, 0});
  for (int k = 0; k < 3; ++k) {
    const Transform3 T = makeTransform({0.0, 0.0, 0.3 * k}, Vec3(-2.0 * k, 0.5, 0.1 * k));
    const std::span<const DustVolume> d =
        k == 0 ? std::span<const DustVolume>(dust) : std::span<const DustVolume>();
    const PointCloud fresh = lidar.scan(world, T, 0.1 * k, d, a);
    lidar.scan(world, T, 0.1 * k, d, b, reused);
    EXPECT_EQ(reused.stamp, fresh.stamp);
    EXPECT_EQ(reused.frame, fresh.frame);
    ASSERT_EQ(reused.size(), fresh.size()) << k;
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      EXPECT_EQ(reused.points[i].x, fresh.points[i].x);
      EXPECT_EQ(reused.points[i].y, fresh.points[i].y);
      EXPECT_EQ(reused.points[i].z, fresh.points[i].z);
      EXPECT_EQ(reused.points[i].intensity, fresh.points[i].intensity);
      EXPECT_EQ(reused.points[i].ring, fresh.points[i].ring);
      EXPECT_EQ(reused.points[i].return_type, fresh.points[i].return_type);
    }
  }
}

TEST(LidarTest, NoiseHasTheRequestedSpread) {
  TriangleMesh mesh;
  addBox(mesh, {-10.0, -10.0, -10.0}, {10.0, 10.0, 10.0});
  const World world(mesh);
  LidarParams p;
  p.range_noise_std_m = 0.05;
  const Lidar lidar(p);
  const Lidar exact(noiseless());
  std::mt19937_64 rng(2);
  const PointCloud noisy = lidar.scan(world, Transform3::Identity(), 0.0, {}, rng);
  const PointCloud clean = exact.scan(world, Transform3::Identity(), 0.0, {}, rng);
  ASSERT_EQ(noisy.size(), clean.size());
  double sum = 0.0;
  double sum2 = 0.0;
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    const double e = Vec3f(noisy.points[i].x, noisy.points[i].y, noisy.points[i].z).norm() -
                     Vec3f(clean.points[i].x, clean.points[i].y, clean.points[i].z).norm();
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(noisy.size());
  EXPECT_NEAR(sum / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.002);
}

TEST(LidarTest, DepthCameraFieldOfView) {
  const LidarParams p = depthCameraParams();
  EXPECT_NO_THROW(p.validate());
  const Lidar camera(p);
  double min_az = 10.0;
  double max_az = -10.0;
  for (const Vec3f& d : camera.directions()) {
    const double az = std::atan2(d.y(), d.x());
    min_az = std::min(min_az, az);
    max_az = std::max(max_az, az);
  }
  EXPECT_NEAR(min_az, deg2rad(-43.0), 1e-5);
  EXPECT_NEAR(max_az, deg2rad(43.0), 1e-5);
  EXPECT_GT(p.rings, 16);
}

TEST(LidarTest, InvalidParamsThrow) {
  LidarParams p;
  p.rings = 0;
  EXPECT_THROW(p.validate(), ConfigError);
  EXPECT_THROW(Lidar{p}, ConfigError);
  p = LidarParams{};
  p.max_range_m = 0.2;
  EXPECT_THROW(p.validate(), ConfigError);
  p = LidarParams{};
  p.horizontal_fov_rad = 7.0;
  EXPECT_THROW(p.validate(), ConfigError);
}

// Floor at z = 0 for x < 0, a 0.3 m step for x >= 0, ceiling at 3 m.
World stepWorld() {
  TriangleMesh m;
  addQuad(m, {-10, -10, 0}, {0, -10, 0}, {0, 10, 0}, {-10, 10, 0});
  addBox(m, {0, -10, -1}, {10, 10, 0.3});
  addQuad(m, {-10, -10, 3}, {-10, 10, 3}, {10, 10, 3}, {10, -10, 3});
  return World(m);
}

TEST(ClearanceTest, SonarBottomClearanceOnAStep) {
  const World world = stepWorld();
  // One wheel above the low floor, one above the step; sonars 0.5 m above z = 0.
  const auto c = sonarBottomClearance(world, {-0.2, 0.0, 0.5}, {0.2, 0.0, 0.5}, 0.1, 5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(*c, std::min(0.5, 0.2) + 0.1, 1e-5);
  // Both above the low floor.
  EXPECT_NEAR(*sonarBottomClearance(world, {-2.0, 0.0, 0.5}, {-1.0, 0.0, 0.5}, 0.1, 5.0), 0.6,
              1e-5);
  // One sonar out of range: the other is used. Both out of range: nothing.
  EXPECT_NEAR(*sonarBottomClearance(world, {-2.0, 0.0, 0.5}, {20.0, 0.0, 0.5}, 0.1, 5.0), 0.6,
              1e-5);
  EXPECT_FALSE(sonarBottomClearance(world, {-2.0, 0.0, 0.5}, {-1.0, 0.0, 0.5}, 0.1, 0.4));
}

TEST(ClearanceTest, HeightCloudAndMedianClearance) {
  const World world = stepWorld();
  HeightSensorParams p;
  p.range_noise_std_m = 0.0;
  std::mt19937_64 rng(1);
  const Transform3 T = makeYawTransform(0.3, Vec3(-3.0, 0.0, 1.0));
  const PointCloud down = heightCloud(world, T, false, p, rng);
  EXPECT_EQ(down.size(), 64U);
  EXPECT_EQ(down.frame, Frame::Body);
  for (const Point& pt : down.points) {
    EXPECT_LT(pt.z, 0.0F);
  }
  EXPECT_NEAR(*clearance(down), 1.0, 1e-5);
  EXPECT_NEAR(*clearance(world, T, true, p, rng), 2.0, 1e-5);
  EXPECT_NEAR(*topClearance(world, Vec3(-3.0, 0.0, 1.0), 10.0), 2.0, 1e-5);
  EXPECT_FALSE(topClearance(world, Vec3(-3.0, 0.0, 1.0), 1.0).has_value());
  // Half the cone over the step (x >= 0): the median is between the two heights.
  const auto mixed = clearance(world, makeYawTransform(0.0, Vec3(0.0, 0.0, 1.0)), false, p, rng);
  ASSERT_TRUE(mixed.has_value());
  EXPECT_GE(*mixed, 0.7 - 1e-5);
  EXPECT_LE(*mixed, 1.0 + 1e-5);
  EXPECT_FALSE(clearance(PointCloud{}).has_value());
}

}  // namespace
}  // namespace burrow::sim
