#pragma once
/// @file
/// Parameter server -> burrow's plain parameter structs. Only the nodes call these; the
/// algorithms never see ROS.
///
/// The local planner configuration is read with burrow::config, so its keys, defaults and
/// validation are exactly those of docs/configuration.md: `~config_file` (a YAML file) is read
/// first, then `~config` (a dictionary in the same schema, e.g. loaded by <rosparam>) over it.

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <string>

#include "burrow/config/planner_config.hpp"
#include "burrow/mobility/mobility_services.hpp"
#include "burrow_ros/conversions.hpp"

#ifdef BURROW_ROS_HAS_TERRAIN
#include "burrow/terrain/terrain_mapper.hpp"
#endif
#ifdef BURROW_ROS_HAS_MISSION
#include "burrow/mission/hybrid_setup.hpp"
#endif
#ifdef BURROW_ROS_HAS_CONTROL
#include "burrow/control/flight_controller.hpp"
#include "burrow/control/rolling_controller.hpp"
#include "burrow/vehicle/rigid_body.hpp"
#endif
#ifdef BURROW_ROS_HAS_EXPLORATION
#include "burrow/exploration/battery.hpp"
#include "burrow/exploration/explorer.hpp"
#endif

namespace burrow_ros {

/// An XmlRpc value (a parameter tree) as YAML text in flow style, for burrow::config.
std::string toYaml(XmlRpc::XmlRpcValue& value);

/// `~config_file` then `~config`. @throws burrow::ConfigError naming the key and value.
burrow::config::LocalPlannerConfig readLocalPlannerConfig(const ros::NodeHandle& pnh);

/// `~odom_frame`, `~body_frame`, `~stabilized_frame`, `~sensor_frame`.
FrameNames readFrames(const ros::NodeHandle& pnh);

/// `~mobility/<field>` for every field of MobilityServicesParams (same names, SI units).
/// @throws burrow::ConfigError from validate().
burrow::MobilityServicesParams readMobilityParams(const ros::NodeHandle& pnh);

/// `~sensor_pose`: `[x, y, z, roll, pitch, yaw]` of the sensor on the body [m, rad]
/// (T_body_sensor); identity when absent. @throws burrow::ConfigError for another length or a
/// non-finite value.
burrow::Transform3 readSensorPose(const ros::NodeHandle& pnh);

#ifdef BURROW_ROS_HAS_TERRAIN
/// Terrain mapper parameters: the analysis from `~config_file` then `~config` (a mapping with
/// `terrain:` in the schema of docs/terrain.md, read by burrow::config over the mapper's defaults;
/// `landing:` is accepted and unused), then `~mapper/<field>` for min_dz_m, max_dz_m,
/// window_half_size_m, max_scans, max_points, inflate_untraversable_m.
/// @throws burrow::ConfigError naming the key and value.
burrow::terrain::TerrainMapperParams readTerrainMapperParams(const ros::NodeHandle& pnh);
#endif

#ifdef BURROW_ROS_HAS_MISSION
/// The mid-level stack: `~config_file` then `~config`, each a mapping with one key `hybrid:` in
/// the schema of a scenario file's `hybrid` section (docs/scenarios.md), read by
/// burrow::config::readHybridSetup over the defaults of HybridSetup.
/// @throws burrow::ConfigError naming the key and value.
burrow::mission::HybridSetup readHybridSetup(const ros::NodeHandle& pnh);
#endif

/// `~<name>` as a double [unit of the name]: `fallback` when absent. @throws burrow::ConfigError
/// naming the parameter when it is set but not a number, or not finite.
double readDouble(const ros::NodeHandle& pnh, const std::string& name, double fallback);
/// `~<name>` as `[x, y, z]`: `fallback` when absent. @throws burrow::ConfigError naming the
/// parameter for another type or length, or a non-finite value.
burrow::Vec3 readVec3(const ros::NodeHandle& pnh, const std::string& name,
                      const burrow::Vec3& fallback);

#ifdef BURROW_ROS_HAS_CONTROL
/// What controller_node runs: the vehicle's model and both controllers' gains.
struct ControllerSetup {
  burrow::vehicle::MultirotorParams vehicle;
  burrow::control::FlightControllerParams flight;
  burrow::control::RollingControllerParams rolling;
};

/// `~vehicle/<field>` for every field of MultirotorParams, `~flight/<field>` for every field of
/// FlightControllerParams (the per-axis gains as `[x, y, z]`; `~flight/attitude/attitude_per_s2`,
/// `~flight/attitude/rate_per_s`), `~rolling/<field>` for every field of RollingControllerParams;
/// same names and SI units as the structs, defaults theirs. Each struct is validated with the
/// parameter's name as the prefix. @throws burrow::ConfigError naming the parameter and value,
/// e.g. "/controller/flight.max_tilt_rad must be in (0, pi/2) (got 2)".
ControllerSetup readControllerSetup(const ros::NodeHandle& pnh);
#endif

#ifdef BURROW_ROS_HAS_EXPLORATION
/// What mission_node runs: the explorer and the battery it is given.
struct ExplorationSetup {
  burrow::exploration::ExplorerParams explorer;
  burrow::exploration::BatteryParams battery;
};

/// The energy model from `~config_file` then `~config`, each a mapping with an optional
/// `vehicle: {body, energy}` (burrow::config::loadVehicleConfig, the keys of a scenario file's
/// `vehicle` section); then `~battery/capacity_j`, `~battery/initial_fraction` and
/// `~explorer/<group>/<field>`: map/{resolution_m, max_range_m, min_range_m, max_cells},
/// graph/{clearance_m, wheel_height_m, body_height_m, air_cost_factor},
/// cluster/{max_cluster_extent_m, min_cluster_cells}, score/{gain_range_m, gain_rays, max_gain_m3,
/// min_gain_m3, gain_weight_per_m3, cost_weight, energy_weight_per_kj, max_air_m},
/// mission/{push_distance_m, push_exit_distance_m, base_tolerance_m},
/// return/{ground_speed_mps, air_speed_mps, safety_factor, reserve_j, min_excursion_m}, and
/// trail_spacing_m, replan_period_s, home_lookahead_m; defaults those of the structs. Validated.
/// @throws burrow::ConfigError naming the key or parameter and the value.
ExplorationSetup readExplorationSetup(const ros::NodeHandle& pnh);
#endif

}  // namespace burrow_ros
