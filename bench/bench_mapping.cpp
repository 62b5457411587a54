// Benchmarks of burrow::mapping (thesis §3.3.3-3.3.4, §7.4.1, appendix "A* Path Planning
// Algorithm"): scan insertion into the local map, grid export, and the mid-level A* against the
// appendix's O(N^2) algorithm. Figures and the command are in docs/mapping.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "burrow/mapping/astar.hpp"
#include "burrow/mapping/local_map.hpp"

namespace {

using burrow::AStarParams;
using burrow::AStarPlanner;
using burrow::Index3;
using burrow::LocalMap;
using burrow::LocalMapParams;
using burrow::Occupancy;
using burrow::PathResult;
using burrow::Vec3;
using burrow::Vec3f;
using burrow::VoxelGrid3;

// A VLP-16-like scan (16 rings from -15 to +15 deg, 1800 azimuths = 28,800 points) of a tunnel
// 4 m wide and 3 m high along x, closed 15 m ahead and behind; the sensor 1 m above the floor.
std::vector<Vec3f> tunnelScan(const Vec3& origin) {
  std::vector<Vec3f> points;
  points.reserve(16 * 1800);
  for (int ring = 0; ring < 16; ++ring) {
    const double el = (-15.0 + 2.0 * ring) * std::numbers::pi / 180.0;
    for (int a = 0; a < 1800; ++a) {
      const double az = 0.2 * a * std::numbers::pi / 180.0;
      const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double t = std::numeric_limits<double>::infinity();
      auto hit = [&](double component, double lo, double hi) {
        if (component > 1e-12) {
          t = std::min(t, hi / component);
        } else if (component < -1e-12) {
          t = std::min(t, lo / component);
        }
      };
      hit(dir.x(), -15.0, 15.0);
      hit(dir.y(), -2.0, 2.0);
      hit(dir.z(), -1.0, 2.0);
      points.push_back((origin + t * dir).cast<float>());
    }
  }
  return points;
}

// Arg 0: resolution [cm]; arg 1: discretize. Steady state: the map already holds the tunnel.
void BM_InsertScan(benchmark::State& state) {
  LocalMapParams params;
  params.resolution_m = 0.01 * static_cast<double>(state.range(0));
  params.discretize = state.range(1) != 0;
  LocalMap map(params);
  const auto scan = tunnelScan(Vec3::Zero());
  map.insertScan(scan, Vec3::Zero());
  for (auto _ : state) {
    const auto stats = map.insertScan(scan, Vec3::Zero());
    benchmark::DoNotOptimize(stats);
  }
  state.counters["points"] = static_cast<double>(scan.size());
  state.counters["leaves"] = static_cast<double>(map.numLeafNodes());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scan.size()));
}
BENCHMARK(BM_InsertScan)
    ->ArgNames({"res_cm", "discretize"})
    ->Args({10, 1})
    ->Args({10, 0})
    ->Args({20, 1})
    ->Args({20, 0})
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

// Dense 200 x 200 x 40 export at 0.2 m (what the mid-level planner reads each cycle).
void BM_ExportGrid(benchmark::State& state) {
  LocalMap map;
  for (int k = 0; k < 10; ++k) {
    const Vec3 origin(0.5 * k, 0.0, 0.0);
    map.insertScan(tunnelScan(origin), origin);
  }
  VoxelGrid3 grid;
  for (auto _ : state) {
    map.exportGrid(Vec3(2.5, 0.0, 0.0), Index3(200, 200, 40), grid);
    benchmark::DoNotOptimize(grid.cells().data());
  }
  state.counters["occupied"] = static_cast<double>(grid.count(Occupancy::Occupied));
}
BENCHMARK(BM_ExportGrid)->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

// A three-leg tunnel (rock everywhere else) with seeded boxes on the floor, a full-width barrier
// in the middle leg that has to be flown over, and seeded unknown cells. Widths in cells.
// Z: start and goal at opposite corners (the heuristic is fair); U: the tunnel turns back, so
// the straight-line heuristic points through the rock (the worst case for A*).
enum class Shape { Z, U };
struct World {
  VoxelGrid3 grid;
  Vec3 start;
  Vec3 goal;
};

