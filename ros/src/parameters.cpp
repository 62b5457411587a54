#include "burrow_ros/parameters.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "burrow/config/yaml_node.hpp"
#include "burrow/core/error.hpp"
#include "burrow/core/transform.hpp"

#ifdef BURROW_ROS_HAS_TERRAIN
#include "burrow/config/terrain_config.hpp"
#endif
#ifdef BURROW_ROS_HAS_MISSION
#include "burrow/config/mission_config.hpp"
#endif
#ifdef BURROW_ROS_HAS_EXPLORATION
#include "burrow/config/vehicle_config.hpp"
#endif

namespace burrow_ros {
namespace {

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// Calls `read(node)` for the YAML of `~config_file` (a file) and then of `~config` (a parameter
/// tree), each when present.
template <class Read>
void readConfigSources(const ros::NodeHandle& pnh, Read&& read) {
  std::string file;
  if (pnh.getParam("config_file", file) && !file.empty()) {
    read(burrow::config::YamlNode::loadFile(file));
  }
  XmlRpc::XmlRpcValue tree;
  if (pnh.getParam("config", tree)) {
    read(burrow::config::YamlNode::loadString(toYaml(tree), "param " + pnh.resolveName("config")));
  }
}

/// `~<name>` as an integer >= `min`: `fallback` when absent.
std::size_t readCount(const ros::NodeHandle& pnh, const std::string& name, std::size_t fallback,
                      std::size_t min) {
  if (!pnh.hasParam(name)) {
    return fallback;
  }
  int v = 0;
  if (!pnh.getParam(name, v) || v < 0 || static_cast<std::size_t>(v) < min) {
    XmlRpc::XmlRpcValue raw;
    pnh.getParam(name, raw);
    throw burrow::ConfigError(pnh.resolveName(name) + " must be an integer >= " +
                              std::to_string(min) + " (got " + toYaml(raw) + ")");
  }
  return static_cast<std::size_t>(v);
}

}  // namespace

double readDouble(const ros::NodeHandle& pnh, const std::string& name, double fallback) {
  if (!pnh.hasParam(name)) {
    return fallback;
  }
  double v = 0.0;
  if (!pnh.getParam(name, v) || !std::isfinite(v)) {
    XmlRpc::XmlRpcValue raw;
    pnh.getParam(name, raw);
    throw burrow::ConfigError(pnh.resolveName(name) + " must be a finite number (got " +
                              toYaml(raw) + ")");
  }
  return v;
}

burrow::Vec3 readVec3(const ros::NodeHandle& pnh, const std::string& name,
                      const burrow::Vec3& fallback) {
  if (!pnh.hasParam(name)) {
    return fallback;
  }
  std::vector<double> v;
  if (!pnh.getParam(name, v) || v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) ||
      !std::isfinite(v[2])) {
    XmlRpc::XmlRpcValue raw;
    pnh.getParam(name, raw);
    throw burrow::ConfigError(pnh.resolveName(name) + " must be [x, y, z], finite (got " +
                              toYaml(raw) + ")");
  }
  return {v[0], v[1], v[2]};
}

std::string toYaml(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      const double d = static_cast<double>(v);
      if (!std::isfinite(d)) {
        return std::isnan(d) ? ".nan" : (d > 0 ? ".inf" : "-.inf");
      }
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", d);
      std::string s = buf;
      // Keep doubles doubles for the reader ("1" would still parse as a number).
      return s;
    }
    case XmlRpc::XmlRpcValue::TypeString:
      return quote(static_cast<std::string&>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      std::string out = "[";
      for (int i = 0; i < v.size(); ++i) {
        out += (i ? ", " : "") + toYaml(v[i]);
      }
      return out + "]";
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      std::string out = "{";
      bool first = true;
      for (auto& [key, child] : v) {
        out += (first ? "" : ", ") + quote(key) + ": " + toYaml(child);
        first = false;
      }
      return out + "}";
    }
    default:
      return "null";
  }
}

burrow::config::LocalPlannerConfig readLocalPlannerConfig(const ros::NodeHandle& pnh) {
  burrow::config::LocalPlannerConfig config;
  std::string file;
  if (pnh.getParam("config_file", file) && !file.empty()) {
    config = burrow::config::loadLocalPlannerConfigFile(file);
  }
  XmlRpc::XmlRpcValue tree;
  if (pnh.getParam("config", tree)) {
    const auto node =
        burrow::config::YamlNode::loadString(toYaml(tree), "param " + pnh.resolveName("config"));
    config = burrow::config::loadLocalPlannerConfig(node, config);
  } else {
    config.local_planner.validate();
  }
  return config;
}

