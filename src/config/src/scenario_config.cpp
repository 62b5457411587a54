#include "burrow/config/scenario_config.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "burrow/config/planner_config.hpp"
#include "burrow/config/vehicle_config.hpp"
#include "burrow/core/angles.hpp"
#include "burrow/core/transform.hpp"

namespace burrow::config {
namespace {

using scenario::ScenarioEnvironment;
using scenario::Status;

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};

void readCorridor(const YamlNode& n, sim::CorridorParams& p) {
  n.read("width_m", p.width_m);
  n.read("length_m", p.length_m);
  n.read("height_m", p.height_m);
}

void readNestedCorridor(const YamlNode& n, sim::CorridorParams& p) {
  if (auto c = n.optionalChild("corridor")) {
    c->rejectUnknownKeys({"width_m", "length_m", "height_m"});
    readCorridor(*c, p);
  }
}

/// Reads the generator parameters (every key but `type`) into `params`, then validates them.
void readGenerator(const YamlNode& n, scenario::GeneratorParams& params) {
  std::visit(
      Overloaded{
          [&](sim::CorridorParams& p) {
            n.rejectUnknownKeys({"type", "width_m", "length_m", "height_m"});
            readCorridor(n, p);
          },
          [&](sim::CornerParams& p) {
            n.rejectUnknownKeys({"type", "angle_deg", "width_m", "leg1_m", "leg2_m", "height_m"});
            n.read("angle_deg", p.angle_deg);
            n.read("width_m", p.width_m);
            n.read("leg1_m", p.leg1_m);
            n.read("leg2_m", p.leg2_m);
            n.read("height_m", p.height_m);
          },
          [&](sim::CurveParams& p) {
            n.rejectUnknownKeys({"type", "radius_m", "sweep_deg", "width_m", "lead_m", "height_m"});
            n.read("radius_m", p.radius_m);
            n.read("sweep_deg", p.sweep_deg);
            n.read("width_m", p.width_m);
            n.read("lead_m", p.lead_m);
            n.read("height_m", p.height_m);
          },
          [&](sim::SinusoidMazeParams& p) {
            n.rejectUnknownKeys({"type", "length_m", "amplitude_m", "wavelength_m", "width_m",
                                 "height_m", "doorway_width_m", "narrow_width_m", "narrow_length_m",
                                 "pillar_radius_m", "station_spacing_m", "seed"});
            n.read("length_m", p.length_m);
            n.read("amplitude_m", p.amplitude_m);
            n.read("wavelength_m", p.wavelength_m);
            n.read("width_m", p.width_m);
            n.read("height_m", p.height_m);
            n.read("doorway_width_m", p.doorway_width_m);
            n.read("narrow_width_m", p.narrow_width_m);
            n.read("narrow_length_m", p.narrow_length_m);
            n.read("pillar_radius_m", p.pillar_radius_m);
            n.read("station_spacing_m", p.station_spacing_m);
            n.read("seed", p.seed);
          },
          [&](sim::VerticalSinusoidParams& p) {
            n.rejectUnknownKeys({"type", "length_m", "width_m", "height_m", "path_amplitude_m",
                                 "path_wavelength_m", "obstacle_height_m", "obstacle_depth_m",
                                 "spacing_m", "seed"});
            n.read("length_m", p.length_m);
            n.read("width_m", p.width_m);
            n.read("height_m", p.height_m);
            n.read("path_amplitude_m", p.path_amplitude_m);
            n.read("path_wavelength_m", p.path_wavelength_m);
            n.read("obstacle_height_m", p.obstacle_height_m);
            n.read("obstacle_depth_m", p.obstacle_depth_m);
            n.read("spacing_m", p.spacing_m);
            n.read("seed", p.seed);
          },
          [&](sim::JunctionParams& p) {
            n.rejectUnknownKeys(
                {"type", "y_shape", "arm_angle_deg", "width_m", "stem_m", "arm_m", "height_m"});
            n.read("y_shape", p.y_shape);
            n.read("arm_angle_deg", p.arm_angle_deg);
            n.read("width_m", p.width_m);
            n.read("stem_m", p.stem_m);
            n.read("arm_m", p.arm_m);
            n.read("height_m", p.height_m);
          },
          [&](sim::MultiPathParams& p) {
            n.rejectUnknownKeys({"type", "entry_m", "loop_length_m", "wide_width_m",
                                 "medium_width_m", "narrow_width_m", "block_width_m", "width_m",
                                 "height_m"});
            n.read("entry_m", p.entry_m);
            n.read("loop_length_m", p.loop_length_m);
            n.read("wide_width_m", p.wide_width_m);
            n.read("medium_width_m", p.medium_width_m);
            n.read("narrow_width_m", p.narrow_width_m);
            n.read("block_width_m", p.block_width_m);
            n.read("width_m", p.width_m);
            n.read("height_m", p.height_m);
          },
          [&](sim::RoughTunnelParams& p) {
            n.rejectUnknownKeys({"type", "length_m", "width_m", "height_m", "winding_amplitude_m",
                                 "winding_wavelength_m", "roughness_m", "feature_size_m",
                                 "wall_resolution_m", "seed"});
            n.read("length_m", p.length_m);
            n.read("width_m", p.width_m);
            n.read("height_m", p.height_m);
            n.read("winding_amplitude_m", p.winding_amplitude_m);
            n.read("winding_wavelength_m", p.winding_wavelength_m);
            n.read("roughness_m", p.roughness_m);
            n.read("feature_size_m", p.feature_size_m);
            n.read("wall_resolution_m", p.wall_resolution_m);
            n.read("seed", p.seed);
          },
          [&](sim::DustyTunnelParams& p) {
            n.rejectUnknownKeys(
                {"type", "corridor", "clouds", "cloud_radius_m", "density", "seed"});
            readNestedCorridor(n, p.corridor);
            n.read("clouds", p.clouds);
            n.read("cloud_radius_m", p.cloud_radius_m);
            n.read("density", p.density);
            n.read("seed", p.seed);
          },
          [&](sim::BarrierTunnelParams& p) {
            n.rejectUnknownKeys(
                {"type", "corridor", "barrier_x_m", "barrier_height_m", "barrier_thickness_m"});
            readNestedCorridor(n, p.corridor);
            n.read("barrier_x_m", p.barrier_x_m);
            n.read("barrier_height_m", p.barrier_height_m);
            n.read("barrier_thickness_m", p.barrier_thickness_m);
          },
          [&](sim::RockFieldParams& p) {
            n.rejectUnknownKeys({"type", "corridor", "field_start_m", "field_length_m",
                                 "spacing_m", "min_size_m", "max_size_m", "min_height_m",
                                 "max_height_m", "max_tilt_deg", "seed"});
            readNestedCorridor(n, p.corridor);
            n.read("field_start_m", p.field_start_m);
            n.read("field_length_m", p.field_length_m);
            n.read("spacing_m", p.spacing_m);
            n.read("min_size_m", p.min_size_m);
            n.read("max_size_m", p.max_size_m);
            n.read("min_height_m", p.min_height_m);
            n.read("max_height_m", p.max_height_m);
            n.read("max_tilt_deg", p.max_tilt_deg);
            n.read("seed", p.seed);
          },
          [&](sim::LowCeilingParams& p) {
            n.rejectUnknownKeys({"type", "corridor", "section_start_m", "section_length_m", "gap_m"});
            readNestedCorridor(n, p.corridor);
            n.read("section_start_m", p.section_start_m);
            n.read("section_length_m", p.section_length_m);
            n.read("gap_m", p.gap_m);
          },
          [&](sim::StepParams& p) {
            n.rejectUnknownKeys(
                {"type", "corridor", "step_start_m", "step_length_m", "step_height_m"});
            readNestedCorridor(n, p.corridor);
            n.read("step_start_m", p.step_start_m);
            n.read("step_length_m", p.step_length_m);
            n.read("step_height_m", p.step_height_m);
          },
          [&](sim::RampParams& p) {
            n.rejectUnknownKeys({"type", "corridor", "ramp_start_m", "slope_deg", "rise_m"});
            readNestedCorridor(n, p.corridor);
            n.read("ramp_start_m", p.ramp_start_m);
            n.read("slope_deg", p.slope_deg);
            n.read("rise_m", p.rise_m);
          },
          [&](sim::GravelBumpsParams& p) {
            n.rejectUnknownKeys({"type", "corridor", "patch_start_m", "patch_length_m",
                                 "min_bump_height_m", "max_bump_height_m", "min_bump_radius_m",
                                 "max_bump_radius_m", "bumps_per_m2", "mesh_resolution_m",
                                 "seed"});
            readNestedCorridor(n, p.corridor);
            n.read("patch_start_m", p.patch_start_m);
            n.read("patch_length_m", p.patch_length_m);
            n.read("min_bump_height_m", p.min_bump_height_m);
            n.read("max_bump_height_m", p.max_bump_height_m);
            n.read("min_bump_radius_m", p.min_bump_radius_m);
            n.read("max_bump_radius_m", p.max_bump_radius_m);
            n.read("bumps_per_m2", p.bumps_per_m2);
            n.read("mesh_resolution_m", p.mesh_resolution_m);
            n.read("seed", p.seed);
          },
          [&](sim::VerticalShaftParams& p) {
            n.rejectUnknownKeys({"type", "width_m", "lower_length_m", "lower_height_m",
                                 "shaft_length_m", "upper_floor_m", "upper_height_m",
                                 "upper_length_m"});
            n.read("width_m", p.width_m);
            n.read("lower_length_m", p.lower_length_m);
            n.read("lower_height_m", p.lower_height_m);
            n.read("shaft_length_m", p.shaft_length_m);
            n.read("upper_floor_m", p.upper_floor_m);
            n.read("upper_height_m", p.upper_height_m);
            n.read("upper_length_m", p.upper_length_m);
          },
          [&](sim::PoleFieldParams& p) {
            n.rejectUnknownKeys({"type",
                                 "placement",
                                 "shape",
                                 "width_m",
                                 "height_m",
                                 "goal_distance_m",
                                 "clear_radius_m",
                                 "pole_radius_m",
                                 "obstacles_per_m2",
                                 "min_gap_m",
                                 "spacing_m",
                                 "fill",
                                 "jitter_m",
                                 "min_size_m",
                                 "max_size_m",
                                 "min_height_m",
                                 "max_height_m",
                                 "goal_tolerance_m",
                                 "body_radius_m",
                                 "oracle_resolution_m",
                                 "max_draws",
                                 "seed"});
            using PF = sim::PoleFieldParams;
            n.readEnum(
                "placement", p.placement,
                [](std::string_view t) -> std::optional<PF::Placement> {
                  if (t == "random") return PF::Placement::Random;
                  if (t == "lattice") return PF::Placement::Lattice;
                  return std::nullopt;
                },
                "random, lattice");
            n.readEnum(
                "shape", p.shape,
                [](std::string_view t) -> std::optional<PF::Shape> {
                  if (t == "pole") return PF::Shape::Pole;
                  if (t == "rubble") return PF::Shape::Rubble;
                  return std::nullopt;
                },
                "pole, rubble");
            n.read("width_m", p.width_m);
            n.read("height_m", p.height_m);
            n.read("goal_distance_m", p.goal_distance_m);
            n.read("clear_radius_m", p.clear_radius_m);
            n.read("pole_radius_m", p.pole_radius_m);
            n.read("obstacles_per_m2", p.obstacles_per_m2);
            n.read("min_gap_m", p.min_gap_m);
            n.read("spacing_m", p.spacing_m);
            n.read("fill", p.fill);
            n.read("jitter_m", p.jitter_m);
            n.read("min_size_m", p.min_size_m);
            n.read("max_size_m", p.max_size_m);
            n.read("min_height_m", p.min_height_m);
            n.read("max_height_m", p.max_height_m);
            n.read("goal_tolerance_m", p.goal_tolerance_m);
            n.read("body_radius_m", p.body_radius_m);
            n.read("oracle_resolution_m", p.oracle_resolution_m);
            n.read("max_draws", p.max_draws);
            n.read("seed", p.seed);
          },
          [&](sim::CaveParams& p) {
            n.rejectUnknownKeys({"type", "length_m", "width_m", "height_m", "arch_fraction",
                                 "max_turn_deg_per_m", "max_slope_deg", "wall_noise_m",
                                 "feature_size_m", "floor_bump_m", "floor_bump_size_m",
                                 "rubble_rocks", "rubble_max_height_m", "rubble_barrier",
                                 "min_passage_m", "overhang", "overhang_clearance_m", "junction",
                                 "upper_level", "open_end", "resolution_m", "seed"});
            n.read("length_m", p.length_m);
            n.read("width_m", p.width_m);
            n.read("height_m", p.height_m);
            n.read("arch_fraction", p.arch_fraction);
            n.read("max_turn_deg_per_m", p.max_turn_deg_per_m);
            n.read("max_slope_deg", p.max_slope_deg);
            n.read("wall_noise_m", p.wall_noise_m);
            n.read("feature_size_m", p.feature_size_m);
            n.read("floor_bump_m", p.floor_bump_m);
            n.read("floor_bump_size_m", p.floor_bump_size_m);
            n.read("rubble_rocks", p.rubble_rocks);
            n.read("rubble_max_height_m", p.rubble_max_height_m);
            n.read("rubble_barrier", p.rubble_barrier);
            n.read("min_passage_m", p.min_passage_m);
            n.read("overhang", p.overhang);
            n.read("overhang_clearance_m", p.overhang_clearance_m);
            n.read("junction", p.junction);
            n.read("upper_level", p.upper_level);
            n.read("open_end", p.open_end);
            n.read("resolution_m", p.resolution_m);
            n.read("seed", p.seed);
          },
          [&](sim::CaveFamilyParams& p) {
            n.rejectUnknownKeys({"type", "seed", "resolution_m"});
            n.read("seed", p.seed);
            n.read("resolution_m", p.resolution_m);
          },
          [&](sim::TunnelNetworkParams& p) {
            n.rejectUnknownKeys({"type", "length_m", "spacing_m", "width_m", "height_m",
                                 "max_levels", "level_height_m", "loop_probability",
                                 "shaft_probability", "ramp_probability", "ramp_rise_m",
                                 "max_ramp_steps", "low_ceiling_probability", "low_ceiling_m",
                                 "rubble_probability", "rubble_rocks", "rubble_max_height_m",
                                 "centreline_height_m", "seed"});
            n.read("length_m", p.length_m);
            n.read("spacing_m", p.spacing_m);
            n.read("width_m", p.width_m);
            n.read("height_m", p.height_m);
            n.read("max_levels", p.max_levels);
            n.read("level_height_m", p.level_height_m);
            n.read("loop_probability", p.loop_probability);
            n.read("shaft_probability", p.shaft_probability);
            n.read("ramp_probability", p.ramp_probability);
            n.read("ramp_rise_m", p.ramp_rise_m);
            n.read("max_ramp_steps", p.max_ramp_steps);
            n.read("low_ceiling_probability", p.low_ceiling_probability);
            n.read("low_ceiling_m", p.low_ceiling_m);
            n.read("rubble_probability", p.rubble_probability);
            n.read("rubble_rocks", p.rubble_rocks);
            n.read("rubble_max_height_m", p.rubble_max_height_m);
            n.read("centreline_height_m", p.centreline_height_m);
            n.read("seed", p.seed);
          },
          [&](scenario::TunnelNetworkFamilyParams& p) {
            n.rejectUnknownKeys({"type", "seed"});
            n.read("seed", p.seed);
          },
      },
      params);
  std::visit([&](const auto& p) { n.validate(p); }, params);
}

/// The value under `key` as written, for "(got '...')"; a number %g-formatted when the key is not
/// in this node (the value came from a default).
std::string gotText(const YamlNode& n, std::string_view key, double value) {
  std::string t = n.text(key);
  return t.empty() ? formatNumber(value) : t;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& s : names) {
    out += out.empty() ? "" : ", ";
    out += s;
  }
  return out;
}

