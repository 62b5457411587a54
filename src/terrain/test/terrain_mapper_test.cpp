// TerrainMapper on synthetic scans: accumulation in the odometry frame, classes of flat, rough and
// rocky ground, memory bounds and window, the layer, and the planner flying over the rocks.
#include "burrow/terrain/terrain_mapper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "burrow/core/error.hpp"
#include "burrow/mapping/astar.hpp"

namespace burrow::terrain {
namespace {

// A 2 m wide tunnel floor along +x (y in [0, 2]) with a rough patch and a rock patch.
struct Ground {
  double rough_x0{100.0}, rough_x1{100.0};  // gaussian roughness sigma_rough there
  double rock_x0{100.0}, rock_x1{100.0};    // 0.2 m rocks, 0.15 m high, every 0.3 m
  double sigma_rough{0.012};
  double z0{0.0};  // floor height in odometry

  [[nodiscard]] double height(double x, double y) const {
    if (x >= rock_x0 && x < rock_x1 && std::fmod(x - rock_x0, 0.3) < 0.2 &&
        std::fmod(y, 0.3) < 0.2) {
      return z0 + 0.15;
    }
    return z0;
  }
};

// One scan from a vehicle at (vx, 1, z0 + 0.2): floor points within 4 m on a jittered 2.5 cm
// lattice, and a ceiling at 2 m (above the vehicle: never ground).
std::vector<Vec3f> scan(const Ground& g, double vx, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> jitter(-0.0125, 0.0125);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Vec3f> out;
  for (double x = std::max(0.0, vx - 4.0); x < vx + 4.0; x += 0.025) {
    for (double y = 0.0125; y < 2.0; y += 0.025) {
      const double px = x + jitter(rng);
      const double py = std::clamp(y + jitter(rng), 0.0, 1.999);
      double z = g.height(px, py) + 0.001 * noise(rng);
      if (px >= g.rough_x0 && px < g.rough_x1) {
        z += g.sigma_rough * noise(rng);
      }
      out.emplace_back(static_cast<float>(px), static_cast<float>(py), static_cast<float>(z));
      if (static_cast<int>(x / 0.025) % 4 == 0) {
        out.emplace_back(static_cast<float>(px), static_cast<float>(py),
                         static_cast<float>(g.z0 + 2.0));
      }
    }
  }
  out.emplace_back(std::nanf(""), 0.0F, 0.0F);
  return out;
}

Vec3 vehicle(const Ground& g, double vx) { return {vx, 1.0, g.z0 + 0.2}; }

struct Counts {
  int unknown{0}, easy{0}, difficult{0}, untraversable{0};
  [[nodiscard]] int total() const { return unknown + easy + difficult + untraversable; }
};

// Classes of the layer cells whose centres are inside [x0, x1] x [0.1, 1.9].
Counts classesIn(const TraversabilityLayer& layer, double x0, double x1) {
  Counts c;
  for (int j = 0; j < layer.dims().y(); ++j) {
    for (int i = 0; i < layer.dims().x(); ++i) {
      const Vec2 p = layer.center({i, j});
      if (p.x() < x0 || p.x() > x1 || p.y() < 0.1 || p.y() > 1.9) {
        continue;
      }
      switch (layer.at({i, j})) {
        case Traversability::Unknown:
          ++c.unknown;
          break;
        case Traversability::Easy:
          ++c.easy;
          break;
        case Traversability::Difficult:
          ++c.difficult;
          break;
        case Traversability::Untraversable:
          ++c.untraversable;
          break;
      }
    }
  }
  return c;
}

TEST(TerrainMapper, ClassesOfFlatRoughAndRockyGround) {
  Ground g;
  g.z0 = 12.0;  // the odometry origin is not on the floor
  g.rough_x0 = 4.0;
  g.rough_x1 = 5.5;
  g.rock_x0 = 6.0;
  g.rock_x1 = 7.5;
  std::mt19937_64 rng(3);
  TerrainMapper mapper;
  for (double vx = 1.0; vx <= 5.0; vx += 0.5) {
    const auto pts = scan(g, vx, rng);
    const TerrainInsertStats st = mapper.insertScan(pts, vehicle(g, vx));
    EXPECT_EQ(st.non_finite_points, 1U);
    EXPECT_GT(st.out_of_range_points, 0U);  // the ceiling
    EXPECT_EQ(st.kept_points + st.out_of_range_points + st.non_finite_points, pts.size());
  }
  const auto map = mapper.analyze();
  ASSERT_TRUE(map.has_value()) << map.error().message;
  EXPECT_DOUBLE_EQ(map->grid.resolution_m, 0.2);
  const auto layer = mapper.layer();
  ASSERT_TRUE(layer.has_value());
  EXPECT_EQ(layer->dims(), Index2(static_cast<int>(map->grid.cols),
                                  static_cast<int>(map->grid.rows)));
  EXPECT_DOUBLE_EQ(layer->origin().x(), map->grid.origin_x_m);

  const Counts flat = classesIn(*layer, 1.0, 3.8);
  EXPECT_EQ(flat.easy, flat.total()) << flat.difficult << " " << flat.untraversable;
  const Counts rough = classesIn(*layer, 4.15, 5.35);
  EXPECT_GE(rough.difficult, 0.7 * rough.total()) << rough.easy << " " << rough.untraversable;
  EXPECT_LE(rough.untraversable, 0.05 * rough.total());
  const Counts rocks = classesIn(*layer, 6.05, 7.45);
  EXPECT_GE(rocks.untraversable, 0.8 * rocks.total()) << rocks.easy << " " << rocks.difficult;
  // Beyond the reach of the scans (vehicle at x = 5 with 4 m range, window 5 m): unknown.
  const Counts far = classesIn(*layer, 9.2, 9.9);
  EXPECT_EQ(far.unknown, far.total());
  EXPECT_GT(far.total(), 0);
  // Cell boundaries are multiples of the resolution.
  EXPECT_NEAR(std::remainder(map->grid.origin_x_m, 0.2), 0.0, 1e-9);
}

TEST(TerrainMapper, BoundedMemoryAndRollingWindow) {
  Ground g;
  std::mt19937_64 rng(5);
  TerrainMapperParams p;
  p.max_scans = 4;
  p.max_points = 60'000;
  p.window_half_size_m = 3.0;
  TerrainMapper mapper(p);
  std::size_t dropped = 0;
  for (double vx = 0.0; vx <= 30.0; vx += 1.0) {
    const auto st = mapper.insertScan(scan(g, vx, rng), vehicle(g, vx));
    dropped += st.dropped_scans;
    EXPECT_LE(mapper.scanCount(), 4U);
    EXPECT_LE(mapper.pointCount(), 60'000U);
  }
  EXPECT_GT(dropped, 20U);
  // Only ground within the window around the last position (x = 30) is analysed.
  const auto map = mapper.analyze();
  ASSERT_TRUE(map.has_value());
  EXPECT_LE(map->grid.origin_x_m, 27.0);
  EXPECT_GE(map->grid.origin_x_m + map->grid.cols * map->grid.resolution_m, 33.0);
  EXPECT_LE(map->grid.cellCount(), 31U * 31U);
  // One huge scan is decimated to the cap.
  TerrainMapperParams small = p;
  small.max_points = 1000;
  TerrainMapper tiny(small);
  const auto st = tiny.insertScan(scan(g, 2.0, rng), vehicle(g, 2.0));
  EXPECT_EQ(st.kept_points, 1000U);
  EXPECT_EQ(tiny.pointCount(), 1000U);
  tiny.reset();
  EXPECT_EQ(tiny.pointCount(), 0U);
  EXPECT_EQ(tiny.scanCount(), 0U);
  // A non-finite vehicle position ignores the scan.
  const auto bad = tiny.insertScan(scan(g, 2.0, rng), Vec3(std::nan(""), 0.0, 0.0));
  EXPECT_EQ(bad.kept_points, 0U);
  EXPECT_EQ(tiny.pointCount(), 0U);
  // Before any scan: all unknown.
  TerrainMapper fresh;
  const auto empty = fresh.layer();
  ASSERT_TRUE(empty.has_value());
  EXPECT_EQ(empty->count(Traversability::Unknown), empty->size());
}

TEST(TerrainMapper, InflationAndConversion) {
  TerrainMap map;
  GridSpec spec;
  spec.resolution_m = 0.1;
  spec.origin_x_m = 1.0;
  spec.origin_y_m = -0.5;
  spec.cols = 9;
  spec.rows = 7;
  map.reset(spec);
  std::fill(map.cls.begin(), map.cls.end(), TerrainClass::Easy);
  map.cls[spec.index(4, 3)] = TerrainClass::Untraversable;
  map.cls[spec.index(0, 0)] = TerrainClass::Difficult;
  map.cls[spec.index(8, 6)] = TerrainClass::Unknown;
  const TraversabilityLayer plain = toTraversabilityLayer(map);
  EXPECT_EQ(plain.count(Traversability::Untraversable), 1U);
  EXPECT_EQ(plain.atPoint({1.45, -0.15}), Traversability::Untraversable);
  EXPECT_EQ(plain.atPoint({1.05, -0.45}), Traversability::Difficult);
  EXPECT_EQ(plain.atPoint({1.85, 0.15}), Traversability::Unknown);
  const TraversabilityLayer grown = toTraversabilityLayer(map, 0.15);
  EXPECT_EQ(grown.count(Traversability::Untraversable), 9U);  // 3 x 3: the diagonal is 0.141 m
  EXPECT_EQ(toTraversabilityLayer(TerrainMap{}).size(), 0U);
  EXPECT_EQ(toTraversability(TerrainClass::Difficult), Traversability::Difficult);
}

TEST(TerrainMapper, ParamsAreValidated) {
  TerrainMapperParams p;
  p.max_dz_m = p.min_dz_m;
  EXPECT_THROW(TerrainMapper{p}, ConfigError);
  p = {};
  p.window_half_size_m = 0.0;
  EXPECT_THROW(TerrainMapper{p}, ConfigError);
  p = {};
  p.window_half_size_m = 1000.0;  // too many cells
  EXPECT_THROW(TerrainMapper{p}, ConfigError);
  p = {};
  p.max_scans = 0;
  EXPECT_THROW(TerrainMapper{p}, ConfigError);
  p = {};
  p.analysis.resolution_m = -1.0;
  try {
    TerrainMapper m(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("TerrainMapperParams.analysis"), std::string::npos);
  }
}

// The mapper's layer in the planner: a rock patch across the tunnel is flown over, the rest is
// rolled.
TEST(TerrainMapper, PlannerFliesOverTheRockPatch) {
  Ground g;
  g.rock_x0 = 3.0;
  g.rock_x1 = 4.5;
  std::mt19937_64 rng(9);
  TerrainMapperParams mp;
  mp.inflate_untraversable_m = 0.15;  // covers the lone flat cells between the rocks
  TerrainMapper mapper(mp);
  for (double vx = 0.5; vx <= 7.5; vx += 0.5) {
    (void)mapper.insertScan(scan(g, vx, rng), vehicle(g, 4.0));
  }
  const auto layer = mapper.layer();
  ASSERT_TRUE(layer.has_value());
  // Voxels: a flat floor at z = 0 (the rocks are too small for the 0.2 m voxels).
  VoxelGrid3 grid(Vec3(0.0, 0.0, -0.2), 0.2, Index3(40, 10, 8), Occupancy::Free);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 40; ++x) {
      grid.set({x, y, 0}, Occupancy::Occupied);
    }
  }
  AStarParams params;
  params.clearance_m = 0.0;
  const Vec3 start(0.5, 1.1, 0.1);
  const Vec3 goal(7.5, 1.1, 0.1);
  const PathResult without = planPath(grid, start, goal, params);
  const PathResult with = planPath(grid, *layer, start, goal, params);
  ASSERT_TRUE(without.found() && with.found());
  int air_without = 0;
  int air_with = 0;
  for (const auto& n : without.path) {
    air_without += n.mode == MobilityMode::Aerial ? 1 : 0;
  }
  for (const auto& n : with.path) {
    air_with += n.mode == MobilityMode::Aerial ? 1 : 0;
    if (n.mode == MobilityMode::Ground && n.position.x() > 0.6) {
      EXPECT_NE(layer->atPoint(n.position.head<2>()), Traversability::Untraversable);
    }
    if (n.position.x() > 3.1 && n.position.x() < 4.4) {
      EXPECT_EQ(n.mode, MobilityMode::Aerial) << n.position.transpose();
    }
  }
  EXPECT_EQ(air_without, 0);
  EXPECT_GE(air_with, 6);
  EXPECT_EQ(with.path.back().mode, MobilityMode::Ground);
}

}  // namespace
}  // namespace burrow::terrain
