// Hybrid A* with a ground-traversability layer: oracles (appendix algorithm, Dijkstra), the
// property that untraversable terrain never carries a ground node of a path, and scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>
#include <random>

#include "burrow/core/error.hpp"
#include "burrow/mapping/astar.hpp"
#include "burrow/mapping/traversability_layer.hpp"

namespace burrow {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

VoxelGrid3 floorGrid(const Index3& dims, double res) {
  VoxelGrid3 grid(Vec3::Zero(), res, dims, Occupancy::Free);
  for (int y = 0; y < dims.y(); ++y) {
    for (int x = 0; x < dims.x(); ++x) {
      grid.set({x, y, 0}, Occupancy::Occupied);
    }
  }
  return grid;
}

Traversability terrainAt(const TraversabilityLayer& layer, const VoxelGrid3& grid,
                         const Index3& c) {
  return layer.atPoint(grid.center(c).head<2>());
}

// Textbook Dijkstra over classifyNode / nodeCostPerMetre with the layer.
double dijkstra(const VoxelGrid3& grid, const TraversabilityLayer& layer, const AStarParams& params,
                const Index3& start, const Index3& goal) {
  std::vector<double> dist(grid.size(), kInf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[grid.linear(start)] = 0.0;
  open.emplace(0.0, grid.linear(start));
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) {
      continue;
    }
    const Index3 c = grid.unlinear(i);
    if (c == goal) {
      return d;
    }
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Index3 v = c + Index3(dx, dy, dz);
          if ((dx == 0 && dy == 0 && dz == 0) || !grid.contains(v)) {
            continue;
          }
          const NodeClass cls = classifyNode(grid, layer, params, v);
          if (cls == NodeClass::Blocked) {
            continue;
          }
          const double step =
              std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)) * grid.resolution() *
              nodeCostPerMetre(params, grid.at(v), cls, terrainAt(layer, grid, v));
          const std::size_t vi = grid.linear(v);
          if (d + step < dist[vi]) {
            dist[vi] = d + step;
            open.emplace(dist[vi], vi);
          }
        }
      }
    }
  }
  return kInf;
}

// Path invariants with the layer: steps, classes, modes, the cost, and no ground node over
// untraversable terrain (nor over unknown terrain when that is closed to rolling).
void expectValidPath(const VoxelGrid3& grid, const TraversabilityLayer& layer,
                     const AStarParams& params, const PathResult& r) {
  ASSERT_TRUE(r.found());
  double cost = 0.0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const PathNode& node = r.path[i];
    const Index3 d = node.cell - r.path[i - 1].cell;
    ASSERT_EQ(d.cwiseAbs().maxCoeff(), 1) << "step " << i;
    const NodeClass cls = classifyNode(grid, layer, params, node.cell);
    ASSERT_NE(cls, NodeClass::Blocked);
    EXPECT_EQ(node.mode, cls == NodeClass::Air ? MobilityMode::Aerial : MobilityMode::Ground);
    const Traversability t = terrainAt(layer, grid, node.cell);
    if (node.mode == MobilityMode::Ground) {
      EXPECT_NE(t, Traversability::Untraversable) << "ground node on untraversable terrain";
      if (params.unknown_terrain_policy == UnknownPolicy::Occupied) {
        EXPECT_NE(t, Traversability::Unknown);
      }
    }
    cost += d.cast<double>().norm() * grid.resolution() *
            nodeCostPerMetre(params, grid.at(node.cell), cls, t);
  }
  EXPECT_NEAR(cost, r.cost, 1e-9 * (1.0 + cost));
}

struct TerrainCase {
  std::uint64_t seed;
  UnknownPolicy terrain_unknown;
  double difficult_factor;
  double clearance_m;
  double layer_resolution;  // differs from the voxels': columns take the cell of their centre
};

class TerrainOracle : public ::testing::TestWithParam<TerrainCase> {};

