#include "burrow/mapping/astar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <tuple>

#include "burrow/core/error.hpp"

namespace burrow {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Free grid with an occupied floor layer (z = 0).
VoxelGrid3 floorGrid(const Index3& dims, double res) {
  VoxelGrid3 grid(Vec3::Zero(), res, dims, Occupancy::Free);
  for (int y = 0; y < dims.y(); ++y) {
    for (int x = 0; x < dims.x(); ++x) {
      grid.set({x, y, 0}, Occupancy::Occupied);
    }
  }
  return grid;
}

// Unit-resolution parameters: no clearance, a node rests on the cell right below.
AStarParams unitParams() {
  AStarParams p;
  p.clearance_m = 0.0;
  p.body_height_m = 0.0;
  p.wheel_height_m = 0.5;
  p.unknown_policy = UnknownPolicy::Occupied;
  return p;
}

Vec3 centre(const VoxelGrid3& grid, int x, int y, int z) { return grid.center({x, y, z}); }

// Independent oracle: textbook Dijkstra over the same node classes and costs.
struct DijkstraResult {
  bool reached{false};
  double cost{kInf};
};

DijkstraResult dijkstra(const VoxelGrid3& grid, const AStarParams& params, const Index3& start,
                        const Index3& goal) {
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
      return {true, d};
    }
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Index3 v = c + Index3(dx, dy, dz);
          if ((dx == 0 && dy == 0 && dz == 0) || !grid.contains(v)) {
            continue;
          }
          const NodeClass cls = classifyNode(grid, params, v);
          if (cls == NodeClass::Blocked) {
            continue;
          }
          const double step = std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)) *
                              grid.resolution() * nodeCostPerMetre(params, grid.at(v), cls);
          const std::size_t vi = grid.linear(v);
          if (d + step < dist[vi]) {
            dist[vi] = d + step;
            open.emplace(dist[vi], vi);
          }
        }
      }
    }
  }
  return {};
}

// Path invariants: 26-connected steps, traversable nodes, modes and cost consistent.
void expectValidPath(const VoxelGrid3& grid, const AStarParams& params, const PathResult& r,
                     const Vec3& start, const Vec3& goal) {
  ASSERT_TRUE(r.found());
  ASSERT_FALSE(r.path.empty());
  EXPECT_EQ(r.path.front().cell, grid.cellOf(start));
  EXPECT_EQ(r.path.back().cell, grid.cellOf(goal));
  double cost = 0.0;
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    const PathNode& node = r.path[i];
    EXPECT_TRUE(node.position.isApprox(grid.center(node.cell)));
    if (i == 0) {
      continue;
    }
    const Index3 d = node.cell - r.path[i - 1].cell;
    ASSERT_LE(d.cwiseAbs().maxCoeff(), 1) << "step " << i;
    ASSERT_GT(d.cwiseAbs().maxCoeff(), 0) << "step " << i;
    const NodeClass cls = classifyNode(grid, params, node.cell);
    ASSERT_NE(cls, NodeClass::Blocked) << "step " << i;
    EXPECT_EQ(node.mode, cls == NodeClass::Air ? MobilityMode::Aerial : MobilityMode::Ground);
    cost += d.cast<double>().norm() * grid.resolution() *
            nodeCostPerMetre(params, grid.at(node.cell), cls);
  }
  EXPECT_NEAR(cost, r.cost, 1e-9 * (1.0 + cost));
}

// --- property test against the appendix algorithm and Dijkstra ------------------------------

struct RandomCase {
  std::uint64_t seed;
  UnknownPolicy policy;
  double air_factor;
  double clearance_m;
};

class AStarOracle : public ::testing::TestWithParam<RandomCase> {};