World tunnelWorld(Shape shape, const Index3& dims, double res, int width, int height, int boxes,
                  std::uint64_t seed) {
  World w{VoxelGrid3(Vec3::Zero(), res, dims, Occupancy::Occupied), Vec3::Zero(), Vec3::Zero()};
  VoxelGrid3& g = w.grid;
  const int m = 1;  // rock margin
  auto carve = [&](int x0, int x1, int y0, int y1) {
    for (int z = 1; z <= height && z < dims.z() - 1; ++z) {
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          g.set({x, y, z}, Occupancy::Free);
        }
      }
    }
  };
  const int bx = shape == Shape::U ? dims.x() - m - width : (dims.x() - width) / 2;
  carve(m, bx + width, m, m + width);      // leg A along x
  carve(bx, bx + width, m, dims.y() - m);  // leg B along y
  if (shape == Shape::U) {
    carve(m, bx + width, dims.y() - m - width, dims.y() - m);  // leg C back along x
  } else {
    carve(bx, dims.x() - m, dims.y() - m - width, dims.y() - m);  // leg C on along x
  }
  std::mt19937_64 rng(seed);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const int max_side = std::max(1, width / 4);
  for (int b = 0; b < boxes; ++b) {
    const int sx = uniform(1, max_side);
    const int sy = uniform(1, max_side);
    const int sz = uniform(1, height / 2);
    const int x = uniform(m, dims.x() - m - sx);
    const int y = uniform(m, dims.y() - m - sy);
    for (int z = 1; z <= sz; ++z) {
      for (int j = y; j < y + sy; ++j) {
        for (int i = x; i < x + sx; ++i) {
          if (g.at({i, j, z}) == Occupancy::Free) {
            g.set({i, j, z}, Occupancy::Occupied);
          }
        }
      }
    }
  }
  const int by = dims.y() / 2;  // the barrier across leg B, 40 % of the tunnel height
  for (int z = 1; z <= std::max(1, 2 * height / 5); ++z) {
    for (int x = bx; x < bx + width; ++x) {
      g.set({x, by, z}, Occupancy::Occupied);
      g.set({x, by + 1, z}, Occupancy::Occupied);
    }
  }
  std::bernoulli_distribution unknown(0.02);
  for (auto& cell : g.cells()) {
    if (cell == Occupancy::Free && unknown(rng)) {
      cell = Occupancy::Unknown;
    }
  }
  const int mid = m + width / 2;
  w.start = g.center({m + 1, mid, 1});
  const int goal_x = shape == Shape::U ? m + 1 : dims.x() - m - 2;
  w.goal = g.center({goal_x, dims.y() - m - width / 2 - 1, 1});
  g.set(g.cellOf(w.start), Occupancy::Free);
  g.set(g.cellOf(w.goal), Occupancy::Free);
  return w;
}

const World& bigWorld(Shape shape) {
  static const World z = tunnelWorld(Shape::Z, Index3(200, 200, 40), 0.2, 20, 15, 120, 42);
  static const World u = tunnelWorld(Shape::U, Index3(200, 200, 40), 0.2, 20, 15, 120, 42);
  return shape == Shape::Z ? z : u;
}

const World& smallWorld() {
  static const World w = tunnelWorld(Shape::U, Index3(30, 30, 10), 0.2, 6, 6, 8, 7);
  return w;
}

void report(benchmark::State& state, const PathResult& r) {
  state.counters["found"] = r.found() ? 1.0 : 0.0;
  state.counters["expansions"] = static_cast<double>(r.expansions);
  state.counters["cost"] = r.cost;
  int air = 0;
  for (const auto& node : r.path) {
    air += node.mode == burrow::MobilityMode::Aerial ? 1 : 0;
  }
  state.counters["path_nodes"] = static_cast<double>(r.path.size());
  state.counters["air_nodes"] = air;
}