Transform3 readPose(const YamlNode& n) {
  n.rejectUnknownKeys({"xyz", "rpy_deg"});
  Vec3 xyz = Vec3::Zero();
  Vec3 rpy = Vec3::Zero();
  n.read("xyz", xyz);
  n.read("rpy_deg", rpy);
  return makeTransform({deg2rad(rpy.x()), deg2rad(rpy.y()), deg2rad(rpy.z())}, xyz);
}

std::pair<double, double> readRange(const YamlNode& n, std::string_view key) {
  std::vector<double> v;
  n.read(key, v);
  if (v.size() != 2 || v[1] < v[0]) {
    n.fail(key, "expected [min, max] with min <= max");
  }
  return {v[0], v[1]};
}

Status readStatus(const YamlNode& n, std::string_view key) {
  Status s = Status::Successful;
  n.readEnum(key, s, scenario::parseStatus,
             "successful, stuck, collided, timeout, in_progress, incomplete, not_testing");
  return s;
}

scenario::RunMode parseModeOrFail(const YamlNode& parent, std::string_view key,
                                  const std::string& text) {
  auto m = scenario::parseRunMode(text);
  if (!m) {
    parent.fail(key, "expected ground, aerial or hybrid", text);
  }
  return *m;
}

void readLidar(const YamlNode& n, sim::LidarParams& p) {
  n.rejectUnknownKeys({"rings", "min_elevation_deg", "max_elevation_deg", "azimuth_steps",
                       "horizontal_fov_deg", "rate_hz", "min_range_m", "max_range_m",
                       "range_noise_std_m", "dual_return"});
  n.read("rings", p.rings);
  n.readDegrees("min_elevation_deg", p.min_elevation_rad);
  n.readDegrees("max_elevation_deg", p.max_elevation_rad);
  n.read("azimuth_steps", p.azimuth_steps);
  n.readDegrees("horizontal_fov_deg", p.horizontal_fov_rad);
  n.read("rate_hz", p.rate_hz);
  n.read("min_range_m", p.min_range_m);
  n.read("max_range_m", p.max_range_m);
  n.read("range_noise_std_m", p.range_noise_std_m);
  n.read("dual_return", p.dual_return);
  n.validate(p);
}

