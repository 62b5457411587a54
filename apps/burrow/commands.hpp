#pragma once
/// @file
/// Subcommands of the `burrow` tool. Each registers itself on the app and sets `action` to the
/// function that runs it when its subcommand was given. Actions return the process exit code:
/// 0 success, 1 the job ran but did not meet its expectations, 2 bad input or configuration
/// (also a bad option value, found by the validators of option_checks.hpp while parsing),
/// 128 + signal when SIGINT / SIGTERM stopped a job that wrote its partial results (interrupt.hpp).
/// Output directories are checked before the work starts (output_directory.hpp).

#include <CLI/CLI.hpp>
#include <functional>

namespace burrow::apps {

using Action = std::function<int()>;

void registerDemoCommand(CLI::App& app, Action& action);
#ifdef BURROW_HAS_TERRAIN
void registerTerrainCommand(CLI::App& app, Action& action);
#endif
#ifdef BURROW_HAS_MESH
void registerMeshCommand(CLI::App& app, Action& action);
#endif
#ifdef BURROW_HAS_SIM
void registerSimCommand(CLI::App& app, Action& action);
void registerMergeCommand(CLI::App& app, Action& action);
#endif
#ifdef BURROW_HAS_ESTIMATION
void registerEstimateCommand(CLI::App& app, Action& action);
#endif
#ifdef BURROW_HAS_SYSID
void registerSysidCommand(CLI::App& app, Action& action);
#endif
#ifdef BURROW_HAS_ROS
void registerReplayCommand(CLI::App& app, Action& action);
#endif

}  // namespace burrow::apps
