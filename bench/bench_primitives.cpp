// Benchmarks of burrow::primitives: the quintic solve and one planning cycle's primitive set
// (thesis §6.2.1: 51 azimuths on the ground, 3 rows x 51 in the air, 20 samples each).
#include <benchmark/benchmark.h>

#include "burrow/core/angles.hpp"
#include "burrow/primitives/primitives.hpp"

namespace {

using burrow::MobilityMode;
using burrow::PrimitiveGenerator;
using burrow::PrimitiveParams;
using burrow::PrimitiveSet;
using burrow::PrimitiveStart;

void BM_QuinticFromBoundary(benchmark::State& state) {
  double p1 = 2.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p1);
    auto q = burrow::Quintic::fromBoundary(0.1, 0.9, 0.2, p1, 1.0, 0.0, 2.0);
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_QuinticFromBoundary)->Repetitions(5)->ReportAggregatesOnly(true);

PrimitiveStart movingStart() {
  PrimitiveStart start;
  start.position = {1.0, 2.0, 1.5};
  start.velocity = {0.8, 0.1, 0.05};
  start.acceleration = {0.1, -0.2, 0.0};
  start.heading_rad = 0.3;
  return start;
}

void runGenerate(benchmark::State& state, const PrimitiveParams& params, MobilityMode mode) {
  const PrimitiveGenerator gen(params);
  const PrimitiveStart start = movingStart();
  PrimitiveSet set;
  gen.generate(start, mode, set);  // warm-up: allocate once
  for (auto _ : state) {
    gen.generate(start, mode, set);
    benchmark::DoNotOptimize(set.samples.data());
    benchmark::ClobberMemory();
  }
  state.counters["primitives"] = static_cast<double>(set.primitives.size());
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(set.primitives.size()));
}

void BM_GenerateGround(benchmark::State& state) {
  PrimitiveParams params;
  params.yaw_primitive = false;  // exactly 51 primitives
  params.limits.non_holonomic = true;
  runGenerate(state, params, MobilityMode::Ground);
}
BENCHMARK(BM_GenerateGround)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

void BM_GenerateAerial(benchmark::State& state) {
  PrimitiveParams params;
  params.yaw_primitive = false;  // exactly 153 primitives
  params.elevations_rad = {0.0, burrow::deg2rad(15.0), burrow::deg2rad(-15.0)};
  runGenerate(state, params, MobilityMode::Aerial);
}
BENCHMARK(BM_GenerateAerial)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
