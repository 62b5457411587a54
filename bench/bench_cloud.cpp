// Benchmarks of burrow::cloud against PCL (thesis §6.2.1: the voxel grid is the hot path of the
// point-cloud callback). Run: build/bin/bench_cloud. Medians of 5 repetitions are reported.

#include <benchmark/benchmark.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "burrow/cloud/dust_filter.hpp"
#include "burrow/cloud/processor.hpp"
#include "burrow/cloud/synthetic_scan.hpp"
#include "burrow/cloud/voxel_grid.hpp"
#include "burrow/core/transform.hpp"

namespace {

using burrow::Point;
using burrow::PointCloud;
using burrow::Vec3f;

// bench_cloud links PCL common/filters/kdtree but neither pcl_io nor burrow::io, so the real
// scan is read with this minimal binary-PCD loader (x, y, z, channel -> ring, nebula return
// codes -> ReturnType as in burrow::io). burrow::io::readPointCloud is the real reader.
PointCloud loadBinaryPcd(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> fields;
  std::vector<std::size_t> sizes;
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    std::istringstream is(line);
    std::string key;
    is >> key;
    if (key == "FIELDS") {
      for (std::string f; is >> f;) {
        fields.push_back(f);
      }
    } else if (key == "SIZE") {
      for (std::size_t s = 0; is >> s;) {
        sizes.push_back(s);
      }
    } else if (key == "POINTS") {
      is >> n;
    } else if (key == "DATA") {
      break;
    }
  }
  std::size_t step = 0;
  std::vector<std::size_t> offsets;
  for (const std::size_t s : sizes) {
    offsets.push_back(step);
    step += s;
  }
  const auto offsetOf = [&](const std::string& name) -> long {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (fields[i] == name) {
        return static_cast<long>(offsets[i]);
      }
    }
    return -1;
  };
  const long ox = offsetOf("x");
  const long oy = offsetOf("y");
  const long oz = offsetOf("z");
  const long oring = offsetOf("channel");
  const long ort = offsetOf("return_type");
  std::vector<char> data(n * step);
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  PointCloud cloud;
  if (!in || ox < 0 || oy < 0 || oz < 0) {
    return cloud;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const char* b = data.data() + i * step;
    Point p;
    std::memcpy(&p.x, b + ox, 4);
    std::memcpy(&p.y, b + oy, 4);
    std::memcpy(&p.z, b + oz, 4);
    if (oring >= 0) {
      std::memcpy(&p.ring, b + oring, 2);
    }
    if (ort >= 0) {
      std::uint8_t code = 0;
      std::memcpy(&code, b + ort, 1);
      p.return_type = code == 4 || code == 9    ? burrow::ReturnType::Strongest
                      : code == 5 || code == 10 ? burrow::ReturnType::Last
                      : code == 6               ? burrow::ReturnType::Both
                                                : burrow::ReturnType::Single;
    }
    cloud.points.push_back(p);
  }
  return cloud;
}

const PointCloud& tunnelScan() {
  static const PointCloud scan = burrow::syntheticScan(
      burrow::SyntheticScene{}, burrow::makeTransform({}, burrow::Vec3(0.0, 0.0, 1.5)));
  return scan;
}

const PointCloud& dustyTunnelScan() {
  static const PointCloud scan = [] {
    burrow::SyntheticScene scene;
    scene.dust.push_back({burrow::Vec3(1.5, 1.2, 1.5), 0.6, 0.6});
    scene.dust.push_back({burrow::Vec3(3.0, -0.5, 1.2), 0.7, 0.5});
    scene.dual_return = true;
    return burrow::syntheticScan(scene, burrow::makeTransform({}, burrow::Vec3(0.0, 0.0, 1.5)), {},
                                 7);
  }();
  return scan;
}

const PointCloud& realScan() {
  static const PointCloud scan = loadBinaryPcd(std::filesystem::path(BURROW_TEST_DATA_DIR) /
                                               "nebula_vlp16_1673400472138016708.pcd");
  return scan;
}

// The synthetic tunnel scan in the simulated LIDAR's order (ring by ring, azimuth ascending;
// burrow::sim::Lidar casts 16 neighbouring azimuths of one ring per packet), where consecutive
// points mostly share a voxel. The two others are in firing (column) order.
const PointCloud& ringOrderedTunnelScan() {
  static const PointCloud scan = [] {
    PointCloud c = tunnelScan();
    std::stable_sort(c.points.begin(), c.points.end(),
                     [](const Point& a, const Point& b) { return a.ring < b.ring; });
    return c;
  }();
  return scan;
}

const PointCloud& sceneFor(int which) {
  return which == 0 ? tunnelScan() : which == 1 ? realScan() : ringOrderedTunnelScan();
}
const char* nameFor(int which) {
  return which == 0 ? "tunnel_4x3m_28800" : which == 1 ? "nebula_vlp16_14831" : "tunnel_ring_order";
}

