// Convergence of the hybrid mission (issue 15): cases built to provoke a take-off / landing
// oscillation, run through the whole stack (local map, hybrid A*, hybrid client, mobility
// services, local planner, simulator).

#include "burrow/mission/hybrid_mission.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "burrow/scenario/runner.hpp"

namespace burrow::scenario {
namespace {

/// A straight drift along +x from x = -1 to x = length - 1: flat floor, vertical walls
/// `width` apart, an arched roof from `height` up to `height + arch`, closed at the start and
/// open at the far end (no end cap: rays leave into nothing). Faces point into the drift. Written
/// as OBJ to `path`.
void writeOpenDrift(const std::filesystem::path& path, double length = 20.0, double width = 3.0,
                    double height = 2.6, double arch = 0.4) {
  constexpr int kWall = 8;    // segments per wall
  constexpr int kRoof = 8;    // segments of the arch
  std::vector<Vec2> section;  // (y, z), left wall bottom -> roof -> right wall bottom
  for (int k = 0; k <= kWall; ++k) {
    section.emplace_back(0.5 * width, height * k / kWall);
  }
  for (int k = 1; k < kRoof; ++k) {
    const double a = std::numbers::pi * k / kRoof;
    section.emplace_back(0.5 * width * std::cos(a), height + arch * std::sin(a));
  }
  for (int k = kWall; k >= 0; --k) {
    section.emplace_back(-0.5 * width, height * k / kWall);
  }
  const int rings = static_cast<int>(length / 0.25);
  const int p = static_cast<int>(section.size());
  std::ofstream out(path);
  for (int i = 0; i <= rings; ++i) {
    const double x = -1.0 + length * i / rings;
    for (const Vec2& q : section) {
      out << "v " << x << ' ' << q.x() << ' ' << q.y() << '\n';
    }
  }
  out << "v -1 0 " << 0.5 * height << '\n';  // centre of the start cap
  const auto v = [p](int ring, int k) { return ring * p + k + 1; };
  for (int i = 0; i < rings; ++i) {
    // The section runs counter-clockwise seen from +x: (i, k), (i+1, k), (i+1, k+1) faces
    // inwards; the last pair (k = p - 1 back to 0) is the floor.
    for (int k = 0; k < p; ++k) {
      const int k1 = (k + 1) % p;
      out << "f " << v(i, k) << ' ' << v(i + 1, k) << ' ' << v(i + 1, k1) << '\n';
      out << "f " << v(i, k) << ' ' << v(i + 1, k1) << ' ' << v(i, k1) << '\n';
    }
  }
  const int centre = (rings + 1) * p + 1;
  for (int k = 0; k < p; ++k) {
    out << "f " << centre << ' ' << v(0, k) << ' ' << v(0, (k + 1) % p) << '\n';
  }
}

/// The default suite's options (scenarios/default.yaml "defaults").
ScenarioEnvironment suiteStyle(const std::string& name) {
  ScenarioEnvironment e;
  e.name = name;
  e.origin = "hybrid_mission_test";
  e.timeout_s = 60.0;
  e.stuck_time_s = 2.0;
  e.vehicle.body.radius_m = 0.25;
  e.planner.local_planner.cloud.max_range_m = 6.0;
  e.planner.local_planner.blind_zone_memory_m = 0.6;
  e.planner.local_planner.visited_trail.enabled = true;
  e.planner.local_planner.tracking.enabled = true;
  e.planner.local_planner.clearance_planes.enabled = true;
  e.planner.local_planner.clearance_planes.half_size_m = 0.5;
  e.planner.local_planner.clearance_planes.spacing_m = 0.1;
  e.planner.planner.motion_primitives.cost.preferred_goal_angle_rad =
      50.0 * std::numbers::pi / 180.0;
  e.planner.planner.motion_primitives.vertical_escape.min_clearance_m = 2.0;
  e.planner.planner.motion_primitives.goal_primitive = true;
  e.planner.planner.motion_primitives.cost.escape_inside_buffer = true;
  e.modes = {RunMode::Hybrid};
  return e;
}

RunResult runHybrid(const ScenarioEnvironment& e) {
  Suite s;
  s.name = "hybrid_mission_test";
  s.seed = 1;
  s.environments = {e};
  const auto runs = prepareRuns(s);
  EXPECT_EQ(runs.size(), 1U);
  return runOne(runs.at(0), s.sim);
}

/// The open-ended drift with the goal 0.2 m before its open end: the space right above the last
/// metres of floor is never crossed by a beam (no return beyond the end), so the path's last
/// nodes are unknown air over a seen floor.
ScenarioEnvironment openEndedDrift(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "burrow_hybrid_mission_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / (name + ".obj");
  writeOpenDrift(file);
  ScenarioEnvironment e = suiteStyle(name);
  e.source.kind = EnvironmentSource::Kind::Meshes;
  e.source.meshes = {MeshSource{file, 1.0, Transform3::Identity()}};
  e.start_position = Vec3(0.0, 0.0, 0.6);
  e.start_yaw_rad = 0.0;
  e.goal_point = Vec3(18.8, 0.0, 0.3);
  e.success = sim::Region{Vec2(18.4, -1.5), Vec2(19.2, 1.5), std::nullopt, std::nullopt};
  e.ceiling_height_m = 3.0;
  return e;
}

TEST(HybridMission, ReachesAGoalAtTheOpenEndOfADriftWithoutOscillating) {
  // Before issue 15 this run (and the same drift in a scenario file) took off and landed 19
  // times 2 m before the goal and timed out: rolling, the unknown air nodes at the open end made
  // the mission take off; flying, the landing rule found the floor there rollable and landed it
  // again. Now it rolls there (one hop over the terrain layer's closed band along the wall is
  // left with this seed; the scenario-file variant rolls all the way).
  const RunResult r = runHybrid(openEndedDrift("open_end"));
  EXPECT_EQ(r.status, Status::Successful) << r.reason;
  EXPECT_LE(r.take_offs, 1U);
  EXPECT_LE(r.landings, r.take_offs);
}

TEST(HybridMission, ASpentSwitchBudgetKeepsTheVehicleFlyingToTheGoal) {
  // The barrier tunnel needs one take-off; with a budget of one switch and no refill the
  // landing after the barrier is held for ever, and a held landing flies on: the run still
  // succeeds, with exactly one switch.
  ScenarioEnvironment e = suiteStyle("budget");
  e.source.kind = EnvironmentSource::Kind::Generator;
  sim::BarrierTunnelParams p;
  p.corridor.length_m = 16.0;
  p.barrier_x_m = 7.0;
  e.source.generator = p;
  e.success_margin_m = 1.0;
  e.hybrid.hysteresis.burst_switches = 1;
  e.hybrid.hysteresis.switches_per_m = 0.0;
  const RunResult held = runHybrid(e);
  EXPECT_EQ(held.status, Status::Successful) << held.reason;
  EXPECT_EQ(held.take_offs, 1U);
  EXPECT_EQ(held.landings, 0U);
  // The control: with the default budget the same run lands after the barrier.
  e.hybrid.hysteresis = {};
  const RunResult free = runHybrid(e);
  EXPECT_EQ(free.status, Status::Successful) << free.reason;
  EXPECT_EQ(free.take_offs, 1U);
  EXPECT_GE(free.landings, 1U);
}

TEST(HybridMission, FliesOverABlockAtTheClearanceSensorsHeight) {
  // A 0.9 m block, 1 m deep, across a 3 m high tunnel. After the take-off the mission used to
  // fly the path's z: A* air nodes cost the same at any height, so the path hugs the floor and
  // the vehicle flew at 0.3 - 0.6 m with most primitives in collision. The fly-to z now follows
  // the clearance sensors (the middle of the passage) wherever the column is free.
  ScenarioEnvironment e = suiteStyle("block");
  e.source.kind = EnvironmentSource::Kind::Generator;
  sim::BarrierTunnelParams p;
  p.corridor.width_m = 3.0;
  p.corridor.length_m = 20.0;
  p.barrier_x_m = 8.0;
  p.barrier_height_m = 0.9;
  p.barrier_thickness_m = 1.0;
  e.source.generator = p;
  e.success_margin_m = 1.0;
  const RunResult r = runHybrid(e);
  ASSERT_EQ(r.status, Status::Successful) << r.reason;
  EXPECT_GE(r.take_offs, 1U);
  // Cruise: aerial samples away from the block, take-off and landing (x in [9, 12]).
  std::vector<double> z;
  for (const auto& s : r.trajectory) {
    if (s.mode == MobilityMode::Aerial && s.position.x() > 9.0 && s.position.x() < 12.0) {
      z.push_back(s.position.z());
    }
  }
  ASSERT_FALSE(z.empty());
  std::sort(z.begin(), z.end());
  EXPECT_GT(z[z.size() / 2], 1.0) << "cruised at " << z[z.size() / 2] << " m";
}

TEST(HybridMission, TakesOffOnlyWhereTheColumnAboveTheBodyIsFree) {
  // Member 170 of the cave family (a tuning seed of scenarios/caves_tune.yaml): the path needs
  // flight where the vehicle rolls under the lip of a shelf 0.8 m above the floor, 0.2 m beside
  // the body's centre. The take-off used to climb there (the top clearance sensor sees straight
  // up only, the rings not the lip over the body's edge) and hit the lip at 0.6 m; now the
  // mission rolls on while the map's column up to the take-off height is not free (here the
  // rolling planner then finds its way without flying).
  ScenarioEnvironment e = suiteStyle("cave_170");
  e.source.kind = EnvironmentSource::Kind::Generator;
  e.source.generator = sim::CaveFamilyParams{.seed = 170};
  e.timeout_s = 150.0;
  e.success_margin_m = 1.0;
  const RunResult r = runHybrid(e);
  EXPECT_EQ(r.status, Status::Successful) << r.reason;
  EXPECT_GT(r.min_clearance_m, 0.0);
}

// Issue 19's hybrid wall-following baseline: with no goal the mission rolls along the walls (no
// replan, the local planner's wall-following goal, Drive forward), and plans towards its goal
// again as soon as wall following is switched off.
TEST(HybridMission, FollowsWallsWithoutAGoalUntilToldOtherwise) {
  mission::HybridMission m(mission::HybridSetup{}, Vec3(10.0, 0.0, 0.3), 0.0, 3.0);
  State s;
  s.position = Vec3(0.0, 0.0, 0.2);
  m.onOdometry(s);
  m.setFollowWalls(true);
  EXPECT_TRUE(m.followsWalls());
  for (int k = 0; k < 30; ++k) {
    s.stamp = 0.1 * k;
    const mission::MissionCommand cmd =
        m.update(s, Clearance{}, PlannerStatus::Running, s.stamp, {});
    ASSERT_TRUE(cmd.use_planner);
    EXPECT_EQ(cmd.mode, MobilityMode::Ground);
    EXPECT_EQ(cmd.goal.frame, Frame::GravityAlignedBody);
    EXPECT_EQ(cmd.goal.position, Goal::wallFollowing().position);
  }
  EXPECT_EQ(m.stats().replans, 0U);
  EXPECT_EQ(m.serviceMode(), MobilityServiceMode::DriveForward);
  m.setFollowWalls(false);
  s.stamp = 3.0;
  (void)m.update(s, Clearance{}, PlannerStatus::Running, s.stamp, {});
  EXPECT_EQ(m.stats().replans, 1U);
}

}  // namespace
}  // namespace burrow::scenario
