#pragma once
/// @file
/// The exploration run (scenario goal `explore`, issue 19): a burrow::exploration::Explorer fed
/// the run's scans, odometry and energy each planning cycle; its goal and mode go to the local
/// planner (ground, aerial) or the hybrid mission. Internal to the runner.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "burrow/core/goal.hpp"
#include "burrow/core/point_cloud.hpp"
#include "burrow/core/state.hpp"
#include "burrow/exploration/explorer.hpp"
#include "burrow/exploration/goal_watchdog.hpp"
#include "burrow/scenario/runner.hpp"

namespace burrow::scenario::detail {

/// What one planning cycle hands the explorer.
struct ExploreCycleInput {
  double t{0.0};                     ///< simulated time [s]
  const std::optional<State>& odom;  ///< last odometry measurement (odometry frame)
  const PointCloud& cloud;           ///< LIDAR scan, sensor frame
  const Transform3& T_body_sensor;   ///< sensor extrinsics
  MobilityMode vehicle_mode{MobilityMode::Ground};
  bool localisation_lost{false};
  bool stuck{false};          ///< the planner / hybrid mission stuck for explore.stuck_s
  double energy_used_j{0.0};  ///< electrical energy so far [J]
  double speed_mps{0.0};      ///< true speed, for "landed" [m/s]
};

/// What the runner does with the cycle.
struct ExploreCommand {
  bool hold{true};  ///< stop where it is (Start, Land, Finished)
  Goal goal{};      ///< the local planner's goal (odometry frame) when not holding
  MobilityMode mode{MobilityMode::Ground};  ///< the explorer's mode for the goal
  /// Hybrid runs: a new goal for the hybrid mission (odometry frame), set when it moved > 1 m.
  std::optional<Vec3> mission_goal_odom;
  /// Hybrid runs: the hybrid mission follows walls without a goal (wall_following, exploring).
  bool follow_walls{false};
};

/// Drives the explorer for one run. Not thread safe.
class ExploreRun {
 public:
  /// @param network the tunnel network's parameters when the environment is one (centre line)
  /// @param T_odom_world the odometry frame's pose at the start (centre line -> map)
  ExploreRun(const ExploreSetup& setup, RunMode mode, const Vec3& base_odom,
             const sim::EnergyParams& energy,
             const std::optional<sim::TunnelNetworkParams>& network,
             const Transform3& T_odom_world);

  ExploreCommand cycle(const ExploreCycleInput& in);

  [[nodiscard]] bool finished() const;
  /// Successful when it returned, else Stuck (the exploration outcome says why).
  [[nodiscard]] Status status() const;
  [[nodiscard]] std::string reason() const;
  /// The outcome; `run_status` is the run's terminal status (collided / stuck / timeout when the
  /// mission had not finished).
  [[nodiscard]] ExplorationResult summary(Status run_status, double energy_used_j, double t) const;
  [[nodiscard]] const exploration::Explorer& explorer() const { return explorer_; }

 private:
  /// The point `lookahead_m` along `path` from its point nearest `position` (the path's end, or
  /// `fallback` when the path is empty).
  [[nodiscard]] static Vec3 carrot(const std::vector<Vec3>& path, const Vec3& position,
                                   double lookahead_m, const Vec3& fallback);
  /// The exploration map's path (cell centres) from the cell of `from` to the source of `field`;
  /// `air` gets 1 per point of an air node.
  [[nodiscard]] std::vector<Vec3> fieldPath(const exploration::CostField& field, const Vec3& from,
                                            std::vector<char>& air) const;
  /// The hybrid mission's goal on `path`: the carrot `lookahead_m` along it; an air node (the
  /// middle of a shaft, where the mission would hover at the passage's middle height) moves on
  /// along the path to the next rolling node or the path's end while it stays within 7 m
  /// horizontally of the vehicle (inside the mission's 16 m grid).
  [[nodiscard]] static Vec3 missionCarrot(const std::vector<Vec3>& path,
                                          const std::vector<char>& air, const Vec3& position,
                                          double lookahead_m, const Vec3& fallback);

  ExploreSetup setup_;
  RunMode mode_;
  Vec3 base_;
  exploration::Explorer explorer_;
  exploration::GoalWatchdog watchdog_;  // gives up goals the vehicle cannot make known
  std::size_t seen_replans_{0};
  std::vector<Vec3> path_;  // vehicle -> frontier goal on the exploration map (odometry frame)
  std::vector<char> path_air_;
  std::vector<char> home_air_;
  std::vector<Vec3> home_path_;        // vehicle -> base on the exploration map (odometry frame)
  std::vector<Vec3> centreline_odom_;  // samples the mode can reach
  std::vector<double> centreline_w_;   // metres each sample stands for
  double centreline_m_{0.0};
  double sample_m_{1.0};
  std::optional<double> last_insert_;
  double next_volume_t_{0.0};
  std::vector<std::pair<double, double>> volume_;
  std::optional<Vec3> mission_goal_;
  std::vector<Vec3f> points_;
  exploration::MissionOutput last_out_;
  std::optional<Vec3> last_position_;  // for the realised speed (time limit)
  double travelled_m_{0.0};
  bool time_up_{false};  // commanded home by the time limit
};

}  // namespace burrow::scenario::detail
