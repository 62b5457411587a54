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

}  // namespace burrow_ros
