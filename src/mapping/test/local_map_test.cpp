#include "burrow/mapping/local_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "burrow/core/error.hpp"
#include "burrow/mapping/astar.hpp"

namespace burrow {
namespace {

// A wall of returns at x = wall_x (a voxel centre at 0.2 m), y and z in [-1, 1].
std::vector<Vec3f> wallScan(float wall_x) {
  std::vector<Vec3f> points;
  for (int iy = -5; iy <= 4; ++iy) {
    for (int iz = -5; iz <= 4; ++iz) {
      points.emplace_back(wall_x, 0.2F * static_cast<float>(iy) + 0.1F,
                          0.2F * static_cast<float>(iz) + 0.1F);
    }
  }
  return points;
}

// Returns of a 4.2 m x 3 m tunnel along x (floor 1.1 m below the sensor, surfaces in mid-voxel),
// `rings` rings 1 deg apart from -15 deg up, 720 azimuths. More rings than a VLP-16 so that the
// floor near the sensor is seen.
std::vector<Vec3f> tunnelScan(const Vec3& origin, int rings = 16, double lowest_deg = -15.0) {
  std::vector<Vec3f> points;
  for (int ring = 0; ring < rings; ++ring) {
    const double el = (lowest_deg + (rings == 16 ? 2.0 : 1.0) * ring) * M_PI / 180.0;
    for (int a = 0; a < 720; ++a) {
      const double az = 0.5 * a * M_PI / 180.0;
      const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double t = std::numeric_limits<double>::infinity();
      if (std::abs(dir.y()) > 1e-9) {
        t = std::min(t, 2.1 / std::abs(dir.y()));
      }
      if (dir.z() < -1e-9) {
        t = std::min(t, 1.1 / -dir.z());
      } else if (dir.z() > 1e-9) {
        t = std::min(t, 1.9 / dir.z());
      }
      if (std::isfinite(t) && t < 12.0) {
        points.push_back((origin + t * dir).cast<float>());
      }
    }
  }
  return points;
}

TEST(LocalMap, MarksHitsOccupiedAndRaysFree) {
  LocalMap map;
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.occupancy(Vec3(1, 0, 0)), Occupancy::Unknown);
  const InsertStats stats = map.insertScan(wallScan(5.1F), Vec3::Zero());
  EXPECT_EQ(stats.inserted, 100U);
  EXPECT_FALSE(map.empty());
  EXPECT_EQ(map.occupancy(Vec3(5.1, 0.1, 0.1)), Occupancy::Occupied);
  EXPECT_EQ(map.occupancy(Vec3(5.1, -0.9, 0.9)), Occupancy::Occupied);
  EXPECT_EQ(map.occupancy(Vec3(2.5, 0.1, 0.1)), Occupancy::Free);
  EXPECT_EQ(map.occupancy(Vec3(4.9, 0.1, 0.1)), Occupancy::Free);
  EXPECT_EQ(map.occupancy(Vec3(7.0, 0.1, 0.1)), Occupancy::Unknown) << "behind the wall";
  EXPECT_EQ(map.occupancy(Vec3(-2.0, 0.1, 0.1)), Occupancy::Unknown) << "behind the sensor";
  ASSERT_TRUE(map.center().has_value());
  EXPECT_TRUE(map.center()->isZero());
}

TEST(LocalMap, ResetClears) {
  LocalMap map;
  map.insertScan(wallScan(5.1F), Vec3::Zero());
  map.reset();
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.resetCount(), 1U);
  EXPECT_EQ(map.occupancy(Vec3(5.1, 0.1, 0.1)), Occupancy::Unknown);
  EXPECT_FALSE(map.center().has_value());
  map.insertScan(wallScan(3.1F), Vec3::Zero());
  EXPECT_EQ(map.occupancy(Vec3(3.1, 0.1, 0.1)), Occupancy::Occupied);
}

TEST(LocalMap, ReturnsBeyondTheRadiusOnlyClear) {
  LocalMapParams params;
  params.radius_m = 4.0;
  LocalMap map(params);
  map.insertScan(wallScan(5.1F), Vec3::Zero());
  EXPECT_EQ(map.occupancy(Vec3(5.1, 0.1, 0.1)), Occupancy::Unknown);
  EXPECT_EQ(map.occupancy(Vec3(3.5, 0.1, 0.1)), Occupancy::Free);
}

