#pragma once
/// @file
/// Gives up a frontier goal the vehicle cannot make known: one it stays near without the frontier
/// going away, or pursues for too long. Roof and floor cells grazed by the beams can stay
/// frontiers from every place the vehicle can reach (docs/mission.md "In the simulator"); the
/// simulator's exploration runs and the ROS mission_node both watch their explorer with this.

#include <cstddef>
#include <optional>

#include "burrow/core/types.hpp"
#include "burrow/exploration/explorer.hpp"

namespace burrow::exploration {

struct GoalWatchdogParams {
  double near_radius_m{4.0};    ///< "near the goal": within this distance of it [m], > 0
  double near_timeout_s{10.0};  ///< near the goal this long without it going away: abandon [s], > 0
  double pursue_factor{6.0};    ///< pursued for this many near_timeout_s in all: abandon, >= 1
  double same_goal_m{1.0};      ///< a goal that moves less than this is the same goal [m], >= 0
  double abandon_radius_m{1.5};  ///< frontier cells this close to it are abandoned [m], > 0

  /// @throws ConfigError naming the bad field and its value.
  void validate() const;
};

/// Watches the explorer's current frontier goal. Not thread safe.
class GoalWatchdog {
 public:
  /// @throws ConfigError on bad params.
  explicit GoalWatchdog(const GoalWatchdogParams& params = {});

  /// After each Explorer::step(): while the mission goes to or pushes a frontier, times the
  /// last replan's best goal and abandons it (Explorer::abandonGoal) when it is due.
  /// @param position_odom the vehicle [m]; @param t_s mission time [s]
  /// @return the abandoned goal (odometry frame) [m], if this call abandoned one
  std::optional<Vec3> update(Explorer& explorer, MissionState state, const Vec3& position_odom,
                             double t_s);

  /// Goals abandoned so far.
  [[nodiscard]] std::size_t abandoned() const { return abandoned_; }

 private:
  GoalWatchdogParams params_;
  std::optional<Vec3> goal_;
  double goal_since_{0.0};
  std::optional<double> near_since_;
  std::size_t abandoned_{0};
};

}  // namespace burrow::exploration
