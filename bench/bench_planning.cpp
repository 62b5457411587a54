// Planner cycle benchmark (issue "Foundation", §7): the whole local-planner cycle on a synthetic
// VLP-16 scan of a 4 m x 3 m tunnel (16 rings x 1800 azimuth steps = 28,800 rays), against the
// same work done with pcl::VoxelGrid and pcl::KdTreeFLANN in the same binary.
//
//   build/bin/bench_planning --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <pcl/common/transforms.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "burrow/cloud/synthetic_scan.hpp"
#include "burrow/core/angles.hpp"
#include "burrow/planning/local_planner.hpp"
#include "burrow/planning/motion_primitive_planner.hpp"

namespace {

using namespace burrow;

State vehicleState(MobilityMode mode) {
  State s;
  s.stamp = 1.0;
  s.position = Vec3(0.0, 0.3, mode == MobilityMode::Ground ? 0.2 : 1.2);
  s.yaw = 0.1;
  s.velocity = Vec3(0.8 * std::cos(s.yaw), 0.8 * std::sin(s.yaw), 0.0);
  return s;
}

PointCloud tunnelScan(const State& s) {
  SyntheticScene scene;
  scene.tunnel_width_m = 4.0;
  scene.tunnel_height_m = 3.0;
  scene.boxes.push_back({Vec3(40.0, -3.0, -1.0), Vec3(41.0, 3.0, 4.0)});    // closed ends: every
  scene.boxes.push_back({Vec3(-41.0, -3.0, -1.0), Vec3(-40.0, 3.0, 4.0)});  // ray returns
  scene.boxes.push_back({Vec3(3.0, -0.6, 0.0), Vec3(3.4, 0.2, 3.0)});       // a pillar ahead
  LidarModel lidar;
  lidar.range_noise_std_m = 0.01;
  return syntheticScan(scene, s.odomFromBody(), lidar, 7, s.stamp);
}

LocalPlannerParams plannerParams() {
  LocalPlannerParams p;
  p.cloud.voxel_grid.leaf_size_m = 0.15;
  p.cloud.voxel_grid.min_points = 2;
  return p;
}

void BM_PlannerCycle(benchmark::State& st) {
  const auto mode = st.range(0) == 0 ? MobilityMode::Aerial : MobilityMode::Ground;
  const State s = vehicleState(mode);
  const PointCloud cloud = tunnelScan(s);
  LocalPlanner planner(plannerParams(), std::make_unique<MotionPrimitivePlanner>());
  planner.setMobilityMode(mode);
  planner.onState(s);
  std::size_t primitives = 0;
  for (auto _ : st) {
    const PlanResult& r = planner.onCloud(cloud);
    benchmark::DoNotOptimize(r.selected);
    primitives = r.evaluations.size();
  }
  st.counters["points_in"] = static_cast<double>(cloud.size());
  st.counters["points_used"] = static_cast<double>(planner.processedCloud().points.size());
  st.counters["primitives"] = static_cast<double>(primitives);
  st.counters["samples"] = static_cast<double>(planner.result().primitives.samples_per_primitive);
  st.SetLabel(std::string(toString(mode)));
}
BENCHMARK(BM_PlannerCycle)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The aerial cycle with the suite's clearance planes (1 m squares, 0.1 m apart, 0.9 m below and
// 1.8 m above: 242 points more in the KD-tree); compare with BM_PlannerCycle/0.
void BM_PlannerCycleClearancePlanes(benchmark::State& st) {
  const State s = vehicleState(MobilityMode::Aerial);
  const PointCloud cloud = tunnelScan(s);
  LocalPlannerParams params = plannerParams();
  params.clearance_planes =
      ClearancePlaneParams{.enabled = true, .half_size_m = 0.5, .spacing_m = 0.1};
  LocalPlanner planner(params, std::make_unique<MotionPrimitivePlanner>());
  planner.setMobilityMode(MobilityMode::Aerial);
  planner.setClearance(Clearance{1.2, 1.8});
  planner.onState(s);
  for (auto _ : st) {
    const PlanResult& r = planner.onCloud(cloud);
    benchmark::DoNotOptimize(r.selected);
  }
  st.counters["points_used"] = static_cast<double>(planner.processedCloud().points.size());
}
BENCHMARK(BM_PlannerCycleClearancePlanes)->Unit(benchmark::kMicrosecond);

// One tracking command (LocalPlanner::command(), called every simulator step): the selected
// primitive sampled at the elapsed time, with the latest state. Rolling (0) and flying (1).
void BM_TrackingCommand(benchmark::State& st) {
  const auto mode = st.range(0) == 0 ? MobilityMode::Ground : MobilityMode::Aerial;
  const State s = vehicleState(mode);
  LocalPlannerParams params = plannerParams();
  params.tracking.enabled = true;
  LocalPlanner planner(params, std::make_unique<MotionPrimitivePlanner>());
  planner.setMobilityMode(mode);
  planner.onState(s);
  planner.onCloud(tunnelScan(s));
  if (!planner.tracking()) {
    st.SkipWithError("nothing to track");
    return;
  }
  double t = s.stamp;
  for (auto _ : st) {
    t = t < s.stamp + 0.1 ? t + 1e-4 : s.stamp;
    const PositionTarget c = planner.command(t);
    benchmark::DoNotOptimize(c.velocity);
  }
  st.SetLabel(std::string(toString(mode)));
}
BENCHMARK(BM_TrackingCommand)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

// The primitive evaluation and selection alone on the cycle's KD-tree, without (0) and with (1)
// a full visited trail (LocalPlannerParams::visited_trail defaults: 40 m behind the vehicle,
// one point per 0.25 m = 161 points): the cost of the revisit check per primitive.
void BM_PrimitiveSelectionVisitedTrail(benchmark::State& st) {
  const auto mode = st.range(0) == 0 ? MobilityMode::Aerial : MobilityMode::Ground;
  const State s = vehicleState(mode);
  LocalPlanner local(plannerParams(), std::make_unique<MotionPrimitivePlanner>());
  local.setMobilityMode(mode);
  local.onState(s);
  local.onCloud(tunnelScan(s));
  std::vector<Vec3f> trail;
  for (double back = 40.0; back >= 0.0; back -= 0.25) {
    trail.push_back((s.position - back * Vec3(std::cos(s.yaw), std::sin(s.yaw), 0.0)).cast<float>());
  }
  PlanningInput in;
  in.obstacles = &local.obstacles();
  in.state = s;
  in.mode = mode;
  in.stamp = s.stamp;
  if (st.range(1) != 0) {
    in.visited = VisitedTrail{&trail, 1.0};
  }
  MotionPrimitivePlanner planner;
  PlanResult out;
  for (auto _ : st) {
    planner.plan(in, out);
    benchmark::DoNotOptimize(out.selected);
  }
  st.counters["trail_points"] = st.range(1) != 0 ? static_cast<double>(trail.size()) : 0.0;
  st.counters["primitives"] = static_cast<double>(out.evaluations.size());
  st.SetLabel(std::string(toString(mode)) + (st.range(1) != 0 ? " + trail" : ""));
}
BENCHMARK(BM_PrimitiveSelectionVisitedTrail)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMicrosecond);