TEST(LocalMap, CropsWhenTheVehicleMoves) {
  LocalMapParams params;
  params.radius_m = 6.0;
  LocalMap map(params);
  map.insertScan(wallScan(5.1F), Vec3::Zero());
  const std::size_t before = map.numLeafNodes();
  ASSERT_GT(before, 0U);
  // Move 20 m away with an empty scan: the map is recentred and cropped.
  EXPECT_EQ(map.insertScan(std::vector<Vec3f>{}, Vec3(-20.0, 0.0, 0.0)).inserted, 0U);
  EXPECT_EQ(map.numLeafNodes(), 0U);
  EXPECT_EQ(map.occupancy(Vec3(5.1, 0.1, 0.1)), Occupancy::Unknown);
}

TEST(LocalMap, ExplicitCropKeepsTheBall) {
  LocalMap map;
  map.insertScan(wallScan(5.1F), Vec3::Zero());
  map.crop(Vec3(5.1, 0.0, 0.0), 0.5);
  EXPECT_EQ(map.occupancy(Vec3(5.1, 0.1, 0.1)), Occupancy::Occupied);
  EXPECT_EQ(map.occupancy(Vec3(1.0, 0.1, 0.1)), Occupancy::Unknown);
}

TEST(LocalMap, SkipsNonFiniteAndTooClosePoints) {
  LocalMap map;
  std::vector<Vec3f> points = wallScan(5.1F);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  points.emplace_back(nan, 0.0F, 0.0F);
  points.emplace_back(std::numeric_limits<float>::infinity(), 0.0F, 0.0F);
  points.emplace_back(0.1F, 0.0F, 0.0F);
  const InsertStats stats = map.insertScan(points, Vec3::Zero());
  EXPECT_EQ(stats.inserted, 100U);
  EXPECT_EQ(stats.non_finite, 2U);
  EXPECT_EQ(stats.too_close, 1U);
  EXPECT_EQ(map.occupancy(Vec3(5.1, 0.1, 0.1)), Occupancy::Occupied);
  EXPECT_NE(map.occupancy(Vec3(0.1, 0.0, 0.0)), Occupancy::Occupied);

  const InsertStats dropped = map.insertScan(points, Vec3(nan, 0.0, 0.0));
  EXPECT_EQ(dropped.inserted, 0U);
  EXPECT_EQ(dropped.non_finite, points.size());
}

TEST(LocalMap, EmptyScanIsFine) {
  LocalMap map;
  const InsertStats stats = map.insertScan(std::vector<Vec3f>{}, Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(stats.inserted, 0U);
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.occupancy(Vec3(1.0, 2.0, 3.0)), Occupancy::Unknown);
}

TEST(LocalMap, PointCloudMustBeInOdometry) {
  LocalMap map;
  PointCloud cloud;
  cloud.points.push_back(Point{5.1F, 0.1F, 0.1F});
  cloud.frame = Frame::Sensor;
  EXPECT_THROW(map.insertScan(cloud, Vec3::Zero()), std::invalid_argument);
  cloud.frame = Frame::Odometry;
  EXPECT_EQ(map.insertScan(cloud, Vec3::Zero()).inserted, 1U);
  EXPECT_EQ(map.occupancy(Vec3(5.1, 0.1, 0.1)), Occupancy::Occupied);
}

TEST(LocalMap, ResetsOnLocalisationLoss) {
  LocalMap map;
  map.insertScan(wallScan(5.1F), Vec3::Zero());
  EXPECT_FALSE(map.onLocalisation(false, 7));
  EXPECT_FALSE(map.onLocalisation(false, 7));
  EXPECT_FALSE(map.empty());
  EXPECT_TRUE(map.onLocalisation(false, 8)) << "the estimator reset";
  EXPECT_TRUE(map.empty());
  map.insertScan(wallScan(5.1F), Vec3::Zero());
  EXPECT_TRUE(map.onLocalisation(true, 8)) << "lost";
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.resetCount(), 2U);
}