FrameNames readFrames(const ros::NodeHandle& pnh) {
  FrameNames f;
  pnh.param<std::string>("odom_frame", f.odom, f.odom);
  pnh.param<std::string>("body_frame", f.body, f.body);
  pnh.param<std::string>("stabilized_frame", f.stabilized, f.stabilized);
  pnh.param<std::string>("sensor_frame", f.sensor, f.sensor);
  return f;
}

burrow::MobilityServicesParams readMobilityParams(const ros::NodeHandle& pnh) {
  burrow::MobilityServicesParams p;
  const ros::NodeHandle m(pnh, "mobility");
  m.param("takeoff_height_m", p.takeoff_height_m, p.takeoff_height_m);
  m.param("takeoff_tolerance_m", p.takeoff_tolerance_m, p.takeoff_tolerance_m);
  m.param("land_speed_mps", p.land_speed_mps, p.land_speed_mps);
  m.param("landing_filter_alpha", p.landing_filter_alpha, p.landing_filter_alpha);
  m.param("landed_clearance_m", p.landed_clearance_m, p.landed_clearance_m);
  m.param("fly_forward_distance_m", p.fly_forward_distance_m, p.fly_forward_distance_m);
  m.param("drive_forward_distance_m", p.drive_forward_distance_m, p.drive_forward_distance_m);
  m.param("fly_to_tolerance_m", p.fly_to_tolerance_m, p.fly_to_tolerance_m);
  m.param("drive_to_tolerance_m", p.drive_to_tolerance_m, p.drive_to_tolerance_m);
  m.param("complete_on_arrival", p.complete_on_arrival, p.complete_on_arrival);
  m.param("publish_rate_hz", p.publish_rate_hz, p.publish_rate_hz);
  p.validate();
  return p;
}

burrow::Transform3 readSensorPose(const ros::NodeHandle& pnh) {
  std::vector<double> pose;  // x y z roll pitch yaw of the sensor on the body [m, rad]
  if (!pnh.getParam("sensor_pose", pose)) {
    return burrow::Transform3::Identity();
  }
  if (pose.size() != 6) {
    throw burrow::ConfigError("~sensor_pose must be [x, y, z, roll, pitch, yaw] (got " +
                              std::to_string(pose.size()) + " values)");
  }
  for (const double v : pose) {
    if (!std::isfinite(v)) {
      throw burrow::ConfigError("~sensor_pose must be finite");
    }
  }
  return burrow::makeTransform({pose[3], pose[4], pose[5]},
                               burrow::Vec3(pose[0], pose[1], pose[2]));
}

#ifdef BURROW_ROS_HAS_TERRAIN
burrow::terrain::TerrainMapperParams readTerrainMapperParams(const ros::NodeHandle& pnh) {
  burrow::terrain::TerrainMapperParams p;
  burrow::config::TerrainConfig analysis;
  analysis.analysis = p.analysis;
  readConfigSources(pnh, [&](const burrow::config::YamlNode& node) {
    analysis = burrow::config::loadTerrainConfig(node, analysis);
  });
  p.analysis = analysis.analysis;
  const ros::NodeHandle m(pnh, "mapper");
  m.param("min_dz_m", p.min_dz_m, p.min_dz_m);
  m.param("max_dz_m", p.max_dz_m, p.max_dz_m);
  m.param("window_half_size_m", p.window_half_size_m, p.window_half_size_m);
  int max_scans = static_cast<int>(p.max_scans);
  int max_points = static_cast<int>(p.max_points);
  m.param("max_scans", max_scans, max_scans);
  m.param("max_points", max_points, max_points);
  if (max_scans < 1 || max_points < 1) {
    throw burrow::ConfigError("~mapper/max_scans and ~mapper/max_points must be >= 1");
  }
  p.max_scans = static_cast<std::size_t>(max_scans);
  p.max_points = static_cast<std::size_t>(max_points);
  m.param("inflate_untraversable_m", p.inflate_untraversable_m, p.inflate_untraversable_m);
  p.validate();
  return p;
}
#endif

