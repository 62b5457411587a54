// Benchmarks of the simulator hot paths: LIDAR ray casting and closest-point queries.
// Run: build/bin/bench_sim --benchmark_repetitions=5 (each benchmark already repeats 5 times and
// reports mean / median / stddev).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "burrow/sim/environments.hpp"
#include "burrow/sim/sensors.hpp"
#include "burrow/sim/world.hpp"

namespace {

using burrow::Transform3;
using burrow::Vec3;
using burrow::Vec3f;
using namespace burrow::sim;

const char* environmentName(int index) { return index == 0 ? "corridor_2" : "sinusoid_maze"; }

struct Scene {
  Environment env;
  World world;
  explicit Scene(const char* name, WorldOptions options = {})
      : env(makeBuiltinEnvironment(name, 1).value()), world(env.mesh, options) {}
};

const Scene& scene(int index) {
  static const Scene corridor("corridor_2");
  static const Scene maze("sinusoid_maze");
  return index == 0 ? corridor : maze;
}

Transform3 sensorPose(const Environment& env) {
  // 2 m ahead of the start, looking along the passage.
  Transform3 T = Transform3::Identity();
  const Vec3 ahead(std::cos(env.start_yaw_rad), std::sin(env.start_yaw_rad), 0.0);
  T.translation() = env.start_position + 2.0 * ahead;
  T.linear() = Eigen::AngleAxisd(env.start_yaw_rad, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

// 28,800 rays (VLP-16 pattern) through World::castRays, world-frame directions.
void BM_CastRaysScan(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  state.SetLabel(environmentName(static_cast<int>(state.range(0))));
  const Lidar lidar;
  const Vec3f origin = sensorPose(s.env).translation().cast<float>();
  const auto dirs = lidar.directions();
  std::vector<float> ranges(dirs.size());
  for (auto _ : state) {
    s.world.castRays(origin, dirs, 100.0F, ranges);
    benchmark::DoNotOptimize(ranges.data());
    benchmark::ClobberMemory();
  }
  const auto n = static_cast<double>(state.iterations() * dirs.size());
  state.counters["rays_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CastRaysScan)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The same rays one by one through World::castRay (for the packet speed-up).
void BM_CastRay1(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  state.SetLabel(environmentName(static_cast<int>(state.range(0))));
  const Lidar lidar;
  const Vec3f origin = sensorPose(s.env).translation().cast<float>();
  const auto dirs = lidar.directions();
  for (auto _ : state) {
    float sum = 0.0F;
    for (const Vec3f& d : dirs) {
      const float r = s.world.castRay(origin, d, 100.0F);
      sum += std::isfinite(r) ? r : 0.0F;
    }
    benchmark::DoNotOptimize(sum);
  }
  const auto n = static_cast<double>(state.iterations() * dirs.size());
  state.counters["rays_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CastRay1)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// Full VLP-16 scan: rotation, casting, noise, point output; range(1) = 1 adds the dusty tunnel's
// dust in dual-return mode.
// Scans from `T` into one reused cloud; rays/s and the mean points per scan.
void scanLoop(benchmark::State& state, const Lidar& lidar, const Scene& s, const Transform3& T) {
  std::mt19937_64 rng(1);
  burrow::PointCloud cloud;
  std::size_t points = 0;
  for (auto _ : state) {
    lidar.scan(s.world, T, 0.0, s.env.dust, rng, cloud);
    points += cloud.size();
    benchmark::DoNotOptimize(cloud.points.data());
  }
  const auto n = static_cast<double>(state.iterations() * lidar.directions().size());
  state.counters["rays_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["points"] = static_cast<double>(points) /
                             static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
}

void BM_LidarScan(benchmark::State& state) {
  const bool dusty = state.range(1) != 0;
  static const Scene dust_scene("dusty_tunnel");
  const Scene& s = dusty ? dust_scene : scene(static_cast<int>(state.range(0)));
  state.SetLabel(dusty ? "dusty_tunnel dual" : environmentName(static_cast<int>(state.range(0))));
  LidarParams p;
  p.dual_return = dusty;
  const Lidar lidar(p);
  Transform3 T = sensorPose(s.env);
  if (dusty) {
    T.translation().x() = s.env.dust.front().center.x() - 1.0;  // inside the first cloud
  }
  scanLoop(state, lidar, s, T);
}
BENCHMARK(BM_LidarScan)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The LIDAR scan of BM_LidarScan with Embree's robust traversal (sim.robust_ray_casting) against
// the default fast traversal, in the same process: the ratio is the option's cost.
void BM_LidarScanTraversal(benchmark::State& state) {
  const bool robust = state.range(1) != 0;
  static const Scene robust_corridor("corridor_2", WorldOptions{.robust_traversal = true});
  static const Scene robust_maze("sinusoid_maze", WorldOptions{.robust_traversal = true});
  const int index = static_cast<int>(state.range(0));
  const Scene& s = robust ? (index == 0 ? robust_corridor : robust_maze) : scene(index);
  state.SetLabel(std::string(environmentName(index)) + (robust ? " robust" : " fast"));
  scanLoop(state, Lidar{}, s, sensorPose(s.env));
}
BENCHMARK(BM_LidarScanTraversal)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// Closest-point queries at random free-space points (the runner's collision check).
void BM_DistanceToSurface(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  state.SetLabel(environmentName(static_cast<int>(state.range(0))));
  std::mt19937_64 rng(3);
  const auto box = s.world.bounds();
  std::uniform_real_distribution<double> ux(box.min().x(), box.max().x());
  std::uniform_real_distribution<double> uy(box.min().y(), box.max().y());
  std::uniform_real_distribution<double> uz(0.2, 2.0);
  std::vector<Vec3> points(1024);
  for (auto& p : points) {
    p = Vec3(ux(rng), uy(rng), uz(rng));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.world.distanceToSurface(points[i++ & 1023], 2.0));
  }
  state.counters["queries_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DistanceToSurface)->Arg(0)->Arg(1)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