TEST_P(AStarOracle, CostEqualsAppendixAndDijkstra) {
  const RandomCase rc = GetParam();
  std::mt19937_64 rng(rc.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  AStarParams params;
  params.unknown_policy = rc.policy;
  params.air_cost_factor = rc.air_factor;
  params.clearance_m = rc.clearance_m;
  params.body_height_m = 0.2;
  params.wheel_height_m = 0.2;
  const double res = 0.2;
  int found = 0;
  int runs = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Index3 dims(6 + static_cast<int>(rng() % 7), 5 + static_cast<int>(rng() % 6),
                      3 + static_cast<int>(rng() % 4));
    VoxelGrid3 grid = floorGrid(dims, res);
    const double p_occ = 0.05 + 0.25 * u(rng);
    const double p_unknown = 0.15 * u(rng);
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const Index3 c = grid.unlinear(i);
      if (c.z() == 0) {
        continue;
      }
      const double r = u(rng);
      if (r < p_occ) {
        grid.set(c, Occupancy::Occupied);
      } else if (r < p_occ + p_unknown) {
        grid.set(c, Occupancy::Unknown);
      }
    }
    for (int query = 0; query < 4; ++query) {
      auto pick = [&] {
        const Index3 c(static_cast<int>(rng() % dims.x()), static_cast<int>(rng() % dims.y()),
                       1 + static_cast<int>(rng() % (dims.z() - 1)));
        return c;
      };
      const Index3 s = pick();
      const Index3 g = pick();
      const Vec3 start = grid.center(s);
      const Vec3 goal = grid.center(g);
      const PathResult fast = planPath(grid, start, goal, params);
      const PathResult ref = planPathAppendix(grid, start, goal, params);
      ++runs;
      ASSERT_EQ(fast.status, ref.status) << "trial " << trial << " query " << query;
      if (fast.status == PathStatus::StartBlocked || fast.status == PathStatus::GoalBlocked) {
        continue;
      }
      const DijkstraResult dj = dijkstra(grid, params, s, g);
      ASSERT_EQ(fast.found(), dj.reached) << "trial " << trial << " query " << query;
      if (!fast.found()) {
        EXPECT_EQ(fast.status, PathStatus::NoPath);
        EXPECT_TRUE(fast.path.empty());
        continue;
      }
      ++found;
      // The heap A* searches in float (re-summed in double): equal up to float rounding.
      EXPECT_NEAR(fast.cost, dj.cost, 1e-6 * (1.0 + dj.cost));
      EXPECT_NEAR(ref.cost, dj.cost, 1e-9 * (1.0 + dj.cost));
      EXPECT_LE(fast.expansions, grid.size());
      expectValidPath(grid, params, fast, start, goal);
      expectValidPath(grid, params, ref, start, goal);
    }
  }
  EXPECT_EQ(runs, 48);
  EXPECT_GT(found, 0) << "the generator should produce reachable queries";
}

INSTANTIATE_TEST_SUITE_P(Seeds, AStarOracle,
                         ::testing::Values(RandomCase{1, UnknownPolicy::Occupied, 5.0, 0.0},
                                           RandomCase{2, UnknownPolicy::Free, 5.0, 0.0},
                                           RandomCase{3, UnknownPolicy::Penalised, 5.0, 0.0},
                                           RandomCase{4, UnknownPolicy::Occupied, 5.0, 0.2},
                                           RandomCase{5, UnknownPolicy::Penalised, 2.5, 0.2},
                                           RandomCase{6, UnknownPolicy::Free, 1.0, 0.2},
                                           RandomCase{7, UnknownPolicy::Penalised, 5.0, 0.3},
                                           RandomCase{8, UnknownPolicy::Occupied, 12.0, 0.0}));

// --- node classification ----------------------------------------------------------------------

