#include "burrow/planning/planner.hpp"

namespace burrow {

std::string_view toString(PrimitiveClass c) {
  switch (c) {
    case PrimitiveClass::Free:
      return "free";
    case PrimitiveClass::NearCollision:
      return "near_collision";
    case PrimitiveClass::Collision:
      return "collision";
    case PrimitiveClass::Infeasible:
      return "infeasible";
  }
  return "unknown";
}

Vec3 goalInPlanningFrame(const Goal& goal, const State& state_odom, Frame frame) {
  const bool goal_in_body = goal.frame != Frame::Odometry;
  if (frame == Frame::Odometry) {
    return goal_in_body ? Vec3(state_odom.odomFromGravityAlignedBody() * goal.position) : goal.position;
  }
  return goal_in_body ? goal.position
                      : Vec3(state_odom.odomFromGravityAlignedBody().inverse() * goal.position);
}

PrimitiveStart startInPlanningFrame(const State& state_odom, Frame frame) {
  PrimitiveStart start;
  if (frame == Frame::Odometry) {
    start.position = state_odom.position;
    start.velocity = state_odom.velocity;
    start.acceleration = state_odom.acceleration;
    start.heading_rad = state_odom.yaw;
  } else {
    start.velocity = state_odom.velocityInGravityAlignedBody();
    start.acceleration = state_odom.accelerationInGravityAlignedBody();
  }
  return start;
}

}  // namespace burrow