#ifdef BURROW_ROS_HAS_CONTROL
ControllerSetup readControllerSetup(const ros::NodeHandle& pnh) {
  ControllerSetup c;
  {
    auto& p = c.vehicle;
    const ros::NodeHandle n(pnh, "vehicle");
    p.mass_kg = readDouble(n, "mass_kg", p.mass_kg);
    p.inertia_kgm2 = readVec3(n, "inertia_kgm2", p.inertia_kgm2);
    p.arm_length_m = readDouble(n, "arm_length_m", p.arm_length_m);
    p.thrust_rating = readDouble(n, "thrust_rating", p.thrust_rating);
    p.thrust_coefficient_n_per_rad2ps2 =
        readDouble(n, "thrust_coefficient_n_per_rad2ps2", p.thrust_coefficient_n_per_rad2ps2);
    p.torque_coefficient_nm_per_rad2ps2 =
        readDouble(n, "torque_coefficient_nm_per_rad2ps2", p.torque_coefficient_nm_per_rad2ps2);
    p.motor_time_constant_s = readDouble(n, "motor_time_constant_s", p.motor_time_constant_s);
    p.linear_drag_n_per_mps = readDouble(n, "linear_drag_n_per_mps", p.linear_drag_n_per_mps);
    p.quadratic_drag_n_per_mps2 =
        readDouble(n, "quadratic_drag_n_per_mps2", p.quadratic_drag_n_per_mps2);
    p.gravity_mps2 = readDouble(n, "gravity_mps2", p.gravity_mps2);
    p.validate(pnh.resolveName("vehicle"));
  }
  {
    auto& p = c.flight;
    const ros::NodeHandle n(pnh, "flight");
    p.position_gain_per_s = readVec3(n, "position_gain_per_s", p.position_gain_per_s);
    p.velocity_p_gain_per_s = readVec3(n, "velocity_p_gain_per_s", p.velocity_p_gain_per_s);
    p.velocity_i_gain_per_s2 = readVec3(n, "velocity_i_gain_per_s2", p.velocity_i_gain_per_s2);
    p.velocity_d_gain = readVec3(n, "velocity_d_gain", p.velocity_d_gain);
    p.integral_limit_mps2 = readVec3(n, "integral_limit_mps2", p.integral_limit_mps2);
    p.max_speed_xy_mps = readDouble(n, "max_speed_xy_mps", p.max_speed_xy_mps);
    p.max_speed_z_mps = readDouble(n, "max_speed_z_mps", p.max_speed_z_mps);
    p.max_tilt_rad = readDouble(n, "max_tilt_rad", p.max_tilt_rad);
    p.min_thrust_fraction = readDouble(n, "min_thrust_fraction", p.min_thrust_fraction);
    p.max_thrust_fraction = readDouble(n, "max_thrust_fraction", p.max_thrust_fraction);
    p.max_yaw_lead_rad = readDouble(n, "max_yaw_lead_rad", p.max_yaw_lead_rad);
    const ros::NodeHandle a(n, "attitude");
    p.attitude.attitude_per_s2 = readVec3(a, "attitude_per_s2", p.attitude.attitude_per_s2);
    p.attitude.rate_per_s = readVec3(a, "rate_per_s", p.attitude.rate_per_s);
    p.validate(pnh.resolveName("flight"));
  }
  {
    auto& p = c.rolling;
    const ros::NodeHandle n(pnh, "rolling");
    const auto rd = [&](const char* name, double& v) { v = readDouble(n, name, v); };
    rd("position_gain_per_s", p.position_gain_per_s);
    rd("yaw_p_gain_per_s2", p.yaw_p_gain_per_s2);
    rd("yaw_d_gain_per_s", p.yaw_d_gain_per_s);
    rd("velocity_gain_per_s", p.velocity_gain_per_s);
    rd("velocity_i_gain_per_s2", p.velocity_i_gain_per_s2);
    rd("velocity_integral_limit_mps2", p.velocity_integral_limit_mps2);
    rd("pitch_p_gain_per_s2", p.pitch_p_gain_per_s2);
    rd("pitch_d_gain_per_s", p.pitch_d_gain_per_s);
    rd("pitch_i_gain_per_s3", p.pitch_i_gain_per_s3);
    rd("pitch_integral_limit_radps2", p.pitch_integral_limit_radps2);
    rd("max_speed_mps", p.max_speed_mps);
    rd("max_pitch_rad", p.max_pitch_rad);
    rd("thrust_fraction_of_weight", p.thrust_fraction_of_weight);
    rd("heading_deadband_m", p.heading_deadband_m);
    rd("max_yaw_lead_rad", p.max_yaw_lead_rad);
    p.validate(pnh.resolveName("rolling"));
  }
  return c;
}
#endif

