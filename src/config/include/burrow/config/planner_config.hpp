#pragma once
/// @file
/// YAML <-> local planner parameters. The schema is documented in docs/configuration.md.

#include <filesystem>

#include "burrow/config/yaml_node.hpp"
#include "burrow/planning/local_planner.hpp"
#include "burrow/planning/planner_factory.hpp"

namespace burrow::config {

/// Everything the local planner node needs.
struct LocalPlannerConfig {
  LocalPlannerParams local_planner{};
  PlannerConfig planner{};
};

/// Reads the keys present under `node` (a mapping with optional `local_planner` and `planner`
/// children) over `defaults`, then validates. Unknown keys are errors.
/// @throws ConfigError "<file>:<line>: <key>: <problem> (got '<value>')"
LocalPlannerConfig loadLocalPlannerConfig(const YamlNode& node, LocalPlannerConfig defaults = {});

/// Same, from a file.
LocalPlannerConfig loadLocalPlannerConfigFile(const std::filesystem::path& path);

/// Partial readers, reused by the scenario loader.
void readCloudParams(const YamlNode& node, CloudFilterParams& params);
void readPrimitiveParams(const YamlNode& node, PrimitiveParams& params);
void readPlannerConfig(const YamlNode& node, PlannerConfig& config);
void readLocalPlannerParams(const YamlNode& node, LocalPlannerParams& params);

}  // namespace burrow::config