TEST_P(TerrainOracle, CostEqualsAppendixAndDijkstra) {
  const TerrainCase tc = GetParam();
  std::mt19937_64 rng(tc.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  AStarParams params;
  params.unknown_policy = UnknownPolicy::Penalised;
  params.clearance_m = tc.clearance_m;
  params.body_height_m = 0.2;
  params.wheel_height_m = 0.2;
  params.difficult_cost_factor = tc.difficult_factor;
  params.unknown_terrain_policy = tc.terrain_unknown;
  params.unknown_terrain_cost_factor = 1.7;
  const double res = 0.2;
  int found = 0;
  int ground_nodes = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Index3 dims(6 + static_cast<int>(rng() % 7), 5 + static_cast<int>(rng() % 6),
                      3 + static_cast<int>(rng() % 3));
    VoxelGrid3 grid = floorGrid(dims, res);
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const Index3 c = grid.unlinear(i);
      const double r = u(rng);
      if (c.z() > 0 && r < 0.12) {
        grid.set(c, Occupancy::Occupied);
      } else if (c.z() > 0 && r < 0.18) {
        grid.set(c, Occupancy::Unknown);
      }
    }
    // The layer covers most of the map (the rest is outside: unknown terrain), shifted.
    const Vec2 lo(-0.3 + 0.4 * u(rng), -0.3 + 0.4 * u(rng));
    const Index2 ldims(static_cast<int>(dims.x() * res / tc.layer_resolution),
                       static_cast<int>(dims.y() * res / tc.layer_resolution));
    TraversabilityLayer layer(lo, tc.layer_resolution, ldims.cwiseMax(1));
    for (auto& cell : layer.cells()) {
      const double r = u(rng);
      cell = r < 0.2   ? Traversability::Unknown
             : r < 0.5 ? Traversability::Easy
             : r < 0.8 ? Traversability::Difficult
                       : Traversability::Untraversable;
    }
    for (int query = 0; query < 4; ++query) {
      auto pick = [&] {
        return Index3(static_cast<int>(rng() % dims.x()), static_cast<int>(rng() % dims.y()),
                      1 + static_cast<int>(rng() % (dims.z() - 1)));
      };
      const Index3 s = pick();
      const Index3 g = pick();
      const PathResult fast = planPath(grid, layer, grid.center(s), grid.center(g), params);
      const PathResult ref = planPathAppendix(grid, layer, grid.center(s), grid.center(g), params);
      ASSERT_EQ(fast.status, ref.status) << "trial " << trial << " query " << query;
      if (fast.status == PathStatus::StartBlocked || fast.status == PathStatus::GoalBlocked) {
        continue;
      }
      const double dj = dijkstra(grid, layer, params, s, g);
      ASSERT_EQ(fast.found(), std::isfinite(dj)) << "trial " << trial << " query " << query;
      if (!fast.found()) {
        continue;
      }
      ++found;
      EXPECT_NEAR(fast.cost, dj, 1e-6 * (1.0 + dj));
      EXPECT_NEAR(ref.cost, dj, 1e-9 * (1.0 + dj));
      expectValidPath(grid, layer, params, fast);
      expectValidPath(grid, layer, params, ref);
      for (const auto& n : fast.path) {
        ground_nodes += n.mode == MobilityMode::Ground ? 1 : 0;
      }
    }
  }
  EXPECT_GT(found, 5);
  EXPECT_GT(ground_nodes, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Seeds, TerrainOracle,
    ::testing::Values(TerrainCase{11, UnknownPolicy::Free, 3.0, 0.0, 0.2},
                      TerrainCase{12, UnknownPolicy::Occupied, 3.0, 0.0, 0.2},
                      TerrainCase{13, UnknownPolicy::Penalised, 2.0, 0.2, 0.2},
                      TerrainCase{14, UnknownPolicy::Free, 8.0, 0.2, 0.1},
                      TerrainCase{15, UnknownPolicy::Penalised, 1.0, 0.0, 0.35},
                      TerrainCase{16, UnknownPolicy::Occupied, 5.0, 0.2, 0.13}));