TEST(ClassifyNode, GroundAirBlocked) {
  VoxelGrid3 grid = floorGrid({10, 10, 6}, 0.2);
  AStarParams p;
  p.clearance_m = 0.2;
  p.body_height_m = 0.2;
  p.wheel_height_m = 0.2;
  EXPECT_EQ(classifyNode(grid, p, {5, 5, 0}), NodeClass::Blocked);  // the floor itself
  EXPECT_EQ(classifyNode(grid, p, {5, 5, 1}), NodeClass::Ground);   // resting on the floor
  EXPECT_EQ(classifyNode(grid, p, {5, 5, 2}), NodeClass::Air);      // 0.3 m above the floor
  EXPECT_EQ(classifyNode(grid, p, {5, 5, 6}), NodeClass::Blocked);  // outside
  grid.set({6, 5, 1}, Occupancy::Occupied);                         // an obstacle next to it
  EXPECT_EQ(classifyNode(grid, p, {5, 5, 1}), NodeClass::Blocked);
  EXPECT_EQ(classifyNode(grid, p, {4, 5, 1}), NodeClass::Ground);   // 0.4 m away: clear
  EXPECT_EQ(classifyNode(grid, p, {5, 6, 1}), NodeClass::Ground);   // diagonal 0.28 m: clear
  grid.set({2, 2, 3}, Occupancy::Occupied);                         // a ceiling cell
  EXPECT_EQ(classifyNode(grid, p, {2, 2, 2}), NodeClass::Blocked);  // within the body height
  EXPECT_EQ(classifyNode(grid, p, {2, 2, 1}), NodeClass::Ground);   // 0.4 m below: clear
  EXPECT_EQ(classifyNode(grid, p, {2, 2, 4}), NodeClass::Ground);   // resting on top of it
}

TEST(ClassifyNode, WheelHeightSpansCellsAtFineResolution) {
  const VoxelGrid3 grid = floorGrid({6, 6, 6}, 0.1);
  AStarParams p;
  p.wheel_height_m = 0.2;
  EXPECT_EQ(classifyNode(grid, p, {3, 3, 1}), NodeClass::Ground);  // 0.05 m above the floor
  EXPECT_EQ(classifyNode(grid, p, {3, 3, 2}), NodeClass::Ground);  // 0.15 m
  EXPECT_EQ(classifyNode(grid, p, {3, 3, 3}), NodeClass::Air);     // 0.25 m
}

TEST(ClassifyNode, UnknownPolicy) {
  VoxelGrid3 grid = floorGrid({5, 5, 4}, 0.2);
  grid.set({2, 2, 1}, Occupancy::Unknown);
  AStarParams p;
  p.unknown_policy = UnknownPolicy::Occupied;
  EXPECT_EQ(classifyNode(grid, p, {2, 2, 1}), NodeClass::Blocked);
  EXPECT_EQ(classifyNode(grid, p, {1, 2, 1}), NodeClass::Ground) << "unknown does not inflate";
  p.unknown_policy = UnknownPolicy::Free;
  EXPECT_EQ(classifyNode(grid, p, {2, 2, 1}), NodeClass::Ground);
  EXPECT_DOUBLE_EQ(nodeCostPerMetre(p, Occupancy::Unknown, NodeClass::Ground), 1.0);
  p.unknown_policy = UnknownPolicy::Penalised;
  p.unknown_cost_factor = 3.0;
  EXPECT_DOUBLE_EQ(nodeCostPerMetre(p, Occupancy::Unknown, NodeClass::Ground), 3.0);
  EXPECT_DOUBLE_EQ(nodeCostPerMetre(p, Occupancy::Unknown, NodeClass::Air), 15.0);
  EXPECT_DOUBLE_EQ(nodeCostPerMetre(p, Occupancy::Free, NodeClass::Air), 5.0);
}

