#pragma once
/// @file
/// Creates planners by name ("motion_primitives", "wall_follower", "potential_field").

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "burrow/planning/baselines.hpp"
#include "burrow/planning/motion_primitive_planner.hpp"

namespace burrow {

/// Parameters of every planner kind; `kind` picks one.
struct PlannerConfig {
  std::string kind{"motion_primitives"};
  MotionPrimitivePlannerParams motion_primitives{MotionPrimitivePlannerParams::defaults()};
  WallFollowerParams wall_follower{};
  PotentialFieldParams potential_field{};
};

/// Names accepted by makePlanner.
std::vector<std::string> plannerNames();

/// @throws ConfigError for an unknown kind or invalid parameters.
std::unique_ptr<Planner> makePlanner(const PlannerConfig& config);

}  // namespace burrow