void readOdometry(const YamlNode& n, sim::OdometryNoiseParams& p) {
  n.rejectUnknownKeys({"rate_hz", "position_noise_std_m", "yaw_noise_std_deg",
                       "velocity_noise_std_mps", "drift_mps", "yaw_drift_deg_s", "dropouts",
                       "jumps"});
  n.read("rate_hz", p.rate_hz);
  n.read("position_noise_std_m", p.position_noise_std_m);
  n.readDegrees("yaw_noise_std_deg", p.yaw_noise_std_rad);
  n.read("velocity_noise_std_mps", p.velocity_noise_std_mps);
  n.read("drift_mps", p.drift_mps);
  n.readDegrees("yaw_drift_deg_s", p.yaw_drift_rad_s);
  if (auto d = n.optionalChild("dropouts")) {
    p.dropouts.clear();
    for (const auto& e : d->elements()) {
      e.rejectUnknownKeys({"start_s", "end_s"});
      sim::OdometryNoiseParams::Interval iv;
      e.read("start_s", iv.start_s);
      e.read("end_s", iv.end_s);
      if (!(iv.end_s > iv.start_s)) {
        e.fail("end_s", "must be > start_s", gotText(e, "end_s", iv.end_s));
      }
      p.dropouts.push_back(iv);
    }
  }
  if (auto j = n.optionalChild("jumps")) {
    p.jumps.clear();
    for (const auto& e : j->elements()) {
      e.rejectUnknownKeys({"time_s", "offset_m", "yaw_deg"});
      sim::OdometryNoiseParams::Jump jump;
      e.read("time_s", jump.time_s);
      e.read("offset_m", jump.offset_m);
      e.readDegrees("yaw_deg", jump.yaw_rad);
      p.jumps.push_back(jump);
    }
  }
  try {
    p.validate("odometry");
  } catch (const std::exception& e) {
    n.failValidation(e);
  }
}