TEST(ClassifyNode, UnknownGroundSwitch) {
  VoxelGrid3 grid = floorGrid({5, 5, 4}, 0.2);
  grid.set({2, 2, 1}, Occupancy::Unknown);
  AStarParams p;
  p.unknown_policy = UnknownPolicy::Penalised;
  EXPECT_EQ(classifyNode(grid, p, {2, 2, 1}), NodeClass::Ground);
  p.unknown_ground = false;
  EXPECT_EQ(classifyNode(grid, p, {2, 2, 1}), NodeClass::Air) << "never observed: not a road";
  EXPECT_EQ(classifyNode(grid, p, {1, 2, 1}), NodeClass::Ground) << "observed free: still ground";
  // The planner and the appendix oracle agree with the switch off.
  const Vec3 a = grid.center({0, 2, 1});
  const Vec3 b = grid.center({4, 2, 1});
  const PathResult fast = planPath(grid, a, b, p);
  const PathResult slow = planPathAppendix(grid, a, b, p);
  ASSERT_TRUE(fast.found());
  ASSERT_TRUE(slow.found());
  EXPECT_NEAR(fast.cost, slow.cost, 1e-4 * slow.cost);
}

// --- simple paths and statuses ------------------------------------------------------------------

TEST(AStar, StraightGroundPath) {
  const VoxelGrid3 grid = floorGrid({30, 7, 6}, 0.2);
  const Vec3 start = centre(grid, 2, 3, 1);
  const Vec3 goal = centre(grid, 27, 3, 1);
  const PathResult r = planPath(grid, start, goal);
  ASSERT_EQ(r.status, PathStatus::Found);
  EXPECT_NEAR(r.cost, 25 * 0.2, 1e-9);
  EXPECT_EQ(r.path.size(), 26U);
  for (const auto& node : r.path) {
    EXPECT_EQ(node.mode, MobilityMode::Ground);
  }
  expectValidPath(grid, AStarParams{}, r, start, goal);
}

