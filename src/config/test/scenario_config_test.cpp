// YAML -> scenario::Suite: includes, defaults, errors with file, line and key.

#include "burrow/config/scenario_config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "burrow/core/error.hpp"

namespace burrow::config {
namespace {

const std::filesystem::path kData = std::filesystem::path(BURROW_TEST_DATA_DIR) / ".." / ".." /
                                    "src" / "scenario" / "test" / "data";

// One directory per test: ctest runs the cases as parallel processes, and several write files of
// the same name.
std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() / "burrow_scenario_config_test" /
                   (info != nullptr ? info->name() : "none");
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
  EXPECT_EQ(corner.expectedIn(scenario::RunMode::Aerial), scenario::Status::Timeout);
  EXPECT_EQ(corner.expectedIn(scenario::RunMode::Ground), scenario::Status::Successful);
  const auto& corridor = s.environments[0];
  EXPECT_EQ(corridor.source.kind, scenario::EnvironmentSource::Kind::Builtin);
  EXPECT_EQ(corridor.source.builtin, "corridor_2");
  EXPECT_DOUBLE_EQ(corridor.stuck_time_s, 0.0);  // the included defaults do not leak out
  ASSERT_EQ(corridor.modes.size(), 1U);
}

TEST(ScenarioConfig, SimSection) {
  const scenario::Suite defaults = loadSuiteFile(writeTemp("plain.yaml", R"(
environments:
  - {name: corridor_2}
)"));
  EXPECT_FALSE(defaults.sim.robust_ray_casting);
  EXPECT_TRUE(defaults.sim.record_replay);
  EXPECT_DOUBLE_EQ(defaults.sim.dt_s, 0.01);
  const scenario::Suite s = loadSuiteFile(writeTemp("sim.yaml", R"(
sim: {dt_s: 0.02, trajectory_sample_s: 0.2, clearance_sensor_range_m: 8, robust_ray_casting: true,
     record_replay: false}
environments:
  - {name: corridor_2}
)"));
  EXPECT_DOUBLE_EQ(s.sim.dt_s, 0.02);
  EXPECT_DOUBLE_EQ(s.sim.trajectory_sample_s, 0.2);
  EXPECT_DOUBLE_EQ(s.sim.clearance_sensor_range_m, 8.0);
  EXPECT_TRUE(s.sim.robust_ray_casting);
  EXPECT_FALSE(s.sim.record_replay);
  const std::string msg = errorOf(writeTemp("bad_sim.yaml", R"(
sim: {robust_ray_casting: maybe}
environments:
  - {name: corridor_2}
)"));
  EXPECT_NE(msg.find("bad_sim.yaml:2:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("robust_ray_casting"), std::string::npos) << msg;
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
  EXPECT_EQ(e.modes, std::vector<scenario::RunMode>{scenario::RunMode::Aerial});
  EXPECT_EQ(*e.goal_point, Vec3(10, 0, 1));
  EXPECT_EQ(e.lidar.azimuth_steps, 900);
  EXPECT_FALSE(e.dust);
  ASSERT_EQ(e.odometry.dropouts.size(), 1U);
  ASSERT_EQ(e.odometry.jumps.size(), 1U);
  EXPECT_EQ(e.planner.local_planner.planning_frame, Frame::GravityAlignedBody);
  EXPECT_EQ(e.planner.planner.kind, "potential_field");
  EXPECT_DOUBLE_EQ(e.vehicle.body.radius_m, 0.3);
}

TEST(ScenarioConfig, HybridModeAndSection) {
  const auto p = writeTemp("hybrid.yaml", R"(
environments:
  - name: h
    builtin: barrier_tunnel
    modes: [ground, hybrid]
    expected: {ground: stuck, hybrid: successful}
    vehicle: {climbable_step_m: 0.05}
    hybrid:
      replan_period_s: 0.5
      takeoff_lookahead_m: 2.5
      map: {resolution_m: 0.25, radius_m: 12}
      astar: {air_cost_factor: 4, unknown_policy: occupied}
      client: {min_takeoff_top_clearance_m: 0.8, takeoff_height_m: 1.2}
      services: {landed_clearance_m: 0.35}
)");
  const auto s = loadSuiteFile(p);
  const auto& e = s.environments.at(0);
  EXPECT_EQ(e.modes,
            (std::vector<scenario::RunMode>{scenario::RunMode::Ground, scenario::RunMode::Hybrid}));
  EXPECT_EQ(e.expectedIn(scenario::RunMode::Hybrid), scenario::Status::Successful);
  EXPECT_EQ(e.expectedIn(scenario::RunMode::Ground), scenario::Status::Stuck);
  EXPECT_DOUBLE_EQ(e.vehicle.climbable_step_m, 0.05);
  EXPECT_DOUBLE_EQ(e.hybrid.replan_period_s, 0.5);
  EXPECT_DOUBLE_EQ(e.hybrid.takeoff_lookahead_m, 2.5);
  EXPECT_DOUBLE_EQ(e.hybrid.map.resolution_m, 0.25);
  EXPECT_DOUBLE_EQ(e.hybrid.map.radius_m, 12.0);
  EXPECT_DOUBLE_EQ(e.hybrid.astar.air_cost_factor, 4.0);
  EXPECT_EQ(e.hybrid.astar.unknown_policy, UnknownPolicy::Occupied);
  EXPECT_DOUBLE_EQ(e.hybrid.client.min_takeoff_top_clearance_m, 0.8);
  EXPECT_DOUBLE_EQ(*e.hybrid.client.takeoff_height_m, 1.2);
  EXPECT_DOUBLE_EQ(e.hybrid.services.landed_clearance_m, 0.35);

  const auto bad_mode = writeTemp("bad_mode.yaml", "environments:\n  - {name: a, modes: [swim]}\n");
  EXPECT_NE(errorOf(bad_mode).find("modes"), std::string::npos);
  EXPECT_NE(errorOf(bad_mode).find("swim"), std::string::npos);
  const auto bad_hybrid = writeTemp(
      "bad_hybrid.yaml", "environments:\n  - name: a\n    hybrid: {replan_period_s: -1}\n");
  const std::string msg = errorOf(bad_hybrid);
  EXPECT_NE(msg.find("bad_hybrid.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("replan_period_s"), std::string::npos) << msg;
  const auto bad_key = writeTemp("bad_hybrid_key.yaml",
                                 "environments:\n  - name: a\n    hybrid: {astar: {air: 2}}\n");
  EXPECT_NE(errorOf(bad_key).find("air"), std::string::npos);
}

TEST(ScenarioConfig, HybridGroundModelKeys) {
  const auto p = writeTemp("hybrid_ground.yaml", R"(
environments:
  - name: h
    builtin: step_up_down
    modes: [hybrid]
    hybrid:
      self_filter_radius_m: 0.5
      max_roll_step_m: 0.05
      unseen_ground_lookahead_m: 1.5
      unseen_ground_gap_m: 0.4
)");
  const scenario::Suite suite = loadSuiteFile(p);  // owns what `h` refers to
  const auto& h = suite.environments.at(0).hybrid;
  EXPECT_DOUBLE_EQ(h.self_filter_radius_m, 0.5);
  EXPECT_DOUBLE_EQ(h.max_roll_step_m, 0.05);
  EXPECT_DOUBLE_EQ(h.unseen_ground_lookahead_m, 1.5);
  EXPECT_DOUBLE_EQ(h.unseen_ground_gap_m, 0.4);
  const mission::HybridSetup defaults;
  EXPECT_DOUBLE_EQ(defaults.max_roll_step_m, 0.08);
  EXPECT_DOUBLE_EQ(defaults.unseen_ground_lookahead_m, 2.0);
  EXPECT_DOUBLE_EQ(defaults.unseen_ground_gap_m, 0.6);

  for (const char* bad : {"max_roll_step_m: -0.1", "unseen_ground_lookahead_m: 0",
                          "unseen_ground_gap_m: -1", "self_filter_radius_m: -0.2"}) {
    const auto f =
        writeTemp("bad_hybrid_ground.yaml",
                  std::string("environments:\n  - name: a\n    hybrid: {") + bad + "}\n");
    const std::string msg = errorOf(f);
    const std::string key(bad, std::string(bad).find(':'));
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
    EXPECT_NE(msg.find("bad_hybrid_ground.yaml:3"), std::string::npos) << msg;
  }
}

TEST(ScenarioConfig, HybridHysteresisAndUnknownCost) {
  const auto p = writeTemp("hybrid_hysteresis.yaml", R"(
environments:
  - name: h
    builtin: barrier_tunnel
    modes: [hybrid]
    hybrid:
      flying_unknown_cost_factor: 10
      hysteresis: {min_ground_dwell_s: 1, min_air_dwell_s: 3, burst_switches: 2,
                   switches_per_m: 0.25}
)");
  const auto suite = loadSuiteFile(p);
  const auto& h = suite.environments.at(0).hybrid;
  EXPECT_DOUBLE_EQ(h.flying_unknown_cost_factor, 10.0);
  EXPECT_DOUBLE_EQ(h.hysteresis.min_ground_dwell_s, 1.0);
  EXPECT_DOUBLE_EQ(h.hysteresis.min_air_dwell_s, 3.0);
  EXPECT_EQ(h.hysteresis.burst_switches, 2U);
  EXPECT_DOUBLE_EQ(h.hysteresis.switches_per_m, 0.25);
  const auto bad = writeTemp("bad_hysteresis.yaml",
                             "environments:\n  - name: a\n    hybrid: {hysteresis: "
                             "{burst_switches: 0}}\n");
  EXPECT_NE(errorOf(bad).find("burst_switches"), std::string::npos) << errorOf(bad);
}

TEST(ScenarioConfig, CaveGeneratorsAndApplicableModes) {
  const auto p = writeTemp("caves.yaml", R"(
environments:
  - name: a
    generator: {type: cave, length_m: 12, rubble_barrier: true, open_end: true, seed: 3}
    modes: applicable
  - name: b
    generator: {type: cave_family, seed: 7, resolution_m: 0.15}
)");
  const auto s = loadSuiteFile(p);
  EXPECT_TRUE(s.environments.at(0).modes_applicable);
  const auto& a = std::get<sim::CaveParams>(*s.environments.at(0).source.generator);
  EXPECT_DOUBLE_EQ(a.length_m, 12.0);
  EXPECT_TRUE(a.rubble_barrier);
  EXPECT_TRUE(a.open_end);
  const auto& b = std::get<sim::CaveFamilyParams>(*s.environments.at(1).source.generator);
  EXPECT_EQ(b.seed, 7U);
  EXPECT_FALSE(s.environments.at(1).modes_applicable);
  // A barrier requires flight: applicable modes are aerial and hybrid.
  const auto runs = scenario::prepareRuns(s);
  ASSERT_GE(runs.size(), 2U);
  EXPECT_EQ(runs.at(0).mode, scenario::RunMode::Aerial);
  EXPECT_EQ(runs.at(1).mode, scenario::RunMode::Hybrid);
  const auto bad = writeTemp("bad_cave.yaml",
                             "environments:\n  - name: a\n    generator: {type: cave, "
                             "width_m: 0.5}\n");
  EXPECT_NE(errorOf(bad).find("width_m"), std::string::npos) << errorOf(bad);
}

TEST(ScenarioConfig, TunnelNetworksAndTheExploreGoal) {
  const auto p = writeTemp("explore.yaml", R"(
environments:
  - name: a
    generator: {type: tunnel_network, length_m: 80, shaft_probability: 0, seed: 4}
    goal: {explore: {base: [0.5, 0, 0.2], battery: {capacity_j: 90000, initial_fraction: 0.8},
                     strategy: nearest_frontier, waypoint_lookahead_m: 2.5, goal_timeout_s: 12,
                     mission_lookahead_m: 5, time_limit_s: 300}}
  - name: b
    generator: {type: tunnel_network_family, seed: 9}
    goal: explore
)");
  const auto s = loadSuiteFile(p);
  const auto& a = std::get<sim::TunnelNetworkParams>(*s.environments.at(0).source.generator);
  EXPECT_DOUBLE_EQ(a.length_m, 80.0);
  EXPECT_DOUBLE_EQ(a.shaft_probability, 0.0);
  EXPECT_EQ(a.seed, 4U);
  const auto& x = s.environments.at(0).explore;
  ASSERT_TRUE(x.has_value());
  EXPECT_EQ(x->strategy, scenario::ExploreStrategy::NearestFrontier);
  ASSERT_TRUE(x->base.has_value());
  EXPECT_DOUBLE_EQ(x->base->x(), 0.5);
  EXPECT_DOUBLE_EQ(x->battery.capacity_j, 90000.0);
  EXPECT_DOUBLE_EQ(x->battery.initial_fraction, 0.8);
  EXPECT_DOUBLE_EQ(x->waypoint_lookahead_m, 2.5);
  EXPECT_DOUBLE_EQ(x->goal_timeout_s, 12.0);
  EXPECT_DOUBLE_EQ(x->mission_lookahead_m, 5.0);
  ASSERT_TRUE(x->time_limit_s.has_value());
  EXPECT_DOUBLE_EQ(*x->time_limit_s, 300.0);
  const auto& b =
      std::get<scenario::TunnelNetworkFamilyParams>(*s.environments.at(1).source.generator);
  EXPECT_EQ(b.seed, 9U);
  ASSERT_TRUE(s.environments.at(1).explore.has_value());
  EXPECT_EQ(s.environments.at(1).explore->strategy, scenario::ExploreStrategy::FrontierScore);
  EXPECT_FALSE(s.environments.at(1).explore->time_limit_s.has_value());
  for (const char* bad_goal :
       {"{explore: {strategy: greedy}}", "{explore: {battery: {capacity_j: -1}}}",
        "{explore: {stuck_s: 0}}", "{explore: {bogus: 1}}", "{explore: {time_limit_s: 0}}",
        "{explore: {mission_lookahead_m: -1}}", "explorer"}) {
    const auto bad =
        writeTemp("bad_explore.yaml",
                  std::string("environments:\n  - name: a\n    goal: ") + bad_goal + "\n");
    EXPECT_FALSE(errorOf(bad).empty()) << bad_goal;
  }
  const auto bad_net = writeTemp("bad_net.yaml",
                                 "environments:\n  - name: a\n    generator: {type: "
                                 "tunnel_network, width_m: 0.5}\n");
  EXPECT_NE(errorOf(bad_net).find("width_m"), std::string::npos) << errorOf(bad_net);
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
  check("bad_gen_type.yaml", "environments:\n  - {name: a, generator: {type: grotto}}\n", "type");
  check("dup.yaml", "environments:\n  - {name: corridor_2}\n  - {name: corridor_2}\n", "duplicate");
  check("neg_timeout.yaml", "environments:\n  - {name: corridor_2, timeout_s: -1}\n", "timeout_s");
  check("bad_planner.yaml",
        "environments:\n  - {name: corridor_2, planner: {planner: {kind: magic}}}\n", "kind");
  check("empty.yaml", "name: nothing\n", "environments");
}

TEST(ScenarioConfig, FloorAndHybridGenerators) {
  const auto p = writeTemp("floors.yaml", R"(
environments:
  - {name: r, generator: {type: rock_field, corridor: {width_m: 3}, field_length_m: 4, seed: 5,
                          spacing_m: 0.6, min_size_m: 0.3, max_size_m: 0.5, min_height_m: 0.2,
                          max_height_m: 0.4, max_tilt_deg: 10, field_start_m: 6}}
  - {name: l, generator: {type: low_ceiling, gap_m: 0.65, section_start_m: 5, section_length_m: 4}}
  - {name: s, generator: {type: step_up_down, step_height_m: 0.3, step_start_m: 6,
                          step_length_m: 5}}
  - {name: a, generator: {type: ramp, slope_deg: 9, rise_m: 0.8, ramp_start_m: 5}}
  - {name: g, generator: {type: gravel_bumps, max_bump_height_m: 0.03, bumps_per_m2: 5,
                          min_bump_height_m: 0.01, min_bump_radius_m: 0.1, max_bump_radius_m: 0.3,
                          patch_start_m: 6, patch_length_m: 4, mesh_resolution_m: 0.05, seed: 2}}
  - {name: v, generator: {type: vertical_shaft, upper_floor_m: 4, width_m: 2, lower_length_m: 8,
                          lower_height_m: 2, shaft_length_m: 2, upper_height_m: 2,
                          upper_length_m: 6}}
)");
  const auto s = loadSuiteFile(p);
  ASSERT_EQ(s.environments.size(), 6U);
  const auto params = [&](std::size_t i) { return *s.environments.at(i).source.generator; };
  EXPECT_EQ(scenario::generatorTypeName(params(0)), "rock_field");
  EXPECT_DOUBLE_EQ(std::get<sim::RockFieldParams>(params(0)).corridor.width_m, 3.0);
  EXPECT_EQ(std::get<sim::RockFieldParams>(params(0)).seed, 5U);
  EXPECT_DOUBLE_EQ(std::get<sim::LowCeilingParams>(params(1)).gap_m, 0.65);
  EXPECT_DOUBLE_EQ(std::get<sim::StepParams>(params(2)).step_height_m, 0.3);
  EXPECT_DOUBLE_EQ(std::get<sim::RampParams>(params(3)).slope_deg, 9.0);
  EXPECT_DOUBLE_EQ(std::get<sim::GravelBumpsParams>(params(4)).max_bump_height_m, 0.03);
  EXPECT_DOUBLE_EQ(std::get<sim::VerticalShaftParams>(params(5)).upper_floor_m, 4.0);
  for (const auto& type :
       {"rock_field", "low_ceiling", "step_up_down", "ramp", "gravel_bumps", "vertical_shaft"}) {
    const auto d = scenario::defaultGeneratorParams(type);
    ASSERT_TRUE(d.has_value()) << type;
    EXPECT_EQ(scenario::generatorTypeName(*d), type);
  }
  EXPECT_TRUE(scenario::generate(params(5)).requires_flight);
  EXPECT_TRUE(scenario::generate(params(1)).requires_rolling);

  const auto check = [](const std::string& name, const std::string& text,
                        const std::string& needle) {
    const std::string msg = errorOf(writeTemp(name, text));
    EXPECT_NE(msg.find(needle), std::string::npos) << name << ": " << msg;
    EXPECT_NE(msg.find(name + ":"), std::string::npos) << name << ": " << msg;
  };
  check("bad_gap.yaml", "environments:\n  - {name: a, generator: {type: low_ceiling, gap_m: 2}}\n",
        "gap_m");
  check("bad_ramp_key.yaml",
        "environments:\n  - {name: a, generator: {type: ramp, angle_deg: 9}}\n", "angle_deg");
  check("bad_shaft.yaml",
        "environments:\n  - {name: a, generator: {type: vertical_shaft, upper_floor_m: 1}}\n",
        "upper_floor_m");
}

TEST(ScenarioConfig, PoleFieldGenerator) {
  const auto p = writeTemp("poles.yaml", R"(
environments:
  - {name: r, generator: {type: pole_field, placement: random, obstacles_per_m2: 0.3, seed: 7}}
  - {name: l, generator: {type: pole_field, placement: lattice, spacing_m: 0.8, fill: 0.4,
                          jitter_m: 0.02, min_gap_m: 0.55, seed: 2}}
  - {name: b, generator: {type: pole_field, shape: rubble, obstacles_per_m2: 0.2, min_size_m: 0.3,
                          max_size_m: 0.4, min_height_m: 0.4, max_height_m: 0.6}}
)");
  const auto s = loadSuiteFile(p);
  ASSERT_EQ(s.environments.size(), 3U);
  const auto params = [&](std::size_t i) {
    return std::get<sim::PoleFieldParams>(*s.environments.at(i).source.generator);
  };
  EXPECT_EQ(params(0).placement, sim::PoleFieldParams::Placement::Random);
  EXPECT_DOUBLE_EQ(params(0).obstacles_per_m2, 0.3);
  EXPECT_EQ(params(0).seed, 7U);
  EXPECT_EQ(params(1).placement, sim::PoleFieldParams::Placement::Lattice);
  EXPECT_DOUBLE_EQ(params(1).spacing_m, 0.8);
  EXPECT_DOUBLE_EQ(params(1).jitter_m, 0.02);
  EXPECT_EQ(params(2).shape, sim::PoleFieldParams::Shape::Rubble);
  EXPECT_DOUBLE_EQ(params(2).max_height_m, 0.6);
  EXPECT_TRUE(scenario::generate(*s.environments.at(0).source.generator).goal_point.has_value());

  const auto check = [](const std::string& name, const std::string& text,
                        const std::string& needle) {
    const std::string msg = errorOf(writeTemp(name, text));
    EXPECT_NE(msg.find(needle), std::string::npos) << name << ": " << msg;
  };
  check("bad_placement.yaml",
        "environments:\n  - {name: a, generator: {type: pole_field, placement: hex}}\n",
        "placement");
  check("bad_spacing.yaml",
        "environments:\n  - {name: a, generator: {type: pole_field, placement: lattice, "
        "spacing_m: 0.5}}\n",
        "spacing_m");
}

// --set key.path=value: the scenario file's code reads it, into every environment.
std::string overrideError(scenario::Suite& suite, const std::string& text) {
  try {
    applySuiteOverride(suite, parseSuiteOverride(text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SuiteOverride, SetsEnvironmentSimAndSuiteOptions) {
  scenario::Suite s = loadSuiteFile(kData / "ok.yaml");
  ASSERT_FALSE(s.environments.empty());
  applySuiteOverride(s, parseSuiteOverride("timeout_s=7.5"));
  applySuiteOverride(s, parseSuiteOverride("planner.planner.kind=wall_follower"));
  applySuiteOverride(s, parseSuiteOverride("vehicle.body.radius_m=0.2"));
  applySuiteOverride(s, parseSuiteOverride("modes=[aerial]"));
  applySuiteOverride(s, parseSuiteOverride("sim.dt_s=0.02"));
  applySuiteOverride(s, parseSuiteOverride("seed=42"));
  for (const auto& e : s.environments) {
    EXPECT_DOUBLE_EQ(e.timeout_s, 7.5);
    EXPECT_EQ(e.planner.planner.kind, "wall_follower");
    EXPECT_DOUBLE_EQ(e.vehicle.body.radius_m, 0.2);
    EXPECT_EQ(e.modes, std::vector<scenario::RunMode>{scenario::RunMode::Aerial});
  }
  EXPECT_DOUBLE_EQ(s.sim.dt_s, 0.02);
  EXPECT_EQ(s.seed, 42U);
}

TEST(SuiteOverride, ErrorsNameTheKeyAndValueAndLeaveTheSuite) {
  scenario::Suite s = loadSuiteFile(kData / "ok.yaml");
  const double timeout = s.environments.front().timeout_s;
  EXPECT_EQ(overrideError(s, "timeout_s=abc"),
            "--set timeout_s=abc: timeout_s: expected a number (got 'abc')");
  EXPECT_NE(overrideError(s, "timeout_s=-1").find("--set timeout_s=-1: timeout_s: must be in (0, "),
            std::string::npos);
  EXPECT_NE(overrideError(s, "planner.planner.kind=foo")
                .find("planner.planner.kind: expected one of motion_primitives"),
            std::string::npos);
  EXPECT_NE(overrideError(s, "nope=1").find("--set nope=1: nope: unknown key"), std::string::npos);
  EXPECT_NE(overrideError(s, "builtin=corridor_2").find("builtin: unknown key"), std::string::npos);
  EXPECT_NE(overrideError(s, "sim.dt_s=1e-9").find("sim.dt_s: must be >= 0.0001"),
            std::string::npos);
  EXPECT_NE(overrideError(s, "lidar.rate_hz=1000").find("lidar.rate_hz: the period"),
            std::string::npos);
  EXPECT_NE(overrideError(s, "timeout_s=[1, 2").find("the value is not YAML"), std::string::npos);
  EXPECT_EQ(overrideError(s, "=1"), "--set: expected key.path=value (got '=1')");
  EXPECT_EQ(overrideError(s, "timeout_s"), "--set: expected key.path=value (got 'timeout_s')");
  EXPECT_NE(overrideError(s, "a..b=1").find("words of [A-Za-z0-9_]"), std::string::npos);
  EXPECT_EQ(overrideError(s, "timeout_s="), "--set: empty value (got 'timeout_s=')");
  EXPECT_DOUBLE_EQ(s.environments.front().timeout_s, timeout);
}

// vehicle.model and vehicle.dynamics (issue 18).
TEST(ScenarioConfig, VehicleModelDynamic) {
  const auto p = writeTemp("dynamic.yaml", R"(
environments:
  - name: d
    builtin: corridor_4
    vehicle:
      model: dynamic
      dynamics:
        mass_kg: 3.0
        inertia_kgm2: [0.04, 0.04, 0.06]
        thrust_rating: 0.6
        wheels: {friction_coefficient: 0.8}
        rolling: {pitch_p_gain_per_s2: 50}
)");
  const auto s = loadSuiteFile(p);
  const auto& v = s.environments.at(0).vehicle;
  EXPECT_EQ(v.model, scenario::VehicleModelKind::Dynamic);
  EXPECT_DOUBLE_EQ(v.dynamics.multirotor.mass_kg, 3.0);
  EXPECT_DOUBLE_EQ(v.dynamics.multirotor.inertia_kgm2.z(), 0.06);
  EXPECT_DOUBLE_EQ(v.dynamics.multirotor.thrust_rating, 0.6);
  EXPECT_DOUBLE_EQ(v.dynamics.wheels.friction_coefficient, 0.8);
  EXPECT_DOUBLE_EQ(v.dynamics.rolling.pitch_p_gain_per_s2, 50.0);
  const auto k = writeTemp("kinematic.yaml", "environments:\n  - {name: k, builtin: corridor_4}\n");
  EXPECT_EQ(loadSuiteFile(k).environments.at(0).vehicle.model,
            scenario::VehicleModelKind::Kinematic);
}

TEST(ScenarioConfig, VehicleDynamicsBadValuesNameTheKey) {
  const auto check = [](const std::string& name, const std::string& vehicle,
                        const std::string& needle) {
    const auto p = writeTemp(
        name, "environments:\n  - {name: a, builtin: corridor_4, vehicle: " + vehicle + "}\n");
    const std::string e = errorOf(p);
    EXPECT_NE(e.find(needle), std::string::npos) << name << ": " << e;
  };
  check("model.yaml", "{model: physical}", "kinematic, dynamic");
  check("mass.yaml", "{dynamics: {mass_kg: -1}}", "vehicle.dynamics.mass_kg");
  check("inertia.yaml", "{dynamics: {inertia_kgm2: [0.03, 0, 0.05]}}",
        "vehicle.dynamics.inertia_kgm2.y");
  check("rating.yaml", "{dynamics: {thrust_rating: 1.2}}", "vehicle.dynamics.thrust_rating");
  check("unstable.yaml", "{dynamics: {rolling: {pitch_i_gain_per_s3: 5000}}}",
        "vehicle.dynamics.rolling.pitch_i_gain_per_s3");
  check("unknown.yaml", "{dynamics: {mass: 2}}", "mass");
}

TEST(SuiteOverride, SetsTheVehicleModel) {
  scenario::Suite s = loadSuiteFile(kData / "ok.yaml");
  ASSERT_FALSE(s.environments.empty());
  applySuiteOverride(s, parseSuiteOverride("vehicle.model=dynamic"));
  EXPECT_EQ(s.environments.front().vehicle.model, scenario::VehicleModelKind::Dynamic);
  EXPECT_NE(overrideError(s, "vehicle.model=rigid").find("kinematic, dynamic"), std::string::npos);
}

// estimation: truth | ekf, or the mapping with the sensors and the filter (issue 18).
TEST(ScenarioConfig, EstimationScalarMappingAndDefaults) {
  const auto p = writeTemp("estimation.yaml", R"(
defaults:
  estimation: ekf
environments:
  - {name: a, builtin: corridor_4}
  - name: b
    builtin: corridor_4
    estimation:
      source: ekf
      use_encoders: false
      imu: {rate_hz: 400, accel_noise_density_mps2_sqrt_hz: 0.03}
      encoders: {rate_hz: 25, speed_noise_std_mps: 0.05}
      filter: {vio_position_std_m: 0.05, gate_probability: 0.99, max_vio_rejection_s: 3}
  - {name: c, builtin: corridor_4, estimation: truth}
)");
  const auto s = loadSuiteFile(p);
  const auto& a = s.environments.at(0).estimation;
  EXPECT_EQ(a.source, scenario::EstimationSource::Ekf);
  EXPECT_DOUBLE_EQ(a.imu.rate_hz, 200.0);
  EXPECT_TRUE(a.use_encoders);
  const auto& b = s.environments.at(1).estimation;
  EXPECT_EQ(b.source, scenario::EstimationSource::Ekf);
  EXPECT_FALSE(b.use_encoders);
  EXPECT_DOUBLE_EQ(b.imu.rate_hz, 400.0);
  EXPECT_DOUBLE_EQ(b.imu.accel_noise_density_mps2_sqrt_hz, 0.03);
  EXPECT_DOUBLE_EQ(b.encoders.rate_hz, 25.0);
  EXPECT_DOUBLE_EQ(b.encoders.speed_noise_std_mps, 0.05);
  EXPECT_DOUBLE_EQ(b.filter.vio_position_std_m, 0.05);
  EXPECT_DOUBLE_EQ(b.filter.gate_probability, 0.99);
  EXPECT_DOUBLE_EQ(b.filter.max_vio_rejection_s, 3.0);
  EXPECT_EQ(s.environments.at(2).estimation.source, scenario::EstimationSource::Truth);
  const auto k = writeTemp("default.yaml", "environments:\n  - {name: k, builtin: corridor_4}\n");
  EXPECT_EQ(loadSuiteFile(k).environments.at(0).estimation.source,
            scenario::EstimationSource::Truth);
}

TEST(ScenarioConfig, EstimationBadKeysAndValuesNameFileKeyAndValue) {
  const auto check = [](const std::string& name, const std::string& estimation,
                        const std::string& needle) {
    const auto p = writeTemp(
        name,
        "environments:\n  - {name: a, builtin: corridor_4, estimation: " + estimation + "}\n");
    const std::string e = errorOf(p);
    EXPECT_NE(e.find(needle), std::string::npos) << name << ": " << e;
    EXPECT_NE(e.find(name), std::string::npos) << name << ": " << e;
  };
  check("word.yaml", "kalman", "expected one of truth, ekf (got 'kalman')");
  check("source.yaml", "{source: ukf}", "estimation.source: expected one of truth, ekf");
  check("list.yaml", "[ekf]", "estimation: expected truth, ekf or a mapping");
  check("key.yaml", "{source: ekf, gps: {}}", "gps");
  check("imu_key.yaml", "{imu: {rate: 100}}", "rate");
  check("rate.yaml", "{imu: {rate_hz: 0}}", "estimation.imu.rate_hz must be > 0");
  check("noise.yaml", "{encoders: {speed_noise_std_mps: -1}}",
        "estimation.encoders.speed_noise_std_mps");
  check("gate.yaml", "{filter: {gate_probability: 1.5}}", "estimation.filter.gate_probability");
  check("number.yaml", "{filter: {vio_position_std_m: abc}}", "expected a number (got 'abc')");
}

TEST(SuiteOverride, SetsTheEstimationSource) {
  scenario::Suite s = loadSuiteFile(kData / "ok.yaml");
  ASSERT_FALSE(s.environments.empty());
  applySuiteOverride(s, parseSuiteOverride("estimation=ekf"));
  EXPECT_EQ(s.environments.front().estimation.source, scenario::EstimationSource::Ekf);
  applySuiteOverride(s, parseSuiteOverride("estimation.filter.max_position_std_m=2"));
  EXPECT_DOUBLE_EQ(s.environments.front().estimation.filter.max_position_std_m, 2.0);
  EXPECT_NE(overrideError(s, "estimation=perfect")
                .find("--set estimation=perfect: estimation: "
                      "expected one of truth, ekf"),
            std::string::npos)
      << overrideError(s, "estimation=perfect");
}

}  // namespace
}  // namespace burrow::config
