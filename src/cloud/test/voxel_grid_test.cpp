#include "burrow/cloud/voxel_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "burrow/core/error.hpp"

namespace burrow {
namespace {

// Dense clusters (so min_points matters), sparse noise, negative coordinates, far points and a
// few non-finite ones.
std::vector<Vec3f> randomCloud(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> wide(-20.0F, 20.0F);
  std::normal_distribution<float> tight(0.0F, 0.2F);
  std::uniform_int_distribution<int> kind(0, 99);
  std::vector<Vec3f> centres;
  for (int i = 0; i < 8; ++i) {
    centres.emplace_back(wide(rng), wide(rng), wide(rng) * 0.2F);
  }
  std::vector<Vec3f> cloud;
  cloud.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int k = kind(rng);
    if (k < 70) {
      const Vec3f& c = centres[i % centres.size()];
      cloud.emplace_back(c.x() + tight(rng), c.y() + tight(rng), c.z() + tight(rng));
    } else if (k < 95) {
      cloud.emplace_back(wide(rng), wide(rng), wide(rng));
    } else if (k < 98) {
      cloud.emplace_back(wide(rng) * 1e4F, -wide(rng) * 1e4F, wide(rng) * 1e3F);  // far
    } else if (k < 99) {
      cloud.emplace_back(3e6F, -1.0F, 0.5F);  // beyond 2^20 voxels for every tested leaf
    } else {
      cloud.emplace_back(std::numeric_limits<float>::quiet_NaN(), 1.0F, 1.0F);
    }
  }
  return cloud;
}

void expectSameClouds(const std::vector<Vec3f>& a, const std::vector<Vec3f>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const float tol = 1e-6F * (1.0F + a[i].cwiseAbs().maxCoeff());
    EXPECT_NEAR(a[i].x(), b[i].x(), tol) << "voxel " << i;
    EXPECT_NEAR(a[i].y(), b[i].y(), tol) << "voxel " << i;
    EXPECT_NEAR(a[i].z(), b[i].z(), tol) << "voxel " << i;
  }
}

using OracleCase = std::tuple<std::size_t, double, std::uint32_t>;  // size, leaf, min_points

class VoxelGridOracle : public ::testing::TestWithParam<OracleCase> {};