// vehicle.dynamics (issue 18): the dynamic model's physical parameters and rolling gains.
void readVehicleDynamics(const YamlNode& d, control::DynamicVehicleParams& p) {
  d.rejectUnknownKeys({"mass_kg", "inertia_kgm2", "thrust_rating", "physics_step_s",
                       "landing_speed_mps", "max_feed_forward_accel_mps2", "wheels", "rolling"});
  d.read("mass_kg", p.multirotor.mass_kg);
  d.read("inertia_kgm2", p.multirotor.inertia_kgm2);
  d.read("thrust_rating", p.multirotor.thrust_rating);
  d.read("physics_step_s", p.physics_step_s);
  d.read("landing_speed_mps", p.landing_speed_mps);
  d.read("max_feed_forward_accel_mps2", p.max_feed_forward_accel_mps2);
  if (auto w = d.optionalChild("wheels")) {
    w->rejectUnknownKeys({"normal_stiffness_n_per_m", "normal_damping_n_s_per_m",
                          "rolling_resistance", "friction_coefficient", "lateral_stiffness_n_per_m",
                          "lateral_damping_n_s_per_m"});
    w->read("normal_stiffness_n_per_m", p.wheels.normal_stiffness_n_per_m);
    w->read("normal_damping_n_s_per_m", p.wheels.normal_damping_n_s_per_m);
    w->read("rolling_resistance", p.wheels.rolling_resistance);
    w->read("friction_coefficient", p.wheels.friction_coefficient);
    w->read("lateral_stiffness_n_per_m", p.wheels.lateral_stiffness_n_per_m);
    w->read("lateral_damping_n_s_per_m", p.wheels.lateral_damping_n_s_per_m);
  }
  if (auto r = d.optionalChild("rolling")) {
    auto& g = p.rolling;
    r->rejectUnknownKeys({"position_gain_per_s", "yaw_p_gain_per_s2", "yaw_d_gain_per_s",
                          "velocity_gain_per_s", "velocity_i_gain_per_s2",
                          "velocity_integral_limit_mps2", "pitch_p_gain_per_s2",
                          "pitch_d_gain_per_s", "pitch_i_gain_per_s3",
                          "pitch_integral_limit_radps2", "max_speed_mps", "max_pitch_rad",
                          "thrust_fraction_of_weight", "heading_deadband_m", "max_yaw_lead_rad"});
    r->read("position_gain_per_s", g.position_gain_per_s);
    r->read("yaw_p_gain_per_s2", g.yaw_p_gain_per_s2);
    r->read("yaw_d_gain_per_s", g.yaw_d_gain_per_s);
    r->read("velocity_gain_per_s", g.velocity_gain_per_s);
    r->read("velocity_i_gain_per_s2", g.velocity_i_gain_per_s2);
    r->read("velocity_integral_limit_mps2", g.velocity_integral_limit_mps2);
    r->read("pitch_p_gain_per_s2", g.pitch_p_gain_per_s2);
    r->read("pitch_d_gain_per_s", g.pitch_d_gain_per_s);
    r->read("pitch_i_gain_per_s3", g.pitch_i_gain_per_s3);
    r->read("pitch_integral_limit_radps2", g.pitch_integral_limit_radps2);
    r->read("max_speed_mps", g.max_speed_mps);
    r->read("max_pitch_rad", g.max_pitch_rad);
    r->read("thrust_fraction_of_weight", g.thrust_fraction_of_weight);
    r->read("heading_deadband_m", g.heading_deadband_m);
    r->read("max_yaw_lead_rad", g.max_yaw_lead_rad);
  }
  try {
    // Prefixes as the file spells the keys: vehicle.dynamics.mass_kg, ...wheels..., ...rolling...
    p.multirotor.validate("vehicle.dynamics");
    p.wheels.validate("vehicle.dynamics.wheels");
    p.rolling.validate("vehicle.dynamics.rolling");
    p.validate("vehicle.dynamics");
  } catch (const std::exception& e) {
    d.failValidation(e);
  }
}

