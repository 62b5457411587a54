#include "burrow/planning/kd_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace burrow {
namespace {

std::vector<Vec3f> randomCloud(std::size_t n, std::uint64_t seed, float extent) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<Vec3f> pts(n);
  for (auto& p : pts) {
    p = Vec3f(u(rng), u(rng), u(rng));
  }
  return pts;
}

class KdTreeOracle : public ::testing::TestWithParam<std::size_t> {};

TEST_P(KdTreeOracle, NearestMatchesBruteForce) {
  const std::size_t n = GetParam();
  const auto pts = randomCloud(n, 42 + n, 5.0F);
  PointKdTree tree;
  tree.build(pts);
  ASSERT_EQ(tree.size(), n);
  const auto queries = randomCloud(300, 7 + n, 6.0F);
  for (const auto& q : queries) {
    const NearestResult a = tree.nearest(q);
    const NearestResult b = bruteForceNearest(pts, q);
    ASSERT_EQ(a.found, b.found);
    EXPECT_NEAR(a.distance, b.distance, 1e-5F);
    for (float bound : {0.05F, 0.3F, 1.0F}) {
      const NearestResult ab = tree.nearest(q, bound);
      const NearestResult bb = bruteForceNearest(pts, q, bound);
      ASSERT_EQ(ab.found, bb.found) << "bound " << bound;
      if (ab.found) {
        EXPECT_NEAR(ab.distance, bb.distance, 1e-5F);
        EXPECT_LT(ab.distance, bound);
      }
    }
  }
}

TEST_P(KdTreeOracle, RadiusSearchMatchesBruteForce) {
  const std::size_t n = GetParam();
  const auto pts = randomCloud(n, 99 + n, 3.0F);
  PointKdTree tree;
  tree.build(pts);
  std::vector<std::uint32_t> found;
  for (const auto& q : randomCloud(50, 5, 3.0F)) {
    tree.radiusSearch(q, 0.8F, found);
    std::sort(found.begin(), found.end());
    std::vector<std::uint32_t> expected;
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      if ((pts[i] - q).squaredNorm() < 0.8F * 0.8F) {
        expected.push_back(i);
      }
    }
    EXPECT_EQ(found, expected);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, KdTreeOracle, ::testing::Values(1, 2, 17, 500, 5000));

TEST(KdTree, EmptyAndRebuild) {
  PointKdTree tree;
  EXPECT_FALSE(tree.nearest(Vec3f::Zero()).found);
  tree.build(std::vector<Vec3f>{});
  EXPECT_FALSE(tree.nearest(Vec3f::Zero()).found);
  tree.build(std::vector<Vec3f>{Vec3f(1, 0, 0)});
  EXPECT_NEAR(tree.nearest(Vec3f::Zero()).distance, 1.0F, 1e-6F);
  tree.build(std::vector<Vec3f>{Vec3f(0, 2, 0), Vec3f(0, 3, 0)});
  EXPECT_NEAR(tree.nearest(Vec3f::Zero()).distance, 2.0F, 1e-6F);
  EXPECT_FALSE(tree.nearest(Vec3f::Zero(), 1.5F).found);
  EXPECT_FALSE(tree.nearest(Vec3f::Zero(), 0.0F).found);
}

// build(points, centre, radius) indexes exactly the points within the ball (in input order),
// and its nearest() is brute force over them.
TEST(KdTree, BuildWithinABallKeepsThePointsInsideIt) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-5.0F, 5.0F);
  std::vector<Vec3f> pts;
  for (int i = 0; i < 4000; ++i) {
    pts.emplace_back(u(rng), u(rng), u(rng));
  }
  pts.emplace_back(3.0F, 0.0F, 0.0F);  // on the sphere: kept
  const Vec3f centre(1.0F, 0.0F, 0.0F);
  PointKdTree tree;
  tree.build(pts, centre, 2.0F);
  std::vector<Vec3f> inside;
  for (const Vec3f& p : pts) {
    if ((p - centre).squaredNorm() <= 4.0F) {
      inside.push_back(p);
    }
  }
  ASSERT_GT(inside.size(), 100U);
  EXPECT_EQ(tree.points(), inside);
  for (int q = 0; q < 200; ++q) {
    const Vec3f query(u(rng), u(rng), u(rng));
    const NearestResult a = tree.nearest(query, 1.5F);
    const NearestResult b = bruteForceNearest(inside, query, 1.5F);
    ASSERT_EQ(a.found, b.found) << q;
    if (a.found) {
      EXPECT_NEAR(a.distance, b.distance, 1e-5F) << q;
    }
  }
  tree.build(pts, centre, 0.0F);
  EXPECT_TRUE(tree.points().empty() || tree.points().size() == 1U);
  EXPECT_FALSE(tree.nearest(Vec3f(10.0F, 10.0F, 10.0F), 1.0F).found);
}

TEST(KdTree, DuplicatePointsAndMove) {
  std::vector<Vec3f> pts(1000, Vec3f(1, 1, 1));
  PointKdTree tree;
  tree.build(pts);
  EXPECT_NEAR(tree.nearest(Vec3f(1, 1, 2)).distance, 1.0F, 1e-6F);
  PointKdTree moved = std::move(tree);
  EXPECT_NEAR(moved.nearest(Vec3f(1, 1, 2)).distance, 1.0F, 1e-6F);
}

}  // namespace
}  // namespace burrow