TEST(AStar, StatusesForBadEndpoints) {
  VoxelGrid3 grid = floorGrid({10, 10, 5}, 0.2);
  grid.set({5, 5, 1}, Occupancy::Occupied);
  const Vec3 ok = centre(grid, 1, 1, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  using PlanFn = PathResult (*)(const VoxelGrid3&, const Vec3&, const Vec3&, const AStarParams&);
  for (const PlanFn fn : {static_cast<PlanFn>(planPath), static_cast<PlanFn>(planPathAppendix)}) {
    EXPECT_EQ(fn(grid, Vec3(-1, 0, 0), ok, {}).status, PathStatus::StartOutsideMap);
    EXPECT_EQ(fn(grid, Vec3(nan, 0, 0), ok, {}).status, PathStatus::StartOutsideMap);
    EXPECT_EQ(fn(grid, ok, Vec3(0.5, 0.5, 9.0), {}).status, PathStatus::GoalOutsideMap);
    EXPECT_EQ(fn(grid, centre(grid, 5, 5, 1), ok, {}).status, PathStatus::StartBlocked);
    EXPECT_EQ(fn(grid, centre(grid, 3, 3, 0), ok, {}).status, PathStatus::StartBlocked);
    EXPECT_EQ(fn(grid, ok, centre(grid, 5, 5, 1), {}).status, PathStatus::GoalBlocked);
    EXPECT_EQ(fn(grid, ok, centre(grid, 6, 5, 1), {}).status, PathStatus::GoalBlocked)
        << "within the clearance";
    const PathResult same = fn(grid, ok, ok, {});
    ASSERT_EQ(same.status, PathStatus::Found);
    EXPECT_EQ(same.path.size(), 1U);
    EXPECT_EQ(same.cost, 0.0);
  }
}

TEST(AStar, StartInsideInflationMayLeave) {
  VoxelGrid3 grid = floorGrid({10, 10, 5}, 0.2);
  grid.set({5, 5, 1}, Occupancy::Occupied);
  const PathResult r = planPath(grid, centre(grid, 4, 5, 1), centre(grid, 1, 5, 1));
  ASSERT_EQ(r.status, PathStatus::Found);
  EXPECT_EQ(r.path.front().mode, MobilityMode::Ground);
}

TEST(AStar, NoPathWhenGoalIsEnclosed) {
  VoxelGrid3 grid = floorGrid({12, 12, 5}, 1.0);
  // A closed box of walls around the goal, floor to the top of the grid.
  for (int z = 1; z < 5; ++z) {
    for (int i = 6; i <= 10; ++i) {
      grid.set({i, 6, z}, Occupancy::Occupied);
      grid.set({i, 10, z}, Occupancy::Occupied);
      grid.set({6, i, z}, Occupancy::Occupied);
      grid.set({10, i, z}, Occupancy::Occupied);
    }
  }
  const AStarParams p = unitParams();
  const PathResult r = planPath(grid, centre(grid, 1, 1, 1), centre(grid, 8, 8, 1), p);
  EXPECT_EQ(r.status, PathStatus::NoPath);
  EXPECT_TRUE(r.path.empty());
  EXPECT_GT(r.expansions, 0U);
  EXPECT_EQ(planPathAppendix(grid, centre(grid, 1, 1, 1), centre(grid, 8, 8, 1), p).status,
            PathStatus::NoPath);
}

TEST(AStar, ExpansionLimit) {
  const VoxelGrid3 grid = floorGrid({30, 7, 6}, 0.2);
  AStarParams p;
  p.max_expansions = 3;
  const PathResult r = planPath(grid, centre(grid, 2, 3, 1), centre(grid, 27, 3, 1), p);
  EXPECT_EQ(r.status, PathStatus::ExpansionLimit);
  EXPECT_EQ(r.expansions, 3U);
  EXPECT_TRUE(r.path.empty());
}

TEST(AStar, PlannerReuseMatchesFreshPlanner) {
  AStarPlanner planner;
  VoxelGrid3 a = floorGrid({20, 10, 6}, 0.2);
  VoxelGrid3 b = floorGrid({8, 30, 4}, 0.2);
  a.fillBox({1.0, 0.0, 0.2}, {1.2, 1.4, 1.2}, Occupancy::Occupied);
  for (int round = 0; round < 3; ++round) {
    for (const VoxelGrid3* g : {&a, &b}) {
      const Vec3 s = g->center({1, 1, 1});
      const Vec3 e = g->center(g->dims() - Index3(2, 2, 3));
      const PathResult reused = planner.plan(*g, s, e);
      const PathResult fresh = planPath(*g, s, e);
      ASSERT_EQ(reused.status, fresh.status);
      EXPECT_DOUBLE_EQ(reused.cost, fresh.cost);
      EXPECT_EQ(reused.path.size(), fresh.path.size());
    }
  }
}

// --- clearance ----------------------------------------------------------------------------------

TEST(AStar, KeepsClearanceFromObstacles) {
  // Corridor 9 cells wide with a pillar in the middle of it, floor to the top of the grid.
  VoxelGrid3 grid = floorGrid({30, 9, 6}, 0.2);
  grid.fillBox({2.8, 0.0, 0.2}, {3.2, 1.0, 1.2}, Occupancy::Occupied);
  AStarParams p;
  p.clearance_m = 0.4;
  const Vec3 start = centre(grid, 1, 4, 1);
  const Vec3 goal = centre(grid, 28, 4, 1);
  const PathResult r = planPath(grid, start, goal, p);
  expectValidPath(grid, p, r, start, goal);
  for (const auto& node : r.path) {
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const Index3 c = grid.unlinear(i);
      if (grid.at(c) == Occupancy::Occupied && c.z() == node.cell.z()) {
        EXPECT_GT((grid.center(c) - node.position).head<2>().norm(), 0.4 + 1e-9);
      }
    }
  }
}