// Without a layer and with an all-easy layer the planner gives the same answer.
TEST(AStarTerrain, EasyLayerChangesNothing) {
  VoxelGrid3 grid = floorGrid({30, 12, 6}, 0.2);
  grid.fillBox({2.0, 0.0, 0.2}, {2.4, 2.4, 1.2}, Occupancy::Occupied);  // a barrier to fly over
  grid.fillBox({2.0, 0.0, 0.2}, {2.4, 0.6, 1.2}, Occupancy::Free);      // with a detour
  const TraversabilityLayer easy(Vec2(-1.0, -1.0), 0.1, {80, 50}, Traversability::Easy);
  const Vec3 s = grid.center({1, 6, 1});
  const Vec3 g = grid.center({28, 6, 1});
  AStarPlanner planner;
  const PathResult a = planner.plan(grid, s, g);
  const PathResult b = planner.plan(grid, easy, s, g);
  ASSERT_TRUE(a.found() && b.found());
  EXPECT_DOUBLE_EQ(a.cost, b.cost);
  EXPECT_EQ(a.path.size(), b.path.size());
  EXPECT_EQ(a.expansions, b.expansions);
}

int airNodes(const PathResult& r) {
  int n = 0;
  for (const auto& p : r.path) {
    n += p.mode == MobilityMode::Aerial ? 1 : 0;
  }
  return n;
}

// A 6 m x 2 m tunnel floor at 0.2 m; a rock patch across the full width forces an air segment, a
// difficult patch with a cheap detour is avoided on the ground.
TEST(AStarTerrain, RockPatchIsFlownAndDifficultPatchAvoided) {
  const double res = 0.2;
  VoxelGrid3 grid = floorGrid({30, 10, 8}, res);
  const Vec3 s = grid.center({1, 5, 1});
  const Vec3 g = grid.center({28, 5, 1});
  TraversabilityLayer layer(Vec2::Zero(), 0.1, {60, 20}, Traversability::Easy);
  AStarParams params;  // air 5x, difficult 3x, clearance 0.2 m
  AStarPlanner planner(params);

  // Full-width rocks from x = 2.4 to 3.2: no ground node there, the path flies.
  layer.fillBox({2.4, 0.0}, {3.2, 2.0}, Traversability::Untraversable);
  const PathResult rock = planner.plan(grid, layer, s, g);
  ASSERT_TRUE(rock.found());
  int flown_over_rock = 0;
  for (const auto& n : rock.path) {
    const Traversability t = layer.atPoint(n.position.head<2>());
    if (t == Traversability::Untraversable) {
      EXPECT_EQ(n.mode, MobilityMode::Aerial);
      ++flown_over_rock;
    }
  }
  EXPECT_GE(flown_over_rock, 4);
  EXPECT_LE(airNodes(rock), flown_over_rock + 2);  // lands again right after the rocks
  EXPECT_EQ(rock.path.front().mode, MobilityMode::Ground);
  EXPECT_EQ(rock.path.back().mode, MobilityMode::Ground);
  EXPECT_NEAR(planPathAppendix(grid, layer, s, g, params).cost, rock.cost, 1e-6);

  // Difficult instead, on the centre strip only (y in [0.6, 1.4]): rolling around it is cheap.
  layer.fillBox({0.0, 0.0}, {6.0, 2.0}, Traversability::Easy);
  layer.fillBox({2.0, 0.6}, {4.0, 1.4}, Traversability::Difficult);
  const PathResult detour = planner.plan(grid, layer, s, g);
  ASSERT_TRUE(detour.found());
  EXPECT_EQ(airNodes(detour), 0);
  for (const auto& n : detour.path) {
    EXPECT_NE(layer.atPoint(n.position.head<2>()), Traversability::Difficult) << n.cell.transpose();
  }
  // Full width difficult: crossing it on the ground (3x) beats flying (5x).
  layer.fillBox({2.0, 0.0}, {4.0, 2.0}, Traversability::Difficult);
  const PathResult across = planner.plan(grid, layer, s, g);
  ASSERT_TRUE(across.found());
  EXPECT_EQ(airNodes(across), 0);
  EXPECT_GT(across.cost, detour.cost);
  // ... unless difficult costs more than flying.
  params.difficult_cost_factor = 8.0;
  const PathResult over = planPath(grid, layer, s, g, params);
  EXPECT_GT(airNodes(over), 0);
}