TEST_P(VoxelGridOracle, MatchesBruteForce) {
  const auto [n, leaf, min_points] = GetParam();
  for (const bool nearest : {false, true}) {
    const VoxelGridParams params{leaf, min_points, nearest};
    VoxelGrid grid(params);
    std::vector<Vec3f> out;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {  // also exercises reuse across calls
      const auto cloud = randomCloud(n, seed * 7919 + n);
      grid.filter(cloud, out);
      const auto expected = voxelFilterBruteForce(cloud, params);
      expectSameClouds(out, expected);
      EXPECT_LE(out.size(), grid.occupiedVoxels());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, VoxelGridOracle,
                         ::testing::Combine(::testing::Values(0, 1, 17, 1000, 30000),
                                            ::testing::Values(0.05, 0.15, 1.0),
                                            ::testing::Values(1U, 2U, 5U)));

// Scan-ordered input (points along rings, as the simulated LIDAR emits them): long runs of
// consecutive points share a voxel, interleaved with returns to voxels seen earlier.
TEST(VoxelGrid, RingOrderedRunsMatchBruteForce) {
  std::mt19937_64 rng(11);
  std::normal_distribution<float> noise(0.0F, 0.01F);
  std::vector<Vec3f> cloud;
  for (int ring = 0; ring < 16; ++ring) {
    const float z = -0.5F + 0.07F * static_cast<float>(ring);
    for (int a = 0; a < 1800; ++a) {
      const float az = -3.14159F + 0.0034907F * static_cast<float>(a);
      const float r = 2.0F + 0.5F * std::sin(3.0F * az);
      cloud.emplace_back(r * std::cos(az) + noise(rng), r * std::sin(az) + noise(rng), z);
      if (a % 97 == 0) {
        cloud.push_back(cloud.front());  // back to a voxel of the first run
      }
    }
  }
  for (const std::uint32_t min_points : {1U, 2U, 4U}) {
    for (const bool nearest : {false, true}) {
      const VoxelGridParams params{0.15, min_points, nearest};
      VoxelGrid grid(params);
      std::vector<Vec3f> out;
      grid.filter(cloud, out);
      expectSameClouds(out, voxelFilterBruteForce(cloud, params));
    }
  }
}

// The nearest representative is a measured point and never lies behind the visible surface: for
// a wall corner seen from the origin, the centroid sits inside the solid, the nearest point not.
TEST(VoxelGrid, NearestToOriginKeepsTheCornerOfAnObstacle) {
  std::vector<Vec3f> pts;
  // Two faces of a box corner at (1, 0.5): the face x = 1 (y >= 0.5) and the face y = 0.5
  // (x >= 1), sampled finely within one 0.2 m voxel [1.0, 1.2) x [0.4, 0.6).
  for (int i = 0; i < 10; ++i) {
    const float t = 0.01F * static_cast<float>(i);
    pts.emplace_back(1.0F, 0.5F + t, 0.05F);
    pts.emplace_back(1.0F + t, 0.5F, 0.05F);
  }
  std::vector<Vec3f> centroid;
  std::vector<Vec3f> nearest;
  VoxelGrid(VoxelGridParams{0.2, 1, false}).filter(pts, centroid);
  VoxelGrid(VoxelGridParams{0.2, 1, true}).filter(pts, nearest);
  ASSERT_EQ(centroid.size(), 1U);
  ASSERT_EQ(nearest.size(), 1U);
  EXPECT_GT(centroid[0].x(), 1.0F);  // inside the box
  EXPECT_GT(centroid[0].y(), 0.5F);
  EXPECT_FLOAT_EQ(nearest[0].x(), 1.0F);  // the corner itself
  EXPECT_FLOAT_EQ(nearest[0].y(), 0.5F);
}

TEST(VoxelGrid, CentroidAndFloorAtNegativeCoordinates) {
  VoxelGrid grid({1.0, 1});
  std::vector<Vec3f> out;
  // -0.25 and -0.75 share voxel -1; +0.25 is voxel 0; exactly 1.0 belongs to voxel 1.
  grid.filter({{-0.25F, 0.5F, 0.5F}, {0.25F, 0.5F, 0.5F}, {-0.75F, 0.5F, 0.5F}, {1.0F, 0.F, 0.F}},
              out);
  ASSERT_EQ(out.size(), 3U);
  EXPECT_FLOAT_EQ(out[0].x(), -0.5F);  // first appearance order: voxel -1, 0, 1
  EXPECT_FLOAT_EQ(out[1].x(), 0.25F);
  EXPECT_FLOAT_EQ(out[2].x(), 1.0F);
}

TEST(VoxelGrid, MinPointsRejectsSparseVoxels) {
  VoxelGrid grid({0.5, 3});
  std::vector<Vec3f> out;
  grid.filter({{0.1F, 0.1F, 0.1F}, {0.2F, 0.2F, 0.2F}, {0.3F, 0.3F, 0.3F}, {5.0F, 5.0F, 5.0F}},
              out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_NEAR(out[0].x(), 0.2F, 1e-6F);
}

TEST(VoxelGrid, SkipsAndCountsFarAndNonFinitePoints) {
  VoxelGrid grid({0.1, 1});
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Vec3f> out;
  grid.filter({{1.0F, 1.0F, 1.0F},
               {2e5F, 0.0F, 0.0F},  // 2e6 voxels > 2^20
               {0.0F, -2e5F, 0.0F},
               {inf, 0.0F, 0.0F},
               {nan, nan, nan},
               {1.0F, 1.0F, 1.02F}},
              out);
  EXPECT_EQ(out.size(), 1U);
  EXPECT_EQ(grid.skipped(), 4U);
}

// Values where the vectorised key pass and the scalar key of the oracle could part: voxel
// boundaries (exact multiples of a binary leaf), -0, the +-2^20 index limit and its neighbours,
// and a NaN or infinity in each coordinate, each value in each of the four SIMD lanes.
TEST(VoxelGrid, BoundaryAndLimitValuesInEveryLaneMatchBruteForce) {
  const float leaf = 0.25F;
  const float limit = 1048576.0F * leaf;
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> values = {0.0F,
                               -0.0F,
                               limit,
                               -limit,
                               std::nextafter(limit, 0.0F),
                               std::nextafter(-limit, 0.0F),
                               std::nextafter(-limit, -inf),
                               inf,
                               -inf,
                               nan,
                               1e30F,
                               -1e30F};
  for (int k = -8; k <= 8; ++k) {
    values.push_back(static_cast<float>(k) * leaf);
    values.push_back(std::nextafter(static_cast<float>(k) * leaf, -inf));
  }
  std::vector<Vec3f> cloud;
  for (std::size_t shift = 0; shift < 4; ++shift) {
    for (std::size_t pad = 0; pad < shift; ++pad) {
      cloud.emplace_back(0.1F, 0.1F, 0.1F);
    }
    for (const float v : values) {
      cloud.emplace_back(v, 0.3F, -0.3F);
      cloud.emplace_back(0.3F, v, -0.3F);
      cloud.emplace_back(0.3F, -0.3F, v);
      cloud.emplace_back(v, v, v);
    }
  }
  const VoxelGridParams params{leaf, 1, false};
  VoxelGrid grid(params);
  std::vector<Vec3f> out;
  grid.filter(cloud, out);
  const std::vector<Vec3f> expected = voxelFilterBruteForce(cloud, params);
  ASSERT_EQ(out.size(), expected.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i], expected[i]) << "voxel " << i;  // same arithmetic: bit for bit
  }
  auto inside = [&](float v) {  // the grid's rule with inv_leaf = 4 (exact)
    const float f = v * (1.0F / leaf);
    return f >= -1048576.0F && f < 1048576.0F;
  };
  std::size_t skipped = 0;
  for (const Vec3f& p : cloud) {
    skipped += inside(p.x()) && inside(p.y()) && inside(p.z()) ? 0 : 1;
  }
  EXPECT_GT(skipped, 0U);
  EXPECT_EQ(grid.skipped(), skipped);
}

TEST(VoxelGrid, ManyVoxelsGrowTheTable) {
  std::vector<Vec3f> cloud;
  for (int i = -60; i < 60; ++i) {
    for (int j = -60; j < 60; ++j) {
      cloud.emplace_back(i * 0.1F + 0.05F, j * 0.1F + 0.05F, 0.05F);
    }
  }
  VoxelGrid grid({0.1, 1});
  std::vector<Vec3f> out;
  grid.filter(cloud, out);
  EXPECT_EQ(out.size(), cloud.size());
  expectSameClouds(out, voxelFilterBruteForce(cloud, {0.1, 1}));
  grid.filter({{0.05F, 0.05F, 0.05F}}, out);  // a small call after a large one
  EXPECT_EQ(out.size(), 1U);
}

TEST(VoxelGridParams, InvalidValuesThrowWithTheFieldName) {
  const auto message = [](const VoxelGridParams& p) {
    try {
      p.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({-1.0, 2}), "voxel_grid.leaf_size_m must be > 0 (got -1)");
  EXPECT_NE(message({0.0, 2}).find("voxel_grid.leaf_size_m"), std::string::npos);
  EXPECT_NE(message({std::nan(""), 2}).find("nan"), std::string::npos);
  EXPECT_NE(message({1e-9, 2}).find("voxel_grid.leaf_size_m"), std::string::npos);
  EXPECT_NE(message({0.1, 0}).find("voxel_grid.min_points"), std::string::npos);
  EXPECT_EQ(message({0.1, 1}), "");
  EXPECT_THROW(VoxelGrid({-1.0, 1}), ConfigError);
}

}  // namespace
}  // namespace burrow