TEST(LocalMap, ResetsOnOdometryDropoutOrJump) {
  LocalMap map;
  State s;
  s.velocity = Vec3(1.0, 0.0, 0.0);
  auto feed = [&](double stamp, const Vec3& p) {
    s.stamp = stamp;
    s.position = p;
    return map.onState(s);
  };
  map.insertScan(wallScan(5.1F), Vec3::Zero());
  EXPECT_FALSE(feed(0.0, Vec3::Zero()));
  EXPECT_FALSE(feed(0.1, Vec3(0.1, 0.0, 0.0)));
  EXPECT_FALSE(feed(0.2, Vec3(0.2, 0.01, 0.0)));
  EXPECT_FALSE(map.empty());
  EXPECT_TRUE(feed(0.3, Vec3(1.5, 0.0, 0.0))) << "jump";
  EXPECT_TRUE(map.empty());
  map.insertScan(wallScan(5.1F), Vec3::Zero());
  EXPECT_FALSE(feed(0.4, Vec3(1.6, 0.0, 0.0)));
  EXPECT_TRUE(feed(2.0, Vec3(3.2, 0.0, 0.0))) << "dropout";
  EXPECT_TRUE(feed(1.9, Vec3(3.1, 0.0, 0.0))) << "time went back";
  s.roll = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(feed(2.0, Vec3(3.2, 0.0, 0.0))) << "non-finite";
  s.roll = 0.0;
  EXPECT_FALSE(feed(2.1, Vec3(3.3, 0.0, 0.0))) << "starts afresh";
}

TEST(LocalMap, ExportedGridMatchesQueries) {
  LocalMapParams params;
  params.radius_m = 6.0;
  LocalMap map(params);
  map.insertScan(tunnelScan(Vec3(0.05, 0.0, 0.0)), Vec3(0.05, 0.0, 0.0));
  const VoxelGrid3 grid = map.exportGrid(Vec3(0.05, 0.0, 0.0), Index3(80, 30, 20));
  EXPECT_NEAR(grid.resolution(), 0.2, 1e-12);
  EXPECT_EQ(grid.cellOf(Vec3(0.05, 0.0, 0.0)), Index3(40, 15, 10));
  std::size_t occupied = 0;
  std::size_t free = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const Vec3 c = grid.center(grid.unlinear(i));
    ASSERT_EQ(grid.cells()[i], map.occupancy(c)) << c.transpose();
    occupied += grid.cells()[i] == Occupancy::Occupied ? 1 : 0;
    free += grid.cells()[i] == Occupancy::Free ? 1 : 0;
  }
  EXPECT_GT(occupied, 500U);
  EXPECT_GT(free, 5000U);
  // Beyond the radius everything is unknown.
  EXPECT_EQ(grid.atPoint(Vec3(7.0, 0.0, 0.0)), Occupancy::Unknown);
}

TEST(LocalMap, TunnelMapIsPlannable) {
  LocalMap map;
  for (int k = 0; k < 9; ++k) {
    const Vec3 origin(0.5 * k, 0.0, 0.0);
    map.insertScan(tunnelScan(origin, 76, -60.0), origin);
  }
  const VoxelGrid3 grid = map.exportGrid(Vec3(2.0, 0.0, 0.0), Index3(100, 30, 20));
  AStarParams params;
  params.unknown_policy = UnknownPolicy::Penalised;
  // The floor voxels are [-1.2, -1.0); the first layer above it is the rolling layer.
  const Vec3 start(1.1, 0.1, -0.9);
  const Vec3 goal(5.1, 0.1, -0.9);
  const PathResult r = planPath(grid, start, goal, params);
  ASSERT_EQ(r.status, PathStatus::Found) << toString(r.status);
  for (const auto& node : r.path) {
    EXPECT_EQ(node.mode, MobilityMode::Ground);
  }
  const auto wp = nextWaypoint(r);
  ASSERT_TRUE(wp.has_value());
  EXPECT_NEAR((wp->position - r.path.front().position).norm(), 1.0, 0.05);
}

TEST(LocalMapParams, ValidateRejectsBadValues) {
  EXPECT_NO_THROW(LocalMapParams{}.validate());
  LocalMapParams p;
  p.resolution_m = 0.0;
  EXPECT_THROW(LocalMap{p}, ConfigError);
  p = {};
  p.prob_hit = 0.4;
  EXPECT_THROW(p.validate(), ConfigError);
  p = {};
  p.min_range_m = 50.0;
  EXPECT_THROW(p.validate(), ConfigError);
  p = {};
  p.radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(p.validate(), ConfigError);
}

}  // namespace
}  // namespace burrow
