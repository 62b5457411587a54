#pragma once
/// @file
/// YAML -> simulation suite (burrow::scenario::Suite). The schema, with a complete example, is in
/// docs/scenarios.md. In short:
///
///     name: default
///     seed: 1
///     sim: {dt_s: 0.01}
///     include: [robustness.yaml]        # relative to this file, appended after `environments`
///     defaults:                         # any environment option below, for every environment
///       timeout_s: 60
///       planner: {local_planner: {...}, planner: {kind: motion_primitives, ...}}
///     environments:
///       - name: corridor_2
///         builtin: corridor_2           # or generator: {type: corridor, width_m: 2}
///                                       # or meshes: [{file: tunnel.obj, scale: 1, pose: {...}}]
///         modes: [ground, aerial]
///         expected: successful          # or {ground: stuck, aerial: successful}
///
/// Every error is a ConfigError "<file>:<line>: <key path>: <problem> (got '<value>')".

#include <filesystem>

#include "burrow/config/yaml_node.hpp"
#include "burrow/scenario/scenario.hpp"

namespace burrow::config {

/// Loads a scenario file and the files it includes. Relative mesh paths are resolved against the
/// directory of the file that names them. Unknown keys are errors.
/// @throws ConfigError naming the file, line and key (also for an include cycle or a missing
///         included file).
scenario::Suite loadSuiteFile(const std::filesystem::path& path);

/// Reads the environment options present under `node` (a mapping: the `defaults` section or an
/// environment entry) over `env`. With `allow_source` the identity keys (name, enabled, builtin,
/// generator, meshes, seed) are accepted too. `base_dir` resolves relative mesh paths.
/// @throws ConfigError naming the file, line and key.
void readEnvironmentOptions(const YamlNode& node, scenario::ScenarioEnvironment& env,
                            bool allow_source, const std::filesystem::path& base_dir);

/// Reads the keys present under `node` (the `hybrid` mapping of an environment, schema in
/// docs/scenarios.md "Hybrid runs") over `setup`, then validates it. Unknown keys are errors.
/// Used by the scenario loader and by the ROS mid_level_planner_node.
/// @throws ConfigError naming the file, line and key.
void readHybridSetup(const YamlNode& node, scenario::HybridSetup& setup);

}  // namespace burrow::config