// The mid-level planner as used on the vehicle: one AStarPlanner reused every cycle.
// Arg: 0 = Z tunnel (typical), 1 = U tunnel (worst case).
void BM_AStar(benchmark::State& state) {
  const World& w = bigWorld(state.range(0) == 0 ? Shape::Z : Shape::U);
  AStarPlanner planner;
  PathResult r = planner.plan(w.grid, w.start, w.goal);
  for (auto _ : state) {
    r = planner.plan(w.grid, w.start, w.goal);
    benchmark::DoNotOptimize(r.cost);
  }
  report(state, r);
}
BENCHMARK(BM_AStar)
    ->ArgName("u_turn")
    ->Arg(0)
    ->Arg(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

// One-shot planPath on the Z tunnel: includes allocating and initialising the scratch memory.
void BM_AStarCold(benchmark::State& state) {
  const World& w = bigWorld(Shape::Z);
  PathResult r;
  for (auto _ : state) {
    r = burrow::planPath(w.grid, w.start, w.goal);
    benchmark::DoNotOptimize(r.cost);
  }
  report(state, r);
}
BENCHMARK(BM_AStarCold)->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

// A terrain layer over the whole big map at 0.1 m (400 x 400 cells): easy, with seeded discs of
// difficult (r 0.5-1.5 m) and untraversable (r 0.3-1 m) terrain. Arg 0: all easy (the cost of the
// column lookup alone), 1: with the patches.
const burrow::TraversabilityLayer& terrainLayer(bool patches) {
  static const auto make = [](bool with) {
    burrow::TraversabilityLayer layer(burrow::Vec2::Zero(), 0.1, {400, 400},
                                      burrow::Traversability::Easy);
    if (!with) {
      return layer;
    }
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 120; ++k) {
      const bool rock = k % 3 == 0;
      const burrow::Vec2 c(40.0 * u(rng), 40.0 * u(rng));
      const double r = rock ? 0.3 + 0.7 * u(rng) : 0.5 + 1.0 * u(rng);
      for (int j = 0; j < 400; ++j) {
        for (int i = 0; i < 400; ++i) {
          if ((layer.center({i, j}) - c).norm() <= r) {
            layer.set({i, j}, rock ? burrow::Traversability::Untraversable
                                   : burrow::Traversability::Difficult);
          }
        }
      }
    }
    return layer;
  };
  static const burrow::TraversabilityLayer easy = make(false);
  static const burrow::TraversabilityLayer rough = make(true);
  return patches ? rough : easy;
}

void BM_AStarTerrain(benchmark::State& state) {
  const World& w = bigWorld(Shape::Z);
  const auto& layer = terrainLayer(state.range(0) != 0);
  AStarPlanner planner;
  PathResult r = planner.plan(w.grid, layer, w.start, w.goal);
  for (auto _ : state) {
    r = planner.plan(w.grid, layer, w.start, w.goal);
    benchmark::DoNotOptimize(r.cost);
  }
  report(state, r);
}
BENCHMARK(BM_AStarTerrain)
    ->ArgName("patches")
    ->Arg(0)
    ->Arg(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

void BM_AStar_Small(benchmark::State& state) {
  const World& w = smallWorld();
  AStarPlanner planner;
  PathResult r;
  for (auto _ : state) {
    r = planner.plan(w.grid, w.start, w.goal);
    benchmark::DoNotOptimize(r.cost);
  }
  report(state, r);
}
BENCHMARK(BM_AStar_Small)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

void BM_AStarAppendix_Small(benchmark::State& state) {
  const World& w = smallWorld();
  PathResult r;
  for (auto _ : state) {
    r = burrow::planPathAppendix(w.grid, w.start, w.goal);
    benchmark::DoNotOptimize(r.cost);
  }
  report(state, r);
}
BENCHMARK(BM_AStarAppendix_Small)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
