#include "burrow/planning/planner_factory.hpp"

#include "burrow/core/error.hpp"

namespace burrow {

std::vector<std::string> plannerNames() { return {"motion_primitives", "wall_follower", "potential_field"}; }

std::unique_ptr<Planner> makePlanner(const PlannerConfig& config) {
  if (config.kind == "motion_primitives") {
    return std::make_unique<MotionPrimitivePlanner>(config.motion_primitives);
  }
  if (config.kind == "wall_follower") {
    return std::make_unique<WallFollowerPlanner>(config.wall_follower);
  }
  if (config.kind == "potential_field") {
    return std::make_unique<PotentialFieldPlanner>(config.potential_field);
  }
  throw ConfigError("planner.kind must be one of motion_primitives, wall_follower, potential_field (got '" +
                    config.kind + "')");
}

}  // namespace burrow