TEST(AStar, ClearanceClosesANarrowGap) {
  // A full-height wall across the corridor with a one-cell gap.
  VoxelGrid3 grid = floorGrid({12, 9, 4}, 1.0);
  for (int z = 1; z < 4; ++z) {
    for (int y = 0; y < 9; ++y) {
      if (y != 4) {
        grid.set({6, y, z}, Occupancy::Occupied);
      }
    }
  }
  AStarParams p = unitParams();
  const Vec3 s = centre(grid, 1, 4, 1);
  const Vec3 g = centre(grid, 10, 4, 1);
  EXPECT_EQ(planPath(grid, s, g, p).status, PathStatus::Found);
  p.clearance_m = 1.0;
  EXPECT_EQ(planPath(grid, s, g, p).status, PathStatus::NoPath);
  EXPECT_EQ(planPathAppendix(grid, s, g, p).status, PathStatus::NoPath);
}

// --- hybrid: roll around or fly over -------------------------------------------------------------

// Tunnel along x with a barrier of height 3 at x = 10 leaving a gap at the far side y = width-1.
VoxelGrid3 barrierTunnel(int width) {
  VoxelGrid3 grid = floorGrid({21, width, 8}, 1.0);
  for (int z = 1; z <= 3; ++z) {
    for (int y = 0; y < width - 1; ++y) {
      grid.set({10, y, z}, Occupancy::Occupied);
    }
  }
  return grid;
}

bool flies(const PathResult& r) {
  for (const auto& node : r.path) {
    if (node.mode == MobilityMode::Aerial) {
      return true;
    }
  }
  return false;
}

TEST(HybridPlanning, RollsAroundWhenTheDetourIsCheap) {
  const VoxelGrid3 grid = barrierTunnel(4);
  const AStarParams p = unitParams();
  const Vec3 s = centre(grid, 2, 1, 1);
  const Vec3 g = centre(grid, 18, 1, 1);
  const PathResult r = planPath(grid, s, g, p);
  expectValidPath(grid, p, r, s, g);
  EXPECT_FALSE(flies(r));
  EXPECT_GT(r.cost, 16.0);  // longer than the straight line
  EXPECT_NEAR(r.cost, planPathAppendix(grid, s, g, p).cost, 1e-6 * r.cost);
}

TEST(HybridPlanning, FliesOverWhenTheDetourIsLong) {
  const VoxelGrid3 grid = barrierTunnel(30);
  const AStarParams p = unitParams();
  const Vec3 s = centre(grid, 2, 1, 1);
  const Vec3 g = centre(grid, 18, 1, 1);
  const PathResult r = planPath(grid, s, g, p);
  expectValidPath(grid, p, r, s, g);
  EXPECT_TRUE(flies(r));
  EXPECT_EQ(r.path.front().mode, MobilityMode::Ground);
  EXPECT_EQ(r.path.back().mode, MobilityMode::Ground) << "lands after the barrier";
  // Every path crosses x = 10 above the barrier (z >= 4) since the gap is far away.
  for (const auto& node : r.path) {
    if (node.cell.x() == 10) {
      EXPECT_GE(node.cell.z(), 4);
    }
  }
}

TEST(HybridPlanning, AirCostFactorDecides) {
  // Same map: flying is cheaper at factor 5, the ground detour at factor 20.
  const VoxelGrid3 grid = barrierTunnel(30);
  AStarParams p = unitParams();
  const Vec3 s = centre(grid, 2, 1, 1);
  const Vec3 g = centre(grid, 18, 1, 1);
  p.air_cost_factor = 20.0;
  const PathResult ground = planPath(grid, s, g, p);
  expectValidPath(grid, p, ground, s, g);
  EXPECT_FALSE(flies(ground));
  // The ground-only detour costs its length; the flight costs more at this factor.
  p.air_cost_factor = 5.0;
  const PathResult air = planPath(grid, s, g, p);
  EXPECT_TRUE(flies(air));
  EXPECT_LT(air.cost, ground.cost);
}