// estimation (issue 18): `truth | ekf`, or a mapping with `source` and the sensors and filter.
void readEstimation(const YamlNode& parent, scenario::EstimationSetup& e) {
  const auto parse = [](std::string_view t) -> std::optional<scenario::EstimationSource> {
    if (t == "truth") return scenario::EstimationSource::Truth;
    if (t == "ekf") return scenario::EstimationSource::Ekf;
    return std::nullopt;
  };
  const YamlNode n = parent.child("estimation");
  if (n.isScalar()) {
    parent.readEnum("estimation", e.source, parse, "truth, ekf");
    return;
  }
  if (!n.isMap()) {
    parent.fail("estimation", "expected truth, ekf or a mapping (source, imu, encoders, filter)");
  }
  n.rejectUnknownKeys(
      {"source", "imu", "encoders", "use_encoders", "output_time_constant_s", "filter"});
  n.readEnum("source", e.source, parse, "truth, ekf");
  n.read("use_encoders", e.use_encoders);
  n.read("output_time_constant_s", e.output_time_constant_s);
  if (auto i = n.optionalChild("imu")) {
    i->rejectUnknownKeys(
        {"rate_hz", "gyro_noise_density_rad_s_sqrt_hz", "accel_noise_density_mps2_sqrt_hz",
         "gyro_bias_random_walk_rad_s2_sqrt_hz", "accel_bias_random_walk_mps3_sqrt_hz",
         "gyro_bias_initial_std_rad_s", "accel_bias_initial_std_mps2"});
    i->read("rate_hz", e.imu.rate_hz);
    i->read("gyro_noise_density_rad_s_sqrt_hz", e.imu.gyro_noise_density_rad_s_sqrt_hz);
    i->read("accel_noise_density_mps2_sqrt_hz", e.imu.accel_noise_density_mps2_sqrt_hz);
    i->read("gyro_bias_random_walk_rad_s2_sqrt_hz", e.imu.gyro_bias_random_walk_rad_s2_sqrt_hz);
    i->read("accel_bias_random_walk_mps3_sqrt_hz", e.imu.accel_bias_random_walk_mps3_sqrt_hz);
    i->read("gyro_bias_initial_std_rad_s", e.imu.gyro_bias_initial_std_rad_s);
    i->read("accel_bias_initial_std_mps2", e.imu.accel_bias_initial_std_mps2);
  }
  if (auto c = n.optionalChild("encoders")) {
    c->rejectUnknownKeys({"rate_hz", "speed_noise_std_mps", "yaw_rate_noise_std_rad_s"});
    c->read("rate_hz", e.encoders.rate_hz);
    c->read("speed_noise_std_mps", e.encoders.speed_noise_std_mps);
    c->read("yaw_rate_noise_std_rad_s", e.encoders.yaw_rate_noise_std_rad_s);
  }
  if (auto f = n.optionalChild("filter")) {
    auto& p = e.filter;
    f->rejectUnknownKeys({"vio_position_std_m", "vio_roll_pitch_std_rad", "vio_yaw_std_rad",
                          "vio_velocity_std_mps", "use_vio_velocity", "no_sideslip_std_mps",
                          "initial_velocity_std_mps", "gate_probability", "max_vio_rejection_s",
                          "max_position_std_m"});
    f->read("vio_position_std_m", p.vio_position_std_m);
    f->read("vio_roll_pitch_std_rad", p.vio_roll_pitch_std_rad);
    f->read("vio_yaw_std_rad", p.vio_yaw_std_rad);
    f->read("vio_velocity_std_mps", p.vio_velocity_std_mps);
    f->read("use_vio_velocity", p.use_vio_velocity);
    f->read("no_sideslip_std_mps", p.no_sideslip_std_mps);
    f->read("initial_velocity_std_mps", p.initial_velocity_std_mps);
    f->read("gate_probability", p.gate_probability);
    f->read("max_vio_rejection_s", p.max_vio_rejection_s);
    f->read("max_position_std_m", p.max_position_std_m);
  }
  try {
    e.validate("estimation");
  } catch (const std::exception& error) {
    n.failValidation(error);
  }
}

void readVehicle(const YamlNode& n, scenario::VehicleSetup& v) {
  n.rejectUnknownKeys({"body", "kinematics", "energy", "wheel_crop_margin_m", "climbable_step_m",
                       "model", "dynamics"});
  n.readEnum(
      "model", v.model,
      [](std::string_view t) -> std::optional<scenario::VehicleModelKind> {
        if (t == "kinematic") return scenario::VehicleModelKind::Kinematic;
        if (t == "dynamic") return scenario::VehicleModelKind::Dynamic;
        return std::nullopt;
      },
      "kinematic, dynamic");
  if (auto d = n.optionalChild("dynamics")) {
    readVehicleDynamics(*d, v.dynamics);
  }
  if (auto b = n.optionalChild("body")) {
    readVehicleBody(*b, v.body);
  }
  if (auto k = n.optionalChild("kinematics")) {
    k->rejectUnknownKeys({"horizon_s", "max_yaw_rate_rad_s", "max_vertical_speed_mps",
                          "max_speed_mps", "wheel_radius_m", "limit_ground_yaw_rate"});
    k->read("horizon_s", v.kinematics.horizon_s);
    k->read("max_yaw_rate_rad_s", v.kinematics.max_yaw_rate_rad_s);
    k->read("max_vertical_speed_mps", v.kinematics.max_vertical_speed_mps);
    k->read("max_speed_mps", v.kinematics.max_speed_mps);
    k->read("wheel_radius_m", v.kinematics.wheel_radius_m);
    k->read("limit_ground_yaw_rate", v.kinematics.limit_ground_yaw_rate);
    try {
      v.kinematics.validate("vehicle.kinematics");
    } catch (const std::exception& e) {
      k->failValidation(e);
    }
  }
  if (auto e = n.optionalChild("energy")) {
    readEnergyParams(*e, v.energy);
  }
  n.read("wheel_crop_margin_m", v.wheel_crop_margin_m);
  if (v.wheel_crop_margin_m < 0.0) {
    n.fail("wheel_crop_margin_m", "must be >= 0",
           gotText(n, "wheel_crop_margin_m", v.wheel_crop_margin_m));
  }
  n.read("climbable_step_m", v.climbable_step_m);
  if (!(v.climbable_step_m >= 0.0 && v.climbable_step_m < 2.0 * v.body.half_height_m)) {
    n.fail("climbable_step_m", "must be in [0, 2 * body.half_height_m)",
           gotText(n, "climbable_step_m", v.climbable_step_m));
  }
}

}  // namespace

