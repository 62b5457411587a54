#include "burrow/config/terrain_config.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

namespace burrow::config {
namespace {

// Struct validation names fields by path; add the file and line of the mapping they came from.
template <typename Check>
void validateAt(const YamlNode& node, Check&& check) {
  try {
    check(node.path());
  } catch (const ConfigError& e) {
    throw ConfigError(node.file() + ":" + std::to_string(node.line()) + ": " + e.what());
  }
}

// Angles are given in degrees; check them under their own key so that the message names it.
void readAngle(const YamlNode& node, std::string_view key, double& radians) {
  if (!node.has(key)) {
    return;
  }
  node.readDegrees(key, radians);
  const double deg = radians * 180.0 / 3.14159265358979323846;
  if (!(deg > 0.0 && deg < 90.0)) {
    std::ostringstream value;
    value << deg;
    node.fail(key, "must be in (0, 90) deg", value.str());
  }
}

std::optional<terrain::RansacGather> parseGather(std::string_view text) {
  if (text == "kdtree") {
    return terrain::RansacGather::KdTree;
  }
  if (text == "bucket") {
    return terrain::RansacGather::Bucket;
  }
  return std::nullopt;
}

}  // namespace

void readTerrainParams(const YamlNode& n, terrain::TerrainParams& p,
                       terrain::RansacParams& ransac) {
  n.rejectUnknownKeys({"resolution_m", "min_points_per_cell", "neighbourhood_radius_cells",
                       "min_planar_spread_fraction", "max_cells", "ground", "vehicle", "classes",
                       "ransac"});
  n.read("resolution_m", p.resolution_m);
  n.read("min_points_per_cell", p.min_points_per_cell);
  n.read("neighbourhood_radius_cells", p.neighbourhood_radius_cells);
  n.read("min_planar_spread_fraction", p.min_planar_spread_fraction);
  n.read("max_cells", p.max_cells);
  if (auto g = n.optionalChild("ground")) {
    g->rejectUnknownKeys({"min_z_m", "max_z_m", "window_half_size_m"});
    g->read("min_z_m", p.ground.min_z_m);
    g->read("max_z_m", p.ground.max_z_m);
    g->read("window_half_size_m", p.ground.window_half_size_m);
    validateAt(*g, [&](const std::string& path) { p.ground.validate(path); });
  }
  if (auto v = n.optionalChild("vehicle")) {
    v->rejectUnknownKeys(
        {"wheel_radius_m", "max_roll_slope_deg", "max_step_fraction", "max_roughness_fraction"});
    v->read("wheel_radius_m", p.vehicle.wheel_radius_m);
    readAngle(*v, "max_roll_slope_deg", p.vehicle.max_roll_slope_rad);
    v->read("max_step_fraction", p.vehicle.max_step_fraction);
    v->read("max_roughness_fraction", p.vehicle.max_roughness_fraction);
    validateAt(*v, [&](const std::string& path) { p.vehicle.validate(path); });
  }
  if (auto c = n.optionalChild("classes")) {
    c->rejectUnknownKeys({"easy_slope_fraction", "easy_roughness_fraction", "easy_step_fraction"});
    c->read("easy_slope_fraction", p.classes.easy_slope_fraction);
    c->read("easy_roughness_fraction", p.classes.easy_roughness_fraction);
    c->read("easy_step_fraction", p.classes.easy_step_fraction);
    validateAt(*c, [&](const std::string& path) { p.classes.validate(path); });
  }
  if (auto r = n.optionalChild("ransac")) {
    r->rejectUnknownKeys({"distance_threshold_m", "max_iterations", "gather"});
    r->read("distance_threshold_m", ransac.distance_threshold_m);
    r->read("max_iterations", ransac.max_iterations);
    r->readEnum("gather", ransac.gather, parseGather, "kdtree, bucket");
    validateAt(*r, [&](const std::string& path) { ransac.validate(path); });
  }
  validateAt(n, [&](const std::string& path) { p.validate(path); });
}

void readLandingParams(const YamlNode& n, terrain::LandingParams& p) {
  n.rejectUnknownKeys(
      {"min_points", "max_slope_deg", "max_roughness_m", "max_deviation_m", "min_spread_m"});
  n.read("min_points", p.min_points);
  readAngle(n, "max_slope_deg", p.max_slope_rad);
  n.read("max_roughness_m", p.max_roughness_m);
  n.read("max_deviation_m", p.max_deviation_m);
  n.read("min_spread_m", p.min_spread_m);
  validateAt(n, [&](const std::string& path) { p.validate(path); });
}

TerrainConfig loadTerrainConfig(const YamlNode& root, TerrainConfig c) {
  if (root.isNull()) {
    return c;
  }
  root.rejectUnknownKeys({"terrain", "landing"});
  if (auto t = root.optionalChild("terrain")) {
    readTerrainParams(*t, c.analysis, c.ransac);
  }
  if (auto l = root.optionalChild("landing")) {
    readLandingParams(*l, c.landing);
  }
  return c;
}

TerrainConfig loadTerrainConfigFile(const std::filesystem::path& path) {
  return loadTerrainConfig(YamlNode::loadFile(path));
}

}  // namespace burrow::config