TEST(AStarTerrain, UnknownTerrainPolicies) {
  VoxelGrid3 grid = floorGrid({20, 6, 6}, 0.2);
  const Vec3 s = grid.center({1, 3, 1});
  const Vec3 g = grid.center({18, 3, 1});
  // The layer ends at x = 2 m: the rest of the map is unknown terrain.
  const TraversabilityLayer layer(Vec2::Zero(), 0.2, {10, 6}, Traversability::Easy);
  AStarParams params;
  params.unknown_terrain_policy = UnknownPolicy::Free;
  const PathResult free = planPath(grid, layer, s, g, params);
  params.unknown_terrain_policy = UnknownPolicy::Penalised;
  const PathResult penalised = planPath(grid, layer, s, g, params);
  params.unknown_terrain_policy = UnknownPolicy::Occupied;
  const PathResult closed = planPath(grid, layer, s, g, params);
  ASSERT_TRUE(free.found() && penalised.found() && closed.found());
  EXPECT_EQ(airNodes(free), 0);
  EXPECT_EQ(airNodes(penalised), 0);
  EXPECT_NEAR(penalised.cost - free.cost, (1.5 - 1.0) * 9 * 0.2, 1e-6);  // 9 unknown cells
  EXPECT_GT(airNodes(closed), 5);
  EXPECT_EQ(closed.path.back().mode, MobilityMode::Aerial);
}

TEST(AStarTerrain, ParamsAndLayer) {
  AStarParams p;
  p.difficult_cost_factor = 0.5;
  EXPECT_THROW(p.validate(), ConfigError);
  p = {};
  p.unknown_terrain_cost_factor = std::nan("");
  EXPECT_THROW(p.validate(), ConfigError);
  EXPECT_THROW(TraversabilityLayer(Vec2::Zero(), 0.0, {2, 2}), ConfigError);
  EXPECT_THROW(TraversabilityLayer(Vec2::Zero(), 0.1, {0, 2}), ConfigError);
  TraversabilityLayer layer(Vec2(-1.0, 2.0), 0.5, {4, 2});
  EXPECT_EQ(layer.size(), 8U);
  EXPECT_EQ(layer.count(Traversability::Unknown), 8U);
  EXPECT_EQ(*layer.find({-0.9, 2.1}), Index2(0, 0));
  EXPECT_EQ(*layer.find({0.99, 2.99}), Index2(3, 1));
  EXPECT_FALSE(layer.find({1.0, 2.5}).has_value());
  EXPECT_FALSE(layer.find({std::nan(""), 2.5}).has_value());
  layer.set({1, 1}, Traversability::Difficult);
  EXPECT_EQ(layer.atPoint({-0.25, 2.75}), Traversability::Difficult);
  EXPECT_EQ(layer.atPoint({50.0, 0.0}), Traversability::Unknown);
  EXPECT_TRUE(layer.center({1, 1}).isApprox(Vec2(-0.25, 2.75)));
  layer.fillBox({-1.0, 2.0}, {0.0, 3.0}, Traversability::Easy);
  EXPECT_EQ(layer.count(Traversability::Easy), 4U);
  EXPECT_EQ(toString(Traversability::Untraversable), "untraversable");
  // A ground node over untraversable terrain does not exist: infinite cost.
  EXPECT_TRUE(std::isinf(nodeCostPerMetre(AStarParams{}, Occupancy::Free, NodeClass::Ground,
                                          Traversability::Untraversable)));
  EXPECT_DOUBLE_EQ(nodeCostPerMetre(AStarParams{}, Occupancy::Free, NodeClass::Ground,
                                    Traversability::Difficult),
                   3.0);
}

}  // namespace
}  // namespace burrow
