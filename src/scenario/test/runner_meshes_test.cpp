// Runs on mesh files the test writes: an overhang above the vehicle, a gallery above a tunnel, and
// each of them flipped and mixed in winding. The run must not depend on the winding, and a start
// outside the free space must be an error, not a drive through rock.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "burrow/core/error.hpp"
#include "burrow/scenario/runner.hpp"
#include "burrow/sim/mesh.hpp"

namespace burrow::scenario {
namespace {

enum class Winding { Original, Flipped, Mixed };

/// Writes `mesh` as an OBJ file, rewound as asked, and returns its path.
std::filesystem::path writeObj(const sim::TriangleMesh& mesh, Winding w, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "burrow_runner_meshes_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / (name + ".obj");
  std::ofstream out(path);
  for (const auto& v : mesh.vertices) {
    out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    auto t = mesh.triangles[i];
    if (w == Winding::Flipped || (w == Winding::Mixed && i % 2 == 1)) {
      std::swap(t[1], t[2]);
    }
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  return path;
}

/// 14 x 3 x 3 m tunnel with a 0.2 m slab across it at z 1.8-2.0 over x in [4, 8].
sim::TriangleMesh overhangTunnel() {
  sim::TriangleMesh m;
  sim::addBox(m, {0.0, -1.5, 0.0}, {14.0, 1.5, 3.0});
  sim::addBox(m, {4.0, -1.7, 1.8}, {8.0, 1.7, 2.0});
  return m;
}

/// A 14 m tunnel (z 0-2.5) under a gallery (z 4-6.5), rock between.
sim::TriangleMesh twoFloors() {
  sim::TriangleMesh m;
  sim::addBox(m, {0.0, -1.5, 0.0}, {14.0, 1.5, 2.5});
  sim::addBox(m, {0.0, -1.5, 4.0}, {14.0, 1.5, 6.5});
  return m;
}

ScenarioEnvironment meshEnvironment(const std::string& name, const std::filesystem::path& file,
                                    const Vec3& start, double success_z_min) {
  ScenarioEnvironment e;
  e.name = name;
  e.origin = "runner_meshes_test";
  e.source.kind = EnvironmentSource::Kind::Meshes;
  e.source.meshes.push_back(MeshSource{file, 1.0, Transform3::Identity()});
  e.start_position = start;
  e.success = sim::Region{Vec2(11.0, -1.5), Vec2(14.0, 1.5), success_z_min, std::nullopt};
  e.timeout_s = 20.0;
  e.lidar.azimuth_steps = 360;
  return e;
}

RunResult runSingle(const ScenarioEnvironment& env, RunMode mode) {
  Suite s;
  s.name = "runner_meshes_test";
  s.seed = 5;
  s.environments = {env};
  s.environments[0].modes = {mode};
  const auto runs = prepareRuns(s);
  EXPECT_EQ(runs.size(), 1U);
  return runOne(runs.at(0), s.sim);
}

struct Case {
  std::string name;
  sim::TriangleMesh mesh;
  Vec3 start;
  double success_z_min;
};

void expectSameRunForEveryWinding(const Case& c, RunMode mode) {
  RunResult first;
  for (const Winding w : {Winding::Original, Winding::Flipped, Winding::Mixed}) {
    const auto file = writeObj(c.mesh, w, c.name + "_" + std::to_string(static_cast<int>(w)));
    const RunResult r = runSingle(meshEnvironment(c.name, file, c.start, c.success_z_min), mode);
    EXPECT_EQ(r.status, Status::Successful) << c.name << " " << toString(mode) << " winding "
                                            << static_cast<int>(w) << ": " << r.reason;
    EXPECT_GT(r.min_clearance_m, 0.0);
    if (w == Winding::Original) {
      first = r;
      continue;
    }
    EXPECT_EQ(r.status, first.status);
    EXPECT_EQ(r.reason, first.reason);
    EXPECT_EQ(r.event_time_s, first.event_time_s) << c.name;
    EXPECT_EQ(r.distance_m, first.distance_m) << c.name;
    EXPECT_EQ(r.min_clearance_m, first.min_clearance_m) << c.name;
    ASSERT_EQ(r.trajectory.size(), first.trajectory.size());
    for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
      ASSERT_EQ(r.trajectory[i].position, first.trajectory[i].position) << i;
    }
  }
}

TEST(RunnerMeshes, RollsUnderAnOverhangWhateverTheWinding) {
  // The old ground (the highest upward face under the ceiling) was the slab's top: the vehicle
  // rolling under it was put 2 m up, into the slab.
  expectSameRunForEveryWinding({"overhang", overhangTunnel(), {1.0, 0.0, 0.6}, 0.0},
                               RunMode::Ground);
}

TEST(RunnerMeshes, FliesUnderAnOverhangWhateverTheWinding) {
  expectSameRunForEveryWinding({"overhang", overhangTunnel(), {1.0, 0.0, 0.9}, 0.0},
                               RunMode::Aerial);
}

TEST(RunnerMeshes, RollsEachOfTwoFloorsWhateverTheWinding) {
  expectSameRunForEveryWinding({"tunnel", twoFloors(), {1.0, 0.0, 0.6}, 0.0}, RunMode::Ground);
  // On the gallery the wheels are on its floor (z 4), not on the tunnel's, nor on the roof.
  expectSameRunForEveryWinding({"gallery", twoFloors(), {1.0, 0.0, 4.6}, 4.0}, RunMode::Ground);
  const auto file = writeObj(twoFloors(), Winding::Flipped, "gallery_z");
  const RunResult r =
      runSingle(meshEnvironment("gallery", file, {1.0, 0.0, 4.6}, 4.0), RunMode::Ground);
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_NEAR(r.trajectory.front().position.z(), 4.2, 1e-6);  // floor + wheel radius
}

TEST(RunnerMeshes, RollsUpASlopeTheWheelsClimbWithoutACollision) {
  // The simulator's rolling collision volume: a 19 deg ramp (under kMaxRollableSlopeDeg) rises
  // 0.086 m over the 0.25 m body radius, more than the 0.08 m climbable step, so a horizontal
  // lowest collision fan met the ramp as a wall.
  ScenarioEnvironment e;
  e.name = "ramp19";
  e.origin = "runner_meshes_test";
  e.source.kind = EnvironmentSource::Kind::Generator;
  sim::RampParams ramp;
  ramp.slope_deg = 19.0;
  ramp.rise_m = 0.8;
  e.source.generator = ramp;
  e.timeout_s = 40.0;
  e.lidar.azimuth_steps = 360;
  // The planner's ground surface takes a ring crossing a cell of a 19 deg ramp for ground (its
  // default spread bound, 0.1 m, is met at about 16 deg and also guards slopes of 28 deg and more).
  e.planner.local_planner.cloud.ground_surface.max_spread_m = 0.14;
  const RunResult r = runSingle(e, RunMode::Ground);
  EXPECT_EQ(r.status, Status::Successful) << r.reason;
  EXPECT_GT(r.min_clearance_m, 0.0);
  // A step twice the climbable height is still a wall: the fan is not tilted onto its top.
  sim::StepParams step;
  step.step_height_m = 0.16;
  e.name = "step16";
  e.source.generator = step;
  const RunResult s = runSingle(e, RunMode::Ground);
  EXPECT_NE(s.status, Status::Successful) << s.reason;
}

/// The 14 x 3 x 3 m tunnel with a ledge of `height` along its left side from y = `edge_y` (over
/// x in [0, 14]); the body starts at x 2, on the axis.
sim::TriangleMesh ledgeTunnel(double edge_y, double height) {
  sim::TriangleMesh m;
  sim::addBox(m, {0.0, -1.5, 0.0}, {14.0, 1.5, 3.0});
  sim::addBox(m, {-0.1, edge_y, -0.1}, {14.1, 1.7, height});
  return m;
}

TEST(RunnerMeshes, TheRollingVolumeRollsWithItsAxle) {
  // The left wheel (y 0.275-0.325) on a 0.18 m ledge from y 0.15, the right one on the floor:
  // kept level at the mean of the two axles, the body's lowest fan (0.08 m above it) would be
  // 0.01 m below the ledge's top under its left rim; rolled with the axle (cross slope 0.3) it
  // clears it by 0.065 m.
  const Vec3 start(2.0, 0.0, 0.6);
  auto env = meshEnvironment("ledge", writeObj(ledgeTunnel(0.15, 0.18), Winding::Original, "ledge"),
                             start, 0.0);
  env.timeout_s = 0.5;
  const RunResult r = runSingle(env, RunMode::Ground);
  EXPECT_EQ(r.status, Status::Timeout) << r.reason;
  EXPECT_GT(r.min_clearance_m, 0.0);
  // A ridge under the rim only (y 0.15-0.25, both wheels on the floor) is not rolled away.
  sim::TriangleMesh ridge;
  sim::addBox(ridge, {0.0, -1.5, 0.0}, {14.0, 1.5, 3.0});
  sim::addBox(ridge, {-0.1, 0.15, -0.1}, {14.1, 0.25, 0.1});
  env = meshEnvironment("ridge", writeObj(ridge, Winding::Original, "ridge"), start, 0.0);
  env.timeout_s = 0.5;
  const RunResult c = runSingle(env, RunMode::Ground);
  EXPECT_EQ(c.status, Status::Collided) << c.reason;
  EXPECT_NE(c.reason.find("lowest fan, 90 deg left"), std::string::npos) << c.reason;
}

TEST(RunnerMeshes, StartOutsideTheFreeSpaceIsAnError) {
  for (const Winding w : {Winding::Original, Winding::Flipped}) {
    const auto file = writeObj(twoFloors(), w, "rock_" + std::to_string(static_cast<int>(w)));
    for (const RunMode mode : {RunMode::Ground, RunMode::Aerial}) {
      // Inside the rock between the levels, above the mesh, below it.
      for (const Vec3& start : {Vec3(1.0, 0.0, 3.2), Vec3(1.0, 0.0, 7.0), Vec3(1.0, 0.0, -1.0)}) {
        const auto env = meshEnvironment("rock", file, start, 0.0);
        try {
          (void)runSingle(env, mode);
          ADD_FAILURE() << "no error for a start at z " << start.z();
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("not inside the free space"), std::string::npos)
              << e.what();
        }
      }
    }
  }
  // A suite reports it as an incomplete run with the reason.
  Suite s;
  s.environments = {meshEnvironment("rock", writeObj(twoFloors(), Winding::Original, "rock_s"),
                                    {1.0, 0.0, 3.2}, 0.0)};
  s.environments[0].modes = {RunMode::Ground};
  RunSuiteOptions one_job;
  one_job.jobs = 1;
  const SuiteResult out = runSuite(prepareRuns(s), s.sim, one_job);
  ASSERT_EQ(out.runs.size(), 1U);
  EXPECT_EQ(out.runs[0].status, Status::Incomplete);
  EXPECT_NE(out.runs[0].reason.find("start"), std::string::npos) << out.runs[0].reason;
}

TEST(RunnerMeshes, GroundStartWithoutAFloorIsAnError) {
  // The tunnel without its floor: walls, roof and ends only.
  sim::TriangleMesh m;
  sim::addBox(m, {0.0, -1.5, 0.0}, {14.0, 1.5, 2.5});
  sim::TriangleMesh no_floor;
  no_floor.vertices = m.vertices;
  for (const auto& t : m.triangles) {
    const bool bottom = m.vertices[t[0]].z() == 0.0F && m.vertices[t[1]].z() == 0.0F &&
                        m.vertices[t[2]].z() == 0.0F;
    if (!bottom) {
      no_floor.triangles.push_back(t);
    }
  }
  ASSERT_EQ(no_floor.triangles.size(), m.triangles.size() - 2);
  const auto env = meshEnvironment("floorless", writeObj(no_floor, Winding::Original, "floorless"),
                                   {1.0, 0.0, 0.6}, 0.0);
  try {
    (void)runSingle(env, RunMode::Ground);
    ADD_FAILURE() << "no error without a floor";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no floor below"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace burrow::scenario
