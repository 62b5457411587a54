#include "burrow/exploration/frontier_views.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "burrow/core/error.hpp"

namespace burrow::exploration {
namespace {

constexpr double kRes = 0.4;

// A closed corridor at 0.4 m (x 0-39, y 0-9, z 0-7 cells: rock on every side) with a hole of
// three never-observed cells in the wall at y = 9 (x = 20, z = 1..3): the free cells beside it
// are frontier cells no scan resolves.
VoxelGrid3 corridor(const Vec3& origin = Vec3::Zero(), const Index3& shift = Index3::Zero(),
                    const Index3& dims = {40, 10, 8}) {
  VoxelGrid3 grid(origin, kRes, dims, Occupancy::Unknown);
  for (int x = 0; x < 40; ++x) {
    for (int y = 0; y < 10; ++y) {
      for (int z = 0; z < 8; ++z) {
        const bool rock = x == 0 || x == 39 || y == 0 || y == 9 || z == 0 || z == 7;
        grid.set(Index3(x, y, z) + shift, rock ? Occupancy::Occupied : Occupancy::Free);
      }
    }
  }
  for (int z = 1; z <= 3; ++z) {
    grid.set(Index3(20, 9, z) + shift, Occupancy::Unknown);
  }
  return grid;
}

FrontierIndex indexOf(const VoxelGrid3& grid) {
  FrontierIndex index(AStarParams{.wheel_height_m = 0.4, .clearance_m = 0.3, .body_height_m = 0.4});
  index.rebuild(grid);
  return index;
}

std::size_t hole(const VoxelGrid3& grid, int z, const Index3& shift = Index3::Zero()) {
  return grid.linear(Index3(20, 8, z) + shift);
}

Vec3 at(double x) { return {x, 1.8, 0.9}; }  // a sensor in the corridor, 2 m from the hole's wall

TEST(FrontierViews, TheHoleIsAFrontier) {
  const VoxelGrid3 grid = corridor();
  const FrontierIndex index = indexOf(grid);
  ASSERT_GE(index.frontierSlot(hole(grid, 1)), 0);
  ASSERT_GE(index.frontierSlot(hole(grid, 3)), 0);
  EXPECT_EQ(clusterFrontiers(grid, index).size(), 1U);
}

TEST(FrontierViews, CellsInViewFromDistinctPosesAreExcluded) {
  const VoxelGrid3 grid = corridor();
  const FrontierIndex index = indexOf(grid);
  FrontierViews views;
  const Mat3 level = Mat3::Identity();
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(views.observe(grid, index, at(4.0 + k), level), 3U);
  }
  EXPECT_EQ(views.views(grid, hole(grid, 2)), 3);
  EXPECT_TRUE(views.excludedSlots(grid, index).empty());  // 3 < views_to_exclude
  EXPECT_EQ(clusterFrontiers(grid, index, {}, views.excludedSlots(grid, index)).size(), 1U);
  // The same pose again (within view_spacing_m) adds nothing; a new one makes four.
  EXPECT_EQ(views.observe(grid, index, at(6.3), level), 0U);
  EXPECT_GE(views.observe(grid, index, at(7.5), level), 3U);
  const auto excluded = views.excludedSlots(grid, index);
  ASSERT_EQ(excluded.size(), index.frontierCells().size());
  EXPECT_EQ(excluded[static_cast<std::size_t>(index.frontierSlot(hole(grid, 1)))], 1);
  EXPECT_TRUE(clusterFrontiers(grid, index, {}, excluded).empty());
}

TEST(FrontierViews, OutOfRangeOutOfTheFieldOfViewOrHiddenIsNoView) {
  const VoxelGrid3 grid = corridor();
  const FrontierIndex index = indexOf(grid);
  {
    FrontierViews views({.range_m = 4.0});
    EXPECT_EQ(views.observe(grid, index, at(2.0), Mat3::Identity()), 0U);  // 6.5 m away
    EXPECT_GT(views.observe(grid, index, at(6.5), Mat3::Identity()), 0U);
  }
  {
    // Pitched 60 deg up: the hole, near the sensor's height, is far below its beams.
    FrontierViews views;
    const Mat3 pitched = Eigen::AngleAxisd(-std::numbers::pi / 3.0, Vec3::UnitY()).matrix();
    EXPECT_EQ(views.observe(grid, index, at(6.0), pitched), 0U);
    // From straight beside the hole (2 m away) its lower cells are within 15 deg of a level
    // sensor, its top cell (0.7 m higher: 19 deg) is not.
    EXPECT_GT(views.observe(grid, index, Vec3(8.2, 1.8, 0.7), Mat3::Identity()), 0U);
    EXPECT_EQ(views.views(grid, hole(grid, 1)), 1);
    EXPECT_EQ(views.views(grid, hole(grid, 3)), 0);
  }
  {
    // A pillar of rock between the sensor and the hole.
    VoxelGrid3 g = corridor();
    for (int z = 1; z < 7; ++z) {
      for (int y = 5; y <= 8; ++y) {
        g.set({17, y, z}, Occupancy::Occupied);
      }
    }
    const FrontierIndex ix = indexOf(g);
    FrontierViews views;
    EXPECT_EQ(views.observe(g, ix, Vec3(5.0, 3.0, 0.9), Mat3::Identity()), 0U);
  }
  {
    FrontierViews views({.enabled = false});
    EXPECT_EQ(views.observe(grid, index, at(6.0), Mat3::Identity()), 0U);
    EXPECT_TRUE(views.excludedSlots(grid, index).empty());
  }
  {
    FrontierViews views;
    const Vec3 nan(std::nan(""), 0.0, 0.0);
    EXPECT_EQ(views.observe(grid, index, nan, Mat3::Identity()), 0U);
  }
}

TEST(FrontierViews, CountsSurviveTheGrowthOfTheGrid) {
  const VoxelGrid3 grid = corridor();
  const FrontierIndex index = indexOf(grid);
  FrontierViews views;
  for (int k = 0; k < 4; ++k) {
    views.observe(grid, index, at(4.0 + k), Mat3::Identity());
  }
  // The same corridor in a grid grown by 5 / 3 / 2 cells towards the minimum corner.
  const Index3 shift(5, 3, 2);
  const VoxelGrid3 grown = corridor(-kRes * shift.cast<double>(), shift, {50, 16, 12});
  const FrontierIndex grown_index = indexOf(grown);
  EXPECT_EQ(views.views(grown, hole(grown, 2, shift)), 4);
  EXPECT_TRUE(
      clusterFrontiers(grown, grown_index, {}, views.excludedSlots(grown, grown_index)).empty());
}

TEST(FrontierViews, ClusterFrontiersRefusesAMaskOfTheWrongSize) {
  const VoxelGrid3 grid = corridor();
  const FrontierIndex index = indexOf(grid);
  const std::vector<std::uint8_t> bad(index.frontierCells().size() + 1, 0);
  EXPECT_THROW((void)clusterFrontiers(grid, index, {}, bad), std::invalid_argument);
}

TEST(FrontierViews, Validation) {
  EXPECT_THROW(FrontierViews({.range_m = 0.0}), ConfigError);
  EXPECT_THROW(FrontierViews({.range_m = 0.4, .min_range_m = 0.5}), ConfigError);
  EXPECT_THROW(FrontierViews({.half_fov_rad = 0.0}), ConfigError);
  EXPECT_THROW(FrontierViews({.half_fov_rad = 2.0}), ConfigError);
  EXPECT_THROW(FrontierViews({.view_spacing_m = 0.0}), ConfigError);
  EXPECT_THROW(FrontierViews({.views_to_exclude = 0}), ConfigError);
}

}  // namespace
}  // namespace burrow::exploration
