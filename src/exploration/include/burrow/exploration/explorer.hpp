#pragma once
/// @file
/// The exploration mission on the vehicle: the exploration map, the frontier replan, the visited
/// trail and the mission state machine wired together. It takes scans and states and gives the
/// goal, mode and behaviour for the mobility services / the hybrid mission. Knows no simulator.

#include <array>
#include <cstddef>
#include <optional>
#include <span>

#include "burrow/core/modes.hpp"
#include "burrow/core/types.hpp"
#include "burrow/exploration/battery.hpp"
#include "burrow/exploration/exploration_map.hpp"
#include "burrow/exploration/frontier_planner.hpp"
#include "burrow/exploration/frontier_views.hpp"
#include "burrow/exploration/mission_state_machine.hpp"

namespace burrow::exploration {

/// Everything the explorer needs.
struct ExplorerParams {
  ExplorationMapParams map;
  /// The hybrid A*'s graph at the exploration map's resolution (clearance, heights, air factor).
  AStarParams graph{.wheel_height_m = 0.4, .clearance_m = 0.3, .body_height_m = 0.4};
  ClusterParams cluster;
  FrontierScoreParams score;
  MissionParams mission;
  sim::EnergyParams energy;
  double trail_spacing_m{0.5};   ///< [m], > 0
  double replan_period_s{1.0};   ///< frontiers are rescored at most this often [s], >= 0
  double home_lookahead_m{1.0};  ///< the return waypoint lies this far along the way home [m], > 0
  /// Frontier cells the sensor had in view from several poses and left unknown are no frontier
  /// (frontier_views.hpp); views.enabled = false keeps every frontier cell.
  FrontierViewParams views;
  /// The energy of a way home (and to a frontier) is costed at no less than the energy per metre
  /// the vehicle has realised so far in each mode (energy drawn / distance travelled while
  /// exploring or returning, once it has travelled realised_rate_min_m in that mode), and with no
  /// smaller share flown than the trail's so far. The mobility layer may fly where the map path
  /// rolls (a hybrid mission takes off over rubble or unseen ground) and goes slower than the
  /// cruise speed (more hover energy per metre): the nominal rates alone underestimate the way
  /// home. false: the nominal rates and the map path's mix.
  bool realised_rates{true};
  double realised_rate_min_m{10.0};  ///< [m], > 0

  /// @throws ConfigError naming the bad field and its value.
  void validate() const;
};

/// One step's inputs from the vehicle.
struct ExplorerInput {
  double time_s{0.0};                       ///< [s]
  Vec3 position_odom{Vec3::Zero()};         ///< [m]
  MobilityMode mode{MobilityMode::Ground};  ///< current mode
  double energy_left_j{0.0};                ///< battery [J]
  MissionCommand command{MissionCommand::Continue};
  bool localisation_ok{true};  ///< false once the estimator lost track (the map turns untrusted)
  bool landed{false};
  bool stuck{false};
};

/// Exploration map + frontier planner + trail + state machine. Not thread safe.
class Explorer {
 public:
  /// @param base_odom the base [m], odometry frame. @throws ConfigError on bad params.
  explicit Explorer(const Vec3& base_odom, const ExplorerParams& params = {});

  /// Adds a scan in the odometry frame (see ExplorationMap::insertScan) and counts the frontier
  /// views of a level sensor at `sensor_origin_odom` (FrontierViews::observe).
  ExplorationInsertStats insertScan(std::span<const Vec3f> points_odom,
                                    const Vec3& sensor_origin_odom);
  /// The same with the sensor's pose in the odometry frame (its rotation sets the field of view).
  ExplorationInsertStats insertScan(std::span<const Vec3f> points_odom,
                                    const Transform3& T_odom_sensor);

  /// One decision: trail, replan (at most every replan_period_s), way home, state machine.
  MissionOutput step(const ExplorerInput& input);

  [[nodiscard]] const ExplorationMap& map() const { return map_; }
  [[nodiscard]] const ReplanResult& lastReplan() const { return last_; }
  /// The frontier planner (its vehicleField() is the last replan's, on the grid of that replan).
  [[nodiscard]] const FrontierPlanner& planner() const { return planner_; }
  /// Abandons a frontier goal (FrontierPlanner::abandon) [m]; the next step() replans.
  void abandonGoal(const Vec3& goal_odom, double radius_m) {
    planner_.abandon(goal_odom, radius_m);
    last_replan_s_.reset();
  }
  /// Replans run so far: a change means lastReplan() and planner() match the current grid.
  [[nodiscard]] std::size_t replanCount() const { return replans_; }
  [[nodiscard]] const MissionStateMachine& mission() const { return mission_; }
  [[nodiscard]] const FrontierViews& views() const { return views_; }
  /// The energy per metre the return decision uses now (nominal, or realised_rates).
  [[nodiscard]] const EnergyRates& effectiveRates() const { return effective_; }
  /// The share of the way home costed as flown by the last step [0, 1].
  [[nodiscard]] double homeAirShare() const { return home_air_share_; }
  [[nodiscard]] const Trail& trail() const { return trail_; }
  [[nodiscard]] MissionStateMachine& mission() { return mission_; }
  /// The base lies in observed free space: its cell is Free and not within the clearance of an
  /// occupied cell. Insert the first scan (taken at the base) before the first step().
  [[nodiscard]] bool baseFree() const;

 private:
  ExplorerParams params_;
  Vec3 base_;
  ExplorationMap map_;
  FrontierPlanner planner_;
  Trail trail_;
  MissionStateMachine mission_;
  FrontierViews views_;
  ReplanResult last_;
  EnergyRates nominal_;
  EnergyRates effective_;
  double home_air_share_{0.0};
  // Realised energy and distance per mode (0 ground, 1 air) and the last step's position / energy.
  std::array<double, 2> spent_j_{0.0, 0.0};
  std::array<double, 2> travelled_m_{0.0, 0.0};
  std::optional<Vec3> prev_position_;
  double prev_energy_j_{0.0};
  std::optional<double> last_replan_s_;
  std::size_t replans_{0};
};

}  // namespace burrow::exploration
