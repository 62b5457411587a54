#include "burrow_ros/parameters.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "burrow/config/yaml_node.hpp"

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

}  // namespace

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

}  // namespace burrow_ros