void readEnvironmentOptions(const YamlNode& n, ScenarioEnvironment& env, bool allow_source,
                            const std::filesystem::path& base_dir) {
  if (!n.isMap()) {
    n.fail("", "expected a mapping of environment options");
  }
  if (allow_source) {
    n.rejectUnknownKeys({"name",   "enabled",  "builtin",  "generator",        "meshes",
                         "seed",   "start",    "success",  "success_margin_m", "ceiling_height_m",
                         "modes",  "expected", "goal",     "timeout_s",        "stuck_time_s",
                         "lidar",  "dust",     "odometry", "planner",          "vehicle",
                         "hybrid", "navigator", "estimation"});
  } else {
    n.rejectUnknownKeys({"start", "success", "success_margin_m", "ceiling_height_m", "modes",
                         "expected", "goal", "timeout_s", "stuck_time_s", "lidar", "dust",
                         "odometry", "planner", "vehicle", "hybrid", "navigator", "estimation"});
  }
  if (allow_source) {
    n.read("enabled", env.enabled);
    const int sources =
        (n.has("builtin") ? 1 : 0) + (n.has("generator") ? 1 : 0) + (n.has("meshes") ? 1 : 0);
    if (sources > 1) {
      n.fail("builtin", "give exactly one of builtin, generator, meshes");
    }
    if (n.has("builtin")) {
      env.source.kind = scenario::EnvironmentSource::Kind::Builtin;
      n.read("builtin", env.source.builtin);
      const auto names = sim::builtinEnvironmentNames();
      if (std::find(names.begin(), names.end(), env.source.builtin) == names.end()) {
        n.fail("builtin", "unknown built-in environment; known: " + joinNames(names),
               env.source.builtin);
      }
    } else if (auto g = n.optionalChild("generator")) {
      env.source.kind = scenario::EnvironmentSource::Kind::Generator;
      std::string type;
      if (!g->has("type")) {
        g->fail("type",
                "required key is missing; one of " + joinNames(scenario::generatorTypeNames()));
      }
      g->read("type", type);
      auto params = scenario::defaultGeneratorParams(type);
      if (!params) {
        g->fail("type", "expected one of " + joinNames(scenario::generatorTypeNames()), type);
      }
      readGenerator(*g, *params);
      env.source.generator = *params;
    } else if (auto m = n.optionalChild("meshes")) {
      env.source.kind = scenario::EnvironmentSource::Kind::Meshes;
      env.source.meshes.clear();
      const auto elements = m->elements();
      if (elements.empty()) {
        n.fail("meshes", "needs at least one mesh file");
      }
      for (const auto& e : elements) {
        e.rejectUnknownKeys({"file", "scale", "pose"});
        scenario::MeshSource src;
        std::string file;
        if (!e.has("file")) {
          e.fail("file", "required key is missing");
        }
        e.read("file", file);
        src.path = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file)
                                                             : base_dir / file;
        e.read("scale", src.scale);
        if (!(src.scale > 0.0)) {
          e.fail("scale", "must be > 0", gotText(e, "scale", src.scale));
        }
        if (auto p = e.optionalChild("pose")) {
          src.pose = readPose(*p);
        }
        if (!std::filesystem::exists(src.path)) {
          e.fail("file", "mesh file not found: " + src.path.string(), file);
        }
        env.source.meshes.push_back(std::move(src));
      }
    } else {
      env.source.kind = scenario::EnvironmentSource::Kind::Builtin;
      if (env.source.builtin.empty()) {
        env.source.builtin = env.name;  // a built-in may be named by its environment name
      }
    }
    if (n.has("seed")) {
      std::uint64_t seed = 0;
      n.read("seed", seed);
      env.seed = seed;
    }
  }
  if (auto s = n.optionalChild("start")) {
    s->rejectUnknownKeys({"position", "yaw_deg"});
    if (s->has("position")) {
      Vec3 p;
      s->read("position", p);
      env.start_position = p;
    }
    if (s->has("yaw_deg")) {
      double yaw = 0.0;
      s->readDegrees("yaw_deg", yaw);
      env.start_yaw_rad = yaw;
    }
  }
  if (auto s = n.optionalChild("success")) {
    s->rejectUnknownKeys({"x", "y", "z"});
    if (!s->has("x") || !s->has("y")) {
      s->fail(s->has("x") ? "y" : "x", "required key is missing (success needs x and y ranges)");
    }
    sim::Region r;
    const auto [x0, x1] = readRange(*s, "x");
    const auto [y0, y1] = readRange(*s, "y");
    r.min = Vec2(x0, y0);
    r.max = Vec2(x1, y1);
    if (s->has("z")) {
      const auto [z0, z1] = readRange(*s, "z");
      r.z_min = z0;
      r.z_max = z1;
    }
    env.success = r;
  }
  n.read("success_margin_m", env.success_margin_m);
  if (!(env.success_margin_m >= 0.0)) {
    n.fail("success_margin_m", "must be >= 0",
           gotText(n, "success_margin_m", env.success_margin_m));
  }
  if (n.has("ceiling_height_m")) {
    double h = 0.0;
    n.read("ceiling_height_m", h);
    if (!(h > 0.0)) {
      n.fail("ceiling_height_m", "must be > 0", gotText(n, "ceiling_height_m", h));
    }
    env.ceiling_height_m = h;
  }
  if (n.has("modes")) {
    const YamlNode modes = n.child("modes");
    env.modes.clear();
    env.modes_applicable = false;
    if (modes.isScalar() && modes.scalar() == "applicable") {
      env.modes_applicable = true;
    } else if (modes.isScalar()) {
      env.modes.push_back(parseModeOrFail(n, "modes", modes.scalar()));
    } else {
      for (const auto& e : modes.elements()) {
        if (!e.isScalar()) {
          n.fail("modes", "expected a list of ground / aerial / hybrid");
        }
        const scenario::RunMode m = parseModeOrFail(n, "modes", e.scalar());
        if (std::find(env.modes.begin(), env.modes.end(), m) == env.modes.end()) {
          env.modes.push_back(m);
        }
      }
    }
  }
  if (n.has("expected")) {
    const YamlNode e = n.child("expected");
    if (e.isScalar()) {
      env.expected.clear();
      env.expected_default = readStatus(n, "expected");
    } else {
      e.rejectUnknownKeys({"ground", "aerial", "hybrid", "default"});
      if (e.has("default")) {
        env.expected_default = readStatus(e, "default");
      }
      for (const auto mode : scenario::kRunModes) {
        const std::string key(scenario::toString(mode));
        if (e.has(key)) {
          env.expected[mode] = readStatus(e, key);
        }
      }
    }
  }
  if (n.has("goal")) {
    const YamlNode g = n.child("goal");
    if (g.isScalar()) {
      if (g.scalar() == "explore") {
        env.explore = scenario::ExploreSetup{};
      } else if (g.scalar() != "wall_following") {
        n.fail("goal", "expected wall_following, explore, {point: [x, y, z]} or {explore: {...}}",
               g.scalar());
      }
      env.goal_point.reset();
    } else if (g.has("explore")) {
      // Exploration runs (issue 19): docs/scenarios.md "Exploration runs".
      g.rejectUnknownKeys({"explore"});
      const YamlNode x = g.child("explore");
      scenario::ExploreSetup e;
      if (!x.isScalar()) {
        x.rejectUnknownKeys({"base", "battery", "strategy", "waypoint_lookahead_m",
                             "mission_lookahead_m", "time_limit_s", "insert_period_s", "stuck_s",
                             "goal_timeout_s", "volume_sample_s", "centreline_sample_m"});
        if (x.has("base")) {
          Vec3 b;
          x.read("base", b);
          e.base = b;
        }
        if (x.has("battery")) {
          const YamlNode b = x.child("battery");
          b.rejectUnknownKeys({"capacity_j", "initial_fraction"});
          b.read("capacity_j", e.battery.capacity_j);
          b.read("initial_fraction", e.battery.initial_fraction);
          b.validate(e.battery);
        }
        if (x.has("strategy")) {
          const auto st = scenario::parseExploreStrategy(x.child("strategy").scalar());
          if (!st) {
            x.fail("strategy", "expected frontier_score, nearest_frontier or wall_following",
                   x.child("strategy").scalar());
          }
          e.strategy = *st;
        }
        x.read("waypoint_lookahead_m", e.waypoint_lookahead_m);
        x.read("mission_lookahead_m", e.mission_lookahead_m);
        if (x.has("time_limit_s")) {
          double limit = 0.0;
          x.read("time_limit_s", limit);
          e.time_limit_s = limit;
        }
        x.read("insert_period_s", e.insert_period_s);
        x.read("stuck_s", e.stuck_s);
        x.read("goal_timeout_s", e.goal_timeout_s);
        x.read("volume_sample_s", e.volume_sample_s);
        x.read("centreline_sample_m", e.centreline_sample_m);
        x.validate(e);
      }
      env.explore = e;
      env.goal_point.reset();
    } else {
      g.rejectUnknownKeys({"point"});
      Vec3 p;
      if (!g.has("point")) {
        g.fail("point", "required key is missing");
      }
      g.read("point", p);
      env.goal_point = p;
    }
  }
  n.read("timeout_s", env.timeout_s);
  if (!(env.timeout_s > 0.0) || env.timeout_s > kMaxTimeoutS) {
    n.fail("timeout_s",
           "must be in (0, " + formatNumber(kMaxTimeoutS) +
               "] s, at most an hour of simulated time per run",
           gotText(n, "timeout_s", env.timeout_s));
  }
  n.read("stuck_time_s", env.stuck_time_s);
  if (!(env.stuck_time_s >= 0.0)) {
    n.fail("stuck_time_s", "must be >= 0", gotText(n, "stuck_time_s", env.stuck_time_s));
  }
  if (auto l = n.optionalChild("lidar")) {
    readLidar(*l, env.lidar);
  }
  n.read("dust", env.dust);
  if (auto o = n.optionalChild("odometry")) {
    readOdometry(*o, env.odometry);
  }
  if (auto p = n.optionalChild("planner")) {
    LocalPlannerConfig c{env.planner.local_planner, env.planner.planner};
    c = loadLocalPlannerConfig(*p, c);
    env.planner.local_planner = c.local_planner;
    env.planner.planner = c.planner;
  }
  if (auto v = n.optionalChild("vehicle")) {
    readVehicle(*v, env.vehicle);
  }
  if (n.has("estimation")) {
    readEstimation(n, env.estimation);
  }
  if (auto h = n.optionalChild("hybrid")) {
    readHybridSetup(*h, env.hybrid);
  }
  if (auto v = n.optionalChild("navigator")) {
    // Point-goal navigation of ground runs (issue 15).
    v->rejectUnknownKeys({"enabled", "map_resolution_m", "map_radius_m", "max_range_m",
                          "grid_size_xy_m", "slab_bottom_m", "slab_top_m", "clearances_m",
                          "max_detour_factor", "switch_gain", "unknown_cost_factor",
                          "replan_period_s", "insert_period_s", "insert_decimation",
                          "waypoint_lookahead_m"});
    auto& p = env.navigator.params;
    v->read("enabled", env.navigator.enabled);
    v->read("map_resolution_m", p.map.resolution_m);
    v->read("map_radius_m", p.map.radius_m);
    v->read("max_range_m", p.map.max_range_m);
    v->read("grid_size_xy_m", p.grid_size_xy_m);
    v->read("slab_bottom_m", p.slab_bottom_m);
    v->read("slab_top_m", p.slab_top_m);
    v->read("clearances_m", p.clearances_m);
    v->read("max_detour_factor", p.max_detour_factor);
    v->read("switch_gain", p.switch_gain);
    v->read("unknown_cost_factor", p.unknown_cost_factor);
    v->read("replan_period_s", p.replan_period_s);
    v->read("insert_period_s", p.insert_period_s);
    v->read("insert_decimation", p.insert_decimation);
    v->read("waypoint_lookahead_m", p.waypoint_lookahead_m);
    v->validate(p);
  }
}

