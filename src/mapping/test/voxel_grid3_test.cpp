#include "burrow/mapping/voxel_grid3.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "burrow/core/error.hpp"

namespace burrow {
namespace {

TEST(VoxelGrid3, IndexRoundTrip) {
  const VoxelGrid3 grid(Vec3(-1.0, 2.0, 0.5), 0.2, Index3(7, 5, 3));
  EXPECT_EQ(grid.size(), 105U);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const Index3 c = grid.unlinear(i);
    ASSERT_TRUE(grid.contains(c));
    EXPECT_EQ(grid.linear(c), i);
    EXPECT_EQ(grid.find(grid.center(c)), c);
    EXPECT_EQ(grid.cellOf(grid.center(c)), c);
  }
}

TEST(VoxelGrid3, FindOutside) {
  const VoxelGrid3 grid(Vec3::Zero(), 0.5, Index3(4, 4, 4));
  EXPECT_FALSE(grid.find(Vec3(-0.01, 1.0, 1.0)).has_value());
  EXPECT_FALSE(grid.find(Vec3(1.0, 2.0, 1.0)).has_value());
  EXPECT_FALSE(grid.find(Vec3(std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0)).has_value());
  EXPECT_EQ(grid.find(Vec3(1.99, 0.0, 0.0)), Index3(3, 0, 0));
  EXPECT_EQ(grid.cellOf(Vec3(-0.1, 2.1, 0.0)), Index3(-1, 4, 0));
  EXPECT_EQ(grid.at(Index3(-1, 0, 0)), Occupancy::Unknown);
}

TEST(VoxelGrid3, FillBoxUsesCellCentres) {
  VoxelGrid3 grid(Vec3::Zero(), 1.0, Index3(5, 5, 5), Occupancy::Free);
  grid.fillBox(Vec3(1.0, 1.0, 1.0), Vec3(2.6, 1.5, 1.5), Occupancy::Occupied);
  EXPECT_EQ(grid.count(Occupancy::Occupied), 2U);
  EXPECT_EQ(grid.at({1, 1, 1}), Occupancy::Occupied);
  EXPECT_EQ(grid.at({2, 1, 1}), Occupancy::Occupied);
  EXPECT_EQ(grid.atPoint(Vec3(3.5, 1.5, 1.5)), Occupancy::Free);
  grid.fill(Occupancy::Unknown);
  EXPECT_EQ(grid.count(Occupancy::Unknown), grid.size());
}

TEST(VoxelGrid3, RejectsBadGeometry) {
  EXPECT_THROW(VoxelGrid3(Vec3::Zero(), 0.0, Index3(1, 1, 1)), ConfigError);
  EXPECT_THROW(VoxelGrid3(Vec3::Zero(), 0.1, Index3(1, 0, 1)), ConfigError);
  EXPECT_EQ(toString(Occupancy::Occupied), "occupied");
}

}  // namespace
}  // namespace burrow