TEST(HybridPlanning, FliesWhenThereIsNoGroundRoute) {
  VoxelGrid3 grid = floorGrid({21, 5, 8}, 1.0);
  for (int z = 1; z <= 3; ++z) {
    for (int y = 0; y < 5; ++y) {
      grid.set({10, y, z}, Occupancy::Occupied);
    }
  }
  AStarParams p = unitParams();
  p.air_cost_factor = 100.0;
  const PathResult r = planPath(grid, centre(grid, 2, 2, 1), centre(grid, 18, 2, 1), p);
  ASSERT_TRUE(r.found());
  EXPECT_TRUE(flies(r));
}

// --- unknown space ------------------------------------------------------------------------------

TEST(UnknownSpace, PoliciesTradeDistanceForKnowledge) {
  // The straight route crosses an unknown block; a known route goes around it.
  VoxelGrid3 grid = floorGrid({24, 15, 3}, 1.0);
  grid.fillBox({8.0, 0.0, 1.0}, {15.9, 10.9, 2.9}, Occupancy::Unknown);
  AStarParams p = unitParams();
  p.air_cost_factor = 100.0;
  const Vec3 s = centre(grid, 2, 3, 1);
  const Vec3 g = centre(grid, 21, 3, 1);
  auto crossesUnknown = [&](const PathResult& r) {
    for (const auto& node : r.path) {
      if (grid.at(node.cell) == Occupancy::Unknown) {
        return true;
      }
    }
    return false;
  };
  p.unknown_policy = UnknownPolicy::Occupied;
  const PathResult occ = planPath(grid, s, g, p);
  expectValidPath(grid, p, occ, s, g);
  EXPECT_FALSE(crossesUnknown(occ));
  p.unknown_policy = UnknownPolicy::Free;
  const PathResult free = planPath(grid, s, g, p);
  expectValidPath(grid, p, free, s, g);
  EXPECT_TRUE(crossesUnknown(free));
  EXPECT_NEAR(free.cost, 19.0, 1e-9);
  p.unknown_policy = UnknownPolicy::Penalised;
  p.unknown_cost_factor = 1.2;
  const PathResult cheap = planPath(grid, s, g, p);
  expectValidPath(grid, p, cheap, s, g);
  EXPECT_TRUE(crossesUnknown(cheap));
  p.unknown_cost_factor = 10.0;
  const PathResult dear = planPath(grid, s, g, p);
  expectValidPath(grid, p, dear, s, g);
  EXPECT_FALSE(crossesUnknown(dear));
  EXPECT_LE(free.cost, cheap.cost);
  EXPECT_LE(cheap.cost, dear.cost);
  EXPECT_NEAR(dear.cost, occ.cost, 1e-6 * occ.cost);
}

TEST(UnknownSpace, GoalInUnknown) {
  VoxelGrid3 grid = floorGrid({10, 5, 3}, 1.0);
  grid.set({8, 2, 1}, Occupancy::Unknown);
  AStarParams p = unitParams();
  p.unknown_policy = UnknownPolicy::Occupied;
  EXPECT_EQ(planPath(grid, centre(grid, 1, 2, 1), centre(grid, 8, 2, 1), p).status,
            PathStatus::GoalBlocked);
  p.unknown_policy = UnknownPolicy::Penalised;
  EXPECT_EQ(planPath(grid, centre(grid, 1, 2, 1), centre(grid, 8, 2, 1), p).status,
            PathStatus::Found);
}

// --- waypoint -----------------------------------------------------------------------------------