namespace {

/// The LIDAR and the odometry are sampled on the step grid: a period shorter than sim.dt_s would
/// silently run them at the step rate instead.
void checkSensorRates(const YamlNode& e, const ScenarioEnvironment& env, double dt_s) {
  const auto check = [&](std::string_view section, double rate_hz) {
    if (1.0 / rate_hz < dt_s * (1.0 - 1e-9)) {
      const std::string key = std::string(section) + ".rate_hz";
      const auto node = e.optionalChild(section);
      const std::string text = node ? node->text("rate_hz") : std::string();
      e.fail(key,
             "the period 1 / rate_hz = " + formatNumber(1.0 / rate_hz) +
                 " s is shorter than sim.dt_s = " + formatNumber(dt_s) +
                 " s; lower the rate or sim.dt_s",
             text.empty() ? formatNumber(rate_hz) : text);
    }
  };
  check("lidar", env.lidar.rate_hz);
  check("odometry", env.odometry.rate_hz);
}

void readSimOptions(const YamlNode& s, scenario::SimOptions& sim) {
  s.rejectUnknownKeys(
      {"dt_s", "trajectory_sample_s", "clearance_sensor_range_m", "robust_ray_casting",
       "record_replay"});
  s.read("dt_s", sim.dt_s);
  s.read("trajectory_sample_s", sim.trajectory_sample_s);
  s.read("clearance_sensor_range_m", sim.clearance_sensor_range_m);
  s.read("robust_ray_casting", sim.robust_ray_casting);
  s.read("record_replay", sim.record_replay);
  if (!(sim.dt_s >= kMinDtS)) {
    s.fail("dt_s",
           "must be >= " + formatNumber(kMinDtS) +
               " s (10 kHz; a finer step buys no accuracy and multiplies the run time)",
           gotText(s, "dt_s", sim.dt_s));
  }
  s.validate(sim);
}

struct Loader {
  scenario::Suite& suite;
  std::vector<std::filesystem::path> stack;