// The same pipeline with PCL: range filter, transforms, VoxelGrid with a minimum count,
// KdTreeFLANN, and a full 1-NN query for every sample of every primitive.
void BM_PlannerCycle_PclReference(benchmark::State& st) {
  const auto mode = st.range(0) == 0 ? MobilityMode::Aerial : MobilityMode::Ground;
  const State s = vehicleState(mode);
  const PointCloud cloud = tunnelScan(s);
  const LocalPlannerParams lp = plannerParams();
  const auto mp = MotionPrimitivePlannerParams::defaults();
  PrimitiveGenerator generator(mode == MobilityMode::Aerial ? mp.aerial : mp.ground);
  PrimitiveSet set;
  const Eigen::Affine3f T_odom_body(s.odomFromBody().matrix().cast<float>());
  const Eigen::Affine3f T_body_sensor(lp.cloud.T_body_sensor.matrix().cast<float>());
  std::size_t used = 0;
  for (auto _ : st) {
    auto raw = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    raw->reserve(cloud.size());
    const double rmin2 = lp.cloud.min_range_m * lp.cloud.min_range_m;
    const double rmax2 = lp.cloud.max_range_m * lp.cloud.max_range_m;
    for (const Point& p : cloud.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
      if (r2 < rmin2 || r2 > rmax2) continue;
      raw->push_back(pcl::PointXYZ(p.x, p.y, p.z));
    }
    auto body = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::transformPointCloud(*raw, *body, T_body_sensor);
    pcl::VoxelGrid<pcl::PointXYZ> voxel;
    voxel.setInputCloud(body);
    const float leaf = static_cast<float>(lp.cloud.voxel_grid.leaf_size_m);
    voxel.setLeafSize(leaf, leaf, leaf);
    voxel.setMinimumPointsNumberPerVoxel(lp.cloud.voxel_grid.min_points);
    pcl::PointCloud<pcl::PointXYZ> down;
    voxel.filter(down);
    auto odom = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::transformPointCloud(down, *odom, T_odom_body);
    if (mode == MobilityMode::Ground) {
      auto kept = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      const float zmin = static_cast<float>(s.position.z() - lp.cloud.ground_truncation_below_m);
      for (const auto& p : *odom) {
        if (p.z >= zmin) kept->push_back(p);
      }
      odom = kept;
    }
    used = odom->size();
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(odom);

    generator.generate(startInPlanningFrame(s, Frame::Odometry), mode, set);
    const Vec3 goal = goalInPlanningFrame(Goal::wallFollowing(), s, Frame::Odometry);
    std::vector<int> idx(1);
    std::vector<float> d2(1);
    double best = std::numeric_limits<double>::infinity();
    int best_i = -1;
    for (std::size_t i = 0; i < set.primitives.size(); ++i) {
      const auto& prim = set.primitives[i];
      double dmin = std::numeric_limits<double>::infinity();
      for (std::uint32_t k = 0; k < set.samples_per_primitive; ++k) {
        const Vec3f& q = set.samples[i * set.samples_per_primitive + k];
        if (tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, idx, d2) > 0) {
          dmin = std::min(dmin, std::sqrt(static_cast<double>(d2[0])));
        }
      }
      const Vec3 a = prim.endpoint - s.position;
      const Vec3 b = goal - s.position;
      const double ag = std::atan2(a.cross(b).norm(), a.dot(b));
      const auto e = MotionPrimitivePlanner::cost(dmin, ag, mp.cost);
      if (prim.feasible && prim.kind == PrimitiveKind::Regular && e.classification != PrimitiveClass::Collision &&
          e.cost < best) {
        best = e.cost;
        best_i = static_cast<int>(i);
      }
    }
    benchmark::DoNotOptimize(best_i);
  }
  st.counters["points_used"] = static_cast<double>(used);
  st.counters["primitives"] = static_cast<double>(set.primitives.size());
  st.SetLabel(std::string(toString(mode)));
}
BENCHMARK(BM_PlannerCycle_PclReference)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// KD-tree build and the bounded queries alone, on the processed cloud.
void BM_KdTreeBuild(benchmark::State& st) {
  const State s = vehicleState(MobilityMode::Aerial);
  LocalPlanner planner(plannerParams(), std::make_unique<MotionPrimitivePlanner>());
  planner.setMobilityMode(MobilityMode::Aerial);
  planner.onState(s);
  planner.onCloud(tunnelScan(s));
  const auto pts = planner.processedCloud().points;
  PointKdTree tree;
  for (auto _ : st) {
    tree.build(pts);
    benchmark::DoNotOptimize(tree.size());
  }
  st.counters["points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_KdTreeBuild)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