TEST(NextWaypoint, OneMetreAlongThePath) {
  const VoxelGrid3 grid = floorGrid({30, 7, 6}, 0.2);
  const Vec3 start = centre(grid, 2, 3, 1);
  const PathResult r = planPath(grid, start, centre(grid, 27, 3, 1));
  const auto wp = nextWaypoint(r);
  ASSERT_TRUE(wp.has_value());
  EXPECT_TRUE(wp->position.isApprox(start + Vec3(1.0, 0.0, 0.0), 1e-12));
  EXPECT_EQ(wp->mode, MobilityMode::Ground);
  const auto half = nextWaypoint(r, 0.5);
  ASSERT_TRUE(half.has_value());
  EXPECT_TRUE(half->position.isApprox(start + Vec3(0.5, 0.0, 0.0), 1e-12));
  const auto zero = nextWaypoint(r, 0.0);
  ASSERT_TRUE(zero.has_value());
  EXPECT_EQ(zero->cell, r.path.front().cell);
  const auto beyond = nextWaypoint(r, 100.0);
  ASSERT_TRUE(beyond.has_value());
  EXPECT_EQ(beyond->cell, r.path.back().cell);
  EXPECT_FALSE(nextWaypoint(PathResult{}).has_value());
}

TEST(NextWaypoint, DiagonalPathInterpolates) {
  const VoxelGrid3 grid = floorGrid({20, 20, 4}, 0.2);
  const Vec3 start = centre(grid, 1, 1, 1);
  const PathResult r = planPath(grid, start, centre(grid, 18, 18, 1));
  const auto wp = nextWaypoint(r, 1.0);
  ASSERT_TRUE(wp.has_value());
  EXPECT_NEAR((wp->position - start).norm(), 1.0, 1e-9);
}

TEST(NextWaypoint, CarriesTheModeOfTheNodeAhead) {
  VoxelGrid3 grid = floorGrid({21, 5, 8}, 1.0);
  for (int z = 1; z <= 3; ++z) {
    for (int y = 0; y < 5; ++y) {
      grid.set({10, y, z}, Occupancy::Occupied);
    }
  }
  const AStarParams p = unitParams();
  const PathResult r = planPath(grid, centre(grid, 6, 2, 1), centre(grid, 18, 2, 1), p);
  ASSERT_TRUE(r.found());
  // Half-way along every segment the waypoint has the mode of the node the segment enters.
  double along = 0.0;
  int aerial = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const double len = (r.path[i].position - r.path[i - 1].position).norm();
    const auto wp = nextWaypoint(r, along + 0.5 * len);
    ASSERT_TRUE(wp.has_value());
    EXPECT_EQ(wp->mode, r.path[i].mode) << "segment " << i;
    EXPECT_TRUE(wp->position.isApprox(0.5 * (r.path[i].position + r.path[i - 1].position)));
    aerial += wp->mode == MobilityMode::Aerial ? 1 : 0;
    along += len;
  }
  EXPECT_GT(aerial, 0);
}

// --- parameters ---------------------------------------------------------------------------------

TEST(AStarParams, ValidateRejectsBadValues) {
  EXPECT_NO_THROW(AStarParams{}.validate());
  auto bad = [](auto mutate) {
    AStarParams p;
    mutate(p);
    return p;
  };
  EXPECT_THROW(bad([](AStarParams& p) { p.ground_cost = 0.0; }).validate(), ConfigError);
  EXPECT_THROW(bad([](AStarParams& p) { p.air_cost_factor = 0.5; }).validate(), ConfigError);
  EXPECT_THROW(bad([](AStarParams& p) { p.clearance_m = -0.1; }).validate(), ConfigError);
  EXPECT_THROW(bad([](AStarParams& p) { p.unknown_cost_factor = 0.9; }).validate(), ConfigError);
  EXPECT_THROW(bad([](AStarParams& p) { p.wheel_height_m = kInf; }).validate(), ConfigError);
  EXPECT_THROW(AStarPlanner(bad([](AStarParams& p) { p.body_height_m = -1.0; })), ConfigError);
  EXPECT_EQ(parseUnknownPolicy("penalised"), UnknownPolicy::Penalised);
  EXPECT_EQ(parseUnknownPolicy("bogus"), std::nullopt);
  EXPECT_EQ(toString(PathStatus::GoalBlocked), "goal_blocked");
}

}  // namespace
}  // namespace burrow
