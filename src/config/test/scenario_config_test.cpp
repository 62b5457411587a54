// YAML -> scenario::Suite: includes, defaults, errors with file, line and key.

#include "burrow/config/scenario_config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "burrow/core/error.hpp"

namespace burrow::config {
namespace {

const std::filesystem::path kData = std::filesystem::path(BURROW_TEST_DATA_DIR) / ".." / ".." /
                                    "src" / "scenario" / "test" / "data";

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "burrow_scenario_config_test";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string errorOf(const std::filesystem::path& p) {
  try {
    loadSuiteFile(p);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioConfig, IncludesAndDefaults) {
  const scenario::Suite s = loadSuiteFile(kData / "suite_with_include.yaml");
  EXPECT_EQ(s.name, "with_include");
  EXPECT_EQ(s.seed, 7U);
  ASSERT_EQ(s.environments.size(), 2U);
  const auto& corner = s.environments[1];  // included environments come after the file's own
  EXPECT_EQ(corner.name, "gen_corner");
  EXPECT_DOUBLE_EQ(corner.timeout_s, 12.0);    // from the including file's defaults
  EXPECT_DOUBLE_EQ(corner.stuck_time_s, 1.5);  // from the included file's defaults
  ASSERT_TRUE(corner.source.generator.has_value());
  EXPECT_EQ(scenario::generatorTypeName(*corner.source.generator), "corner");
  EXPECT_EQ(corner.expectedIn(MobilityMode::Aerial), scenario::Status::Timeout);
  EXPECT_EQ(corner.expectedIn(MobilityMode::Ground), scenario::Status::Successful);
  const auto& corridor = s.environments[0];
  EXPECT_EQ(corridor.source.kind, scenario::EnvironmentSource::Kind::Builtin);
  EXPECT_EQ(corridor.source.builtin, "corridor_2");
  EXPECT_DOUBLE_EQ(corridor.stuck_time_s, 0.0);  // the included defaults do not leak out
  ASSERT_EQ(corridor.modes.size(), 1U);
}

TEST(ScenarioConfig, FullEnvironmentOptions) {
  const auto p = writeTemp("full.yaml", R"(
environments:
  - name: x
    builtin: corridor_4
    start: {position: [1, 0.5, 1.0], yaw_deg: 90}
    success: {x: [3, 4], y: [-1, 1], z: [0, 2]}
    ceiling_height_m: 2.4
    modes: aerial
    goal: {point: [10, 0, 1]}
    timeout_s: 30
    stuck_time_s: 2
    lidar: {azimuth_steps: 900, range_noise_std_m: 0.02, dual_return: true}
    dust: false
    odometry: {dropouts: [{start_s: 1, end_s: 2}], jumps: [{time_s: 3, offset_m: [1, 0, 0], yaw_deg: 10}]}
    planner: {local_planner: {planning_frame: gravity_aligned_body}, planner: {kind: potential_field}}
    vehicle: {body: {radius_m: 0.3}, kinematics: {max_speed_mps: 1.0}}
)");
  const auto s = loadSuiteFile(p);
  const auto& e = s.environments.at(0);
  EXPECT_NEAR(*e.start_yaw_rad, 1.5707963, 1e-6);
  EXPECT_DOUBLE_EQ(*e.success->z_max, 2.0);
  EXPECT_EQ(e.modes, std::vector<MobilityMode>{MobilityMode::Aerial});
  EXPECT_EQ(*e.goal_point, Vec3(10, 0, 1));
  EXPECT_EQ(e.lidar.azimuth_steps, 900);
  EXPECT_FALSE(e.dust);
  ASSERT_EQ(e.odometry.dropouts.size(), 1U);
  ASSERT_EQ(e.odometry.jumps.size(), 1U);
  EXPECT_EQ(e.planner.local_planner.planning_frame, Frame::GravityAlignedBody);
  EXPECT_EQ(e.planner.planner.kind, "potential_field");
  EXPECT_DOUBLE_EQ(e.vehicle.body.radius_m, 0.3);
}

TEST(ScenarioConfig, ErrorsNameFileLineAndKey) {
  const std::string bad_key = errorOf(kData / "bad_key.yaml");
  EXPECT_NE(bad_key.find("bad_key.yaml:4:"), std::string::npos) << bad_key;
  EXPECT_NE(bad_key.find("timeout"), std::string::npos) << bad_key;

  const std::string nan = errorOf(kData / "nan_pose.yaml");
  EXPECT_NE(nan.find("nan_pose.yaml:3:"), std::string::npos) << nan;
  EXPECT_NE(nan.find("position"), std::string::npos) << nan;

  const std::string cycle = errorOf(kData / "include_cycle.yaml");
  EXPECT_NE(cycle.find("include cycle"), std::string::npos) << cycle;

  const std::string missing = errorOf(kData / "missing_mesh.yaml");
  EXPECT_NE(missing.find("missing_mesh.yaml:3:"), std::string::npos) << missing;
  EXPECT_NE(missing.find("does_not_exist.obj"), std::string::npos) << missing;

  EXPECT_NE(errorOf(kData / "bad_yaml.yaml").find("bad_yaml.yaml"), std::string::npos);
}

TEST(ScenarioConfig, RejectsBadValues) {
  const auto check = [](const std::string& name, const std::string& text,
                        const std::string& needle) {
    const std::string msg = errorOf(writeTemp(name, text));
    EXPECT_NE(msg.find(needle), std::string::npos) << name << ": " << msg;
    EXPECT_NE(msg.find(name + ":"), std::string::npos) << name << ": " << msg;
  };
  check("unknown_builtin.yaml", "environments:\n  - {name: a, builtin: nowhere}\n", "builtin");
  check("bad_status.yaml", "environments:\n  - {name: corridor_2, expected: fine}\n", "expected");
  check("bad_mode.yaml", "environments:\n  - {name: corridor_2, modes: [swimming]}\n", "modes");
  check("bad_gen.yaml", "environments:\n  - {name: a, generator: {type: corridor, width_m: 0.1}}\n",
        "width_m");
  check("bad_gen_type.yaml", "environments:\n  - {name: a, generator: {type: cave}}\n", "type");
  check("dup.yaml", "environments:\n  - {name: corridor_2}\n  - {name: corridor_2}\n", "duplicate");
  check("neg_timeout.yaml", "environments:\n  - {name: corridor_2, timeout_s: -1}\n", "timeout_s");
  check("bad_planner.yaml",
        "environments:\n  - {name: corridor_2, planner: {planner: {kind: magic}}}\n", "kind");
  check("empty.yaml", "name: nothing\n", "environments");
}

}  // namespace
}  // namespace burrow::config