  void loadFile(const std::filesystem::path& path, const ScenarioEnvironment& parent_defaults,
                const YamlNode* included_from, std::string_view include_key) {
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
    if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
      std::string chain;
      for (const auto& p : stack) {
        chain += p.filename().string() + " -> ";
      }
      chain += canonical.filename().string();
      included_from->fail(include_key, "include cycle: " + chain, path.string());
    }
    if (included_from != nullptr && !std::filesystem::exists(path)) {
      included_from->fail(include_key, "included file not found: " + path.string(), path.string());
    }
    const YamlNode root = YamlNode::loadFile(path);
    const bool top = stack.empty();
    stack.push_back(canonical);
    if (!root.isMap()) {
      root.fail("", "a scenario file is a mapping with environments, defaults, include");
    }
    root.rejectUnknownKeys(
        {"name", "description", "seed", "sim", "include", "defaults", "environments"});
    for (const std::string_view key : {"seed", "sim"}) {
      if (!top && root.has(key)) {
        root.fail(key, "only allowed in the top-level scenario file");
      }
    }
    const std::filesystem::path dir = path.parent_path();
    if (top) {
      suite.name = path.stem().string();
      root.read("name", suite.name);
      root.read("seed", suite.seed);
      if (auto s = root.optionalChild("sim")) {
        readSimOptions(*s, suite.sim);
      }
    }
    ScenarioEnvironment defaults = parent_defaults;
    if (auto d = root.optionalChild("defaults")) {
      readEnvironmentOptions(*d, defaults, false, dir);
    }
    if (auto envs = root.optionalChild("environments")) {
      for (const auto& e : envs->elements()) {
        ScenarioEnvironment env = defaults;
        if (!e.isMap() || !e.has("name")) {
          e.fail(e.isMap() ? "name" : "", "each environment needs a name");
        }
        e.read("name", env.name);
        if (env.name.empty()) {
          e.fail("name", "must not be empty");
        }
        env.origin = root.file() + ":" + std::to_string(e.line());
        for (const auto& other : suite.environments) {
          if (other.name == env.name) {
            e.fail("name", "duplicate environment name (first defined at " + other.origin + ")",
                   env.name);
          }
        }
        readEnvironmentOptions(e, env, true, dir);
        checkSensorRates(e, env, suite.sim.dt_s);
        suite.environments.push_back(std::move(env));
      }
    }
    if (auto inc = root.optionalChild("include")) {
      std::vector<std::string> files;
      if (inc->isScalar()) {
        files.push_back(inc->scalar());
      } else {
        for (const auto& e : inc->elements()) {
          if (!e.isScalar()) {
            root.fail("include", "expected a file name or a list of file names");
          }
          files.push_back(e.scalar());
        }
      }
      for (const auto& f : files) {
        const std::filesystem::path p =
            std::filesystem::path(f).is_absolute() ? std::filesystem::path(f) : dir / f;
        loadFile(p, defaults, &root, "include");
      }
    }
    stack.pop_back();
  }
};

}  // namespace

void checkSimulatedTimeBudget(const std::vector<scenario::PreparedRun>& runs, double budget_s) {
  double total_s = 0.0;
  for (const auto& r : runs) {
    if (r.spec == nullptr || !r.spec->enabled) {
      continue;
    }
    total_s += r.spec->timeout_s;
    if (total_s > budget_s) {
      throw ConfigError(r.spec->origin + ": environments[" + r.spec->name +
                        "].timeout_s: the timeouts of the runs up to " + r.id + " add up to " +
                        formatNumber(total_s) + " s of simulated time, more than the budget of " +
                        formatNumber(budget_s) + " s (" + formatNumber(budget_s / 3600.0) +
                        " h) for one invocation; lower timeout_s, split the suite or select runs "
                        "with --filter (got '" +
                        formatNumber(r.spec->timeout_s) + "')");
    }
  }
}

scenario::Suite loadSuiteFile(const std::filesystem::path& path) {
  scenario::Suite suite;
  suite.file = path;
  Loader loader{suite, {}};
  loader.loadFile(path, ScenarioEnvironment{}, nullptr, {});
  if (suite.environments.empty()) {
    throw ConfigError(path.string() + ":1: environments: the suite lists no environment");
  }
  return suite;
}

SuiteOverride parseSuiteOverride(std::string_view assignment) {
  const std::string text(assignment);
  const auto eq = text.find('=');
  const auto bad = [&](const std::string& problem) {
    throw ConfigError("--set: " + problem + " (got '" + text + "')");
  };
  if (eq == std::string::npos || eq == 0) {
    bad("expected key.path=value");
  }
  SuiteOverride o{text.substr(0, eq), text.substr(eq + 1), {}};
  std::size_t start = 0;
  while (start <= o.key.size()) {
    const auto dot = o.key.find('.', start);
    const std::string part = o.key.substr(start, dot == std::string::npos ? dot : dot - start);
    const bool word = !part.empty() && std::all_of(part.begin(), part.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!word) {
      bad("the key path is words of [A-Za-z0-9_] joined by '.'");
    }
    o.path.push_back(part);
    if (dot == std::string::npos) {
      break;
    }
    start = dot + 1;
  }
  if (o.value.empty()) {
    bad("empty value");
  }
  return o;
}

void applySuiteOverride(scenario::Suite& suite, const SuiteOverride& o) {
  const std::string label = "--set " + o.key + "=" + o.value;
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw ConfigError(label + ": the value is not YAML: " + e.msg);
  }
  YAML::Emitter out;
  out << YAML::BeginMap;
  for (std::size_t i = 0; i + 1 < o.path.size(); ++i) {
    out << YAML::Key << o.path[i] << YAML::Value << YAML::BeginMap;
  }
  out << YAML::Key << o.path.back() << YAML::Value << value;
  for (std::size_t i = 0; i < o.path.size(); ++i) {
    out << YAML::EndMap;
  }
  const std::string source = "--set";
  const YamlNode root = YamlNode::loadString(out.c_str(), source);
  try {
    const std::string& top = o.path.front();
    if (top == "seed" || top == "name") {
      root.rejectUnknownKeys({"seed", "name"});
      root.read("seed", suite.seed);
      root.read("name", suite.name);
    } else if (top == "sim") {
      scenario::SimOptions sim = suite.sim;
      readSimOptions(root.child("sim"), sim);
      for (const auto& env : suite.environments) {
        checkSensorRates(root, env, sim.dt_s);
      }
      suite.sim = sim;
    } else {
      std::vector<ScenarioEnvironment> envs = suite.environments;
      for (auto& env : envs) {
        readEnvironmentOptions(root, env, false, std::filesystem::current_path());
        checkSensorRates(root, env, suite.sim.dt_s);
      }
      suite.environments = std::move(envs);
    }
  } catch (const ConfigError& e) {
    // "--set:<line>: <key path>: ..." -> "--set <key>=<value>: <key path>: ..."
    std::string msg = e.what();
    if (msg.rfind(source + ":", 0) == 0) {
      const auto colon = msg.find(": ", source.size() + 1);
      if (colon != std::string::npos) {
        msg = msg.substr(colon + 2);
      }
    }
    throw ConfigError(label + ": " + msg);
  }
}

}  // namespace burrow::config