std::vector<Vec3f> positions(const PointCloud& cloud) {
  std::vector<Vec3f> out;
  out.reserve(cloud.size());
  for (const Point& p : cloud.points) {
    out.push_back(p.xyz());
  }
  return out;
}

void BM_VoxelGrid(benchmark::State& state) {
  const PointCloud& cloud = sceneFor(static_cast<int>(state.range(0)));
  state.SetLabel(nameFor(static_cast<int>(state.range(0))));
  const std::vector<Vec3f> in = positions(cloud);
  burrow::VoxelGrid grid({0.15, 2});
  std::vector<Vec3f> out;
  for (auto _ : state) {
    grid.filter(in, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["points_in"] = static_cast<double>(in.size());
  state.counters["voxels_out"] = static_cast<double>(out.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(in.size()));
}
BENCHMARK(BM_VoxelGrid)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_PclVoxelGrid(benchmark::State& state) {
  const PointCloud& cloud = sceneFor(static_cast<int>(state.range(0)));
  state.SetLabel(nameFor(static_cast<int>(state.range(0))));
  auto in = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const Point& p : cloud.points) {
    in->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  }
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(0.15F, 0.15F, 0.15F);
  grid.setMinimumPointsNumberPerVoxel(2);
  grid.setInputCloud(in);
  pcl::PointCloud<pcl::PointXYZ> out;
  for (auto _ : state) {
    grid.filter(out);
    benchmark::DoNotOptimize(out.points.data());
    benchmark::ClobberMemory();
  }
  state.counters["points_in"] = static_cast<double>(in->size());
  state.counters["voxels_out"] = static_cast<double>(out.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(in->size()));
}
BENCHMARK(BM_PclVoxelGrid)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_CloudProcessor(benchmark::State& state) {
  const PointCloud& cloud = sceneFor(static_cast<int>(state.range(0)));
  state.SetLabel(nameFor(static_cast<int>(state.range(0))));
  burrow::CloudProcessor proc(burrow::CloudFilterParams{});  // default pipeline
  burrow::State vehicle;
  vehicle.position = burrow::Vec3(3.0, 1.0, 1.5);
  vehicle.roll = 0.05;
  vehicle.pitch = -0.1;
  vehicle.yaw = 0.8;
  burrow::ProcessedCloud out;
  for (auto _ : state) {
    proc.process(cloud, vehicle, burrow::Frame::Odometry, out);
    benchmark::DoNotOptimize(out.points.data());
    benchmark::ClobberMemory();
  }
  state.counters["points_out"] = static_cast<double>(out.points.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cloud.size()));
}
BENCHMARK(BM_CloudProcessor)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// Rolling-mode pipeline with ground truncation: flat threshold (arg 1 = 0) vs relative to the
// local ground surface (1), same scan and state. The floor of the synthetic tunnel is 1.5 m below
// the body origin; the threshold is set 5 cm above it (the surface seed).
void BM_GroundTruncation(benchmark::State& state) {
  const PointCloud& cloud = sceneFor(static_cast<int>(state.range(0)));
  const bool surface = state.range(1) != 0;
  state.SetLabel(std::string(nameFor(static_cast<int>(state.range(0)))) +
                 (surface ? "/ground_surface" : "/flat"));
  burrow::CloudFilterParams params;
  params.ground_truncation = true;
  params.ground_truncation_below_m = 1.45;
  params.ground_surface.enabled = surface;
  burrow::CloudProcessor proc(params);
  burrow::State vehicle;
  vehicle.position = burrow::Vec3(3.0, 1.0, 1.5);
  vehicle.pitch = -0.05;
  burrow::ProcessedCloud out;
  for (auto _ : state) {
    proc.process(cloud, vehicle, burrow::Frame::Odometry, out);
    benchmark::DoNotOptimize(out.points.data());
    benchmark::ClobberMemory();
  }
  state.counters["points_out"] = static_cast<double>(out.points.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cloud.size()));
}
BENCHMARK(BM_GroundTruncation)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_DustFilter(benchmark::State& state) {
  const PointCloud& cloud = state.range(0) == 0 ? dustyTunnelScan() : realScan();
  state.SetLabel(state.range(0) == 0 ? "dusty_tunnel_dual_return" : "nebula_vlp16_14831");
  burrow::DustFilterParams params;
  params.enabled = true;
  burrow::DustFilter filter(params);
  std::vector<Point> points;
  points.reserve(cloud.size());
  std::size_t removed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    points.assign(cloud.points.begin(), cloud.points.end());
    state.ResumeTiming();
    removed = filter.apply(points);
    benchmark::DoNotOptimize(points.data());
    benchmark::ClobberMemory();
  }
  state.counters["points_in"] = static_cast<double>(cloud.size());
  state.counters["removed"] = static_cast<double>(removed);
}
BENCHMARK(BM_DustFilter)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
