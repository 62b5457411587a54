#include "burrow/planning/local_planner.hpp"

#include <stdexcept>

#include "burrow/core/error.hpp"

namespace burrow {

void LocalPlannerParams::validate() const {
  cloud.validate();
  try {
    history.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  if (planning_frame != Frame::Odometry && planning_frame != Frame::GravityAlignedBody) {
    throw ConfigError("local_planner.planning_frame must be odometry or gravity_aligned_body (got " +
                      std::string(toString(planning_frame)) + ")");
  }
  if (kd_leaf_size == 0) {
    throw ConfigError("local_planner.kd_leaf_size must be > 0 (got 0)");
  }
}

LocalPlanner::LocalPlanner(LocalPlannerParams params, std::unique_ptr<Planner> planner)
    : params_((params.validate(), std::move(params))),
      planner_(std::move(planner)),
      processor_(params_.cloud),
      history_(params_.history),
      tree_(params_.kd_leaf_size) {
  if (!planner_) {
    throw std::invalid_argument("LocalPlanner needs a planner");
  }
}

StatePushResult LocalPlanner::onState(const State& state) { return history_.push(state); }

void LocalPlanner::wait(double stamp, std::string reason) {
  result_.status = PlannerStatus::Waiting;
  result_.reason = std::move(reason);
  result_.selected.reset();
  result_.evaluations.clear();
  result_.primitives.primitives.clear();
  result_.primitives.samples.clear();
  result_.target = PositionTarget{};
  result_.target.stamp = stamp;
  result_.target.mobility_mode = mode_;
  result_.target.xy_control = ControlMode::Velocity;
  result_.target.z_control = ControlMode::Velocity;
  result_.target.xy_frame = Frame::GravityAlignedBody;
}

const PlanResult& LocalPlanner::onCloud(const PointCloud& raw) {
  auto at_stamp = history_.lookup(raw.stamp);
  if (!at_stamp) {
    wait(raw.stamp, "no state at the cloud's stamp: " + std::string(toString(at_stamp.error())));
    return result_;
  }
  const bool truncate = mode_ == MobilityMode::Ground ? params_.truncate_ground_in_ground_mode
                                                      : params_.truncate_ground_in_aerial_mode;
  processor_.setGroundTruncation(truncate);
  processor_.process(raw, *at_stamp, params_.planning_frame, processed_);
  if (processed_.status == CloudStatus::Noisy) {
    wait(raw.stamp, "noisy cloud: no point survived filtering");
    return result_;
  }
  tree_.build(processed_.points);

  auto now = history_.latest();
  PlanningInput input;
  input.obstacles = &tree_;
  input.frame = params_.planning_frame;
  input.state = now ? *now : *at_stamp;
  input.goal = goal_;
  input.mode = mode_;
  input.clearance = clearance_;
  input.stamp = input.state.stamp;
  if (params_.planning_frame == Frame::GravityAlignedBody) {
    // The cloud is in the gravity-aligned body frame at its own stamp; the primitives start at
    // the origin of that frame, so use the state at the cloud's stamp for velocity and heading.
    input.state = *at_stamp;
  }
  planner_->plan(input, result_);
  return result_;
}

}  // namespace burrow
