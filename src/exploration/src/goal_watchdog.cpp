#include "burrow/exploration/goal_watchdog.hpp"

#include <cmath>
#include <string>

#include "burrow/core/error.hpp"

namespace burrow::exploration {
namespace {

void require(bool ok, const char* field, const char* rule, double value) {
  if (!ok) {
    throw ConfigError(std::string("GoalWatchdogParams.") + field + " must be " + rule + " (got " +
                      std::to_string(value) + ")");
  }
}

}  // namespace

void GoalWatchdogParams::validate() const {
  require(std::isfinite(near_radius_m) && near_radius_m > 0.0, "near_radius_m", "> 0",
          near_radius_m);
  require(std::isfinite(near_timeout_s) && near_timeout_s > 0.0, "near_timeout_s", "> 0",
          near_timeout_s);
  require(std::isfinite(pursue_factor) && pursue_factor >= 1.0, "pursue_factor", ">= 1",
          pursue_factor);
  require(std::isfinite(same_goal_m) && same_goal_m >= 0.0, "same_goal_m", ">= 0", same_goal_m);
  require(std::isfinite(abandon_radius_m) && abandon_radius_m > 0.0, "abandon_radius_m", "> 0",
          abandon_radius_m);
}

GoalWatchdog::GoalWatchdog(const GoalWatchdogParams& params) : params_(params) {
  params_.validate();
}

std::optional<Vec3> GoalWatchdog::update(Explorer& explorer, MissionState state,
                                         const Vec3& position_odom, double t_s) {
  const bool exploring =
      state == MissionState::TransitionToFrontier || state == MissionState::PushFrontier;
  const auto& rp = explorer.lastReplan();
  if (!exploring || !rp.best) {
    return std::nullopt;
  }
  const Vec3 g = rp.frontiers[*rp.best].cluster.goal_odom;
  if (!goal_ || (*goal_ - g).norm() > params_.same_goal_m) {
    goal_ = g;
    goal_since_ = t_s;
    near_since_.reset();
  }
  if (!near_since_ && (position_odom - g).norm() <= params_.near_radius_m) {
    near_since_ = t_s;
  }
  const bool near_too_long = near_since_ && t_s - *near_since_ >= params_.near_timeout_s;
  const bool pursued_too_long = t_s - goal_since_ >= params_.pursue_factor * params_.near_timeout_s;
  if (!near_too_long && !pursued_too_long) {
    return std::nullopt;
  }
  explorer.abandonGoal(g, params_.abandon_radius_m);
  ++abandoned_;
  goal_.reset();
  return g;
}

}  // namespace burrow::exploration