#ifdef BURROW_ROS_HAS_EXPLORATION
ExplorationSetup readExplorationSetup(const ros::NodeHandle& pnh) {
  ExplorationSetup s;
  burrow::config::VehicleConfig vehicle;
  vehicle.energy = s.explorer.energy;
  readConfigSources(pnh, [&](const burrow::config::YamlNode& node) {
    vehicle = burrow::config::loadVehicleConfig(node, vehicle);
  });
  s.explorer.energy = vehicle.energy;
  {
    const ros::NodeHandle b(pnh, "battery");
    s.battery.capacity_j = readDouble(b, "capacity_j", s.battery.capacity_j);
    s.battery.initial_fraction = readDouble(b, "initial_fraction", s.battery.initial_fraction);
  }
  const ros::NodeHandle x(pnh, "explorer");
  auto& e = s.explorer;
  {
    const ros::NodeHandle n(x, "map");
    e.map.resolution_m = readDouble(n, "resolution_m", e.map.resolution_m);
    e.map.max_range_m = readDouble(n, "max_range_m", e.map.max_range_m);
    e.map.min_range_m = readDouble(n, "min_range_m", e.map.min_range_m);
    e.map.max_cells = readCount(n, "max_cells", e.map.max_cells, 1);
  }
  {
    const ros::NodeHandle n(x, "graph");
    e.graph.clearance_m = readDouble(n, "clearance_m", e.graph.clearance_m);
    e.graph.wheel_height_m = readDouble(n, "wheel_height_m", e.graph.wheel_height_m);
    e.graph.body_height_m = readDouble(n, "body_height_m", e.graph.body_height_m);
    e.graph.air_cost_factor = readDouble(n, "air_cost_factor", e.graph.air_cost_factor);
  }
  {
    const ros::NodeHandle n(x, "cluster");
    e.cluster.max_cluster_extent_m =
        readDouble(n, "max_cluster_extent_m", e.cluster.max_cluster_extent_m);
    e.cluster.min_cluster_cells = readCount(n, "min_cluster_cells", e.cluster.min_cluster_cells, 1);
  }
  {
    const ros::NodeHandle n(x, "score");
    auto& p = e.score;
    p.gain_range_m = readDouble(n, "gain_range_m", p.gain_range_m);
    p.gain_rays = readCount(n, "gain_rays", p.gain_rays, 1);
    p.max_gain_m3 = readDouble(n, "max_gain_m3", p.max_gain_m3);
    p.min_gain_m3 = readDouble(n, "min_gain_m3", p.min_gain_m3);
    p.gain_weight_per_m3 = readDouble(n, "gain_weight_per_m3", p.gain_weight_per_m3);
    p.cost_weight = readDouble(n, "cost_weight", p.cost_weight);
    p.energy_weight_per_kj = readDouble(n, "energy_weight_per_kj", p.energy_weight_per_kj);
    if (n.hasParam("max_air_m")) {  // may be .inf (YAML) or a number
      p.max_air_m = 0.0;
      if (!n.getParam("max_air_m", p.max_air_m) || std::isnan(p.max_air_m)) {
        throw burrow::ConfigError(n.resolveName("max_air_m") + " must be a number or .inf");
      }
    }
  }
  {
    const ros::NodeHandle n(x, "mission");
    auto& p = e.mission;
    p.push_distance_m = readDouble(n, "push_distance_m", p.push_distance_m);
    p.push_exit_distance_m = readDouble(n, "push_exit_distance_m", p.push_exit_distance_m);
    p.base_tolerance_m = readDouble(n, "base_tolerance_m", p.base_tolerance_m);
  }
  {
    const ros::NodeHandle n(x, "return");
    auto& p = e.mission.ret;
    p.ground_speed_mps = readDouble(n, "ground_speed_mps", p.ground_speed_mps);
    p.air_speed_mps = readDouble(n, "air_speed_mps", p.air_speed_mps);
    p.safety_factor = readDouble(n, "safety_factor", p.safety_factor);
    p.reserve_j = readDouble(n, "reserve_j", p.reserve_j);
    p.min_excursion_m = readDouble(n, "min_excursion_m", p.min_excursion_m);
  }
  e.trail_spacing_m = readDouble(x, "trail_spacing_m", e.trail_spacing_m);
  e.replan_period_s = readDouble(x, "replan_period_s", e.replan_period_s);
  e.home_lookahead_m = readDouble(x, "home_lookahead_m", e.home_lookahead_m);
  try {
    s.battery.validate();
    e.validate();
  } catch (const burrow::ConfigError& err) {
    throw burrow::ConfigError(std::string("mission parameters (") + pnh.resolveName("battery") +
                              "/..., " + x.getNamespace() + "/...): " + err.what());
  }
  return s;
}
#endif

#ifdef BURROW_ROS_HAS_MISSION
burrow::mission::HybridSetup readHybridSetup(const ros::NodeHandle& pnh) {
  burrow::mission::HybridSetup setup;
  readConfigSources(pnh, [&](const burrow::config::YamlNode& node) {
    if (node.isNull()) {
      return;
    }
    if (!node.isMap()) {
      node.fail("", "expected a mapping with a 'hybrid' section");
    }
    node.rejectUnknownKeys({"hybrid"});
    if (auto h = node.optionalChild("hybrid")) {
      burrow::config::readHybridSetup(*h, setup);
    }
  });
  setup.validate();
  return setup;
}
#endif

}  // namespace burrow_ros
