#pragma once
/// @file
/// The mid-level stack of a hybrid run: local map, terrain layer, hybrid A*, the hybrid client
/// and the mobility services, wired as the thesis's nodes are (§3.3, §7.4). Middleware free: the
/// simulator's runner and the ROS `mid_level_planner_node` both drive it.

#include <deque>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "burrow/core/goal.hpp"
#include "burrow/core/position_target.hpp"
#include "burrow/core/state.hpp"
#include "burrow/mapping/astar.hpp"
#include "burrow/mapping/local_map.hpp"
#include "burrow/mapping/traversability_layer.hpp"
#include "burrow/mapping/voxel_grid3.hpp"
#include "burrow/mission/hybrid_setup.hpp"
#include "burrow/mission/roll_fly_policy.hpp"
#include "burrow/mobility/hybrid_client.hpp"
#include "burrow/mobility/mobility_services.hpp"
#include "burrow/mobility/mode_hysteresis.hpp"
#include "burrow/terrain/terrain_mapper.hpp"

namespace burrow::mission {

/// What the vehicle does this cycle.
struct MissionCommand {
  /// True: the local planner plans towards `goal` in `mode` (Fly to, Drive to, the forward
  /// modes). False: `direct` goes straight to the controller (Idle, Hover, Take off, Land: motion
  /// in place that the primitives, at most 15 deg of elevation, cannot express).
  bool use_planner{false};
  Goal goal{};
  MobilityMode mode{MobilityMode::Ground};
  PositionTarget direct{};  ///< odometry frame
};

/// Counters for the run's result.
struct MissionStats {
  std::uint64_t replans{0};
  std::uint64_t paths_found{0};
  std::uint64_t take_offs{0};
  std::uint64_t landings{0};
  std::uint64_t refused{0};  ///< service requests the transition table refused
  std::uint64_t map_resets{0};
  std::uint64_t terrain_failures{0};  ///< analyses that failed (planned without the layer)
  /// Replans whose take-off or landing the hysteresis held back (dwell or budget).
  std::uint64_t held_switches{0};
  /// Replans that wanted to take off where the column above the body was not free (a roof or a
  /// shelf's lip within the take-off height) and rolled on instead.
  std::uint64_t held_take_offs{0};
};

/// Mid-level planning loop of a hybrid mission (frames: odometry unless stated).
class HybridMission {
 public:
  /// @param goal_odom mission goal in the odometry frame [m]
  /// @param floor_z, ceiling_z vertical extent of the environment [m] (grid bounds)
  HybridMission(const HybridSetup& setup, const Vec3& goal_odom, double floor_z, double ceiling_z);

  /// Every odometry measurement (dropouts and jumps reset the map).
  void onOdometry(const State& measured);
  /// Every LIDAR scan; inserted into the map at map_insert_period_s.
  /// @param contact_z_odom rolling: z of the ground under the wheels (odometry frame [m]); the
  ///        footprint goes into the map as ground
  void onScan(const PointCloud& scan_sensor, const Transform3& T_odom_sensor, double t,
              std::optional<double> contact_z_odom = std::nullopt);
  /// The downward height sensor's cloud (body frame) with the body pose: inserted with the scans,
  /// it shows the ground right under a flying vehicle that the LIDAR's rings never see.
  void onBottomCloud(std::span<const Vec3f> points_body, const Transform3& T_odom_body);

  /// One cycle at the planner rate.
  /// @param odom latest odometry state; empty when none yet
  /// @param bottom_cloud downward height-sensor cloud, gravity aligned (roughness before landing)
  MissionCommand update(const std::optional<State>& odom, const Clearance& clearance,
                        PlannerStatus planner_status, double t,
                        std::span<const Vec3f> bottom_cloud);

  /// Set while the mission cannot go on (no path, take-off vetoed): since when and why.
  [[nodiscard]] const std::optional<double>& stuckSince() const { return stuck_since_; }
  [[nodiscard]] const std::string& stuckReason() const { return stuck_reason_; }
  [[nodiscard]] MobilityServiceMode serviceMode() const { return services_.mode(); }
  [[nodiscard]] const MissionStats& stats() const { return stats_; }
  /// Path of the last A* replan (odometry frame [m], start first; air nodes Aerial); empty before
  /// the first replan and after one that found no path.
  [[nodiscard]] const std::vector<PathNode>& lastPath() const { return last_path_; }
  /// Mission goal in the odometry frame [m] (the constructor's, or the last setGoal()).
  [[nodiscard]] const Vec3& goal() const { return goal_odom_; }
  /// Replaces the mission goal (odometry frame [m]); the next update() replans towards it. The
  /// map, the terrain and the mobility service state are kept.
  /// The roll / fly switch budget and progress carry over to the new goal.
  void setGoal(const Vec3& goal_odom);
  /// Wall following without a goal (the thesis's "navigate on without a goal"; issue 19's
  /// wall-following baseline for hybrid runs). While on and rolling (or idle on the ground),
  /// update() does not replan: it hands the local planner Goal::wallFollowing() in ground mode
  /// (Drive forward for the mobility services). A vehicle in the air (or taking off / landing)
  /// carries on towards the mission goal until it rolls. Off: the next update() replans.
  void setFollowWalls(bool on);
  [[nodiscard]] bool followsWalls() const { return follow_walls_; }
  /// The roll / fly hysteresis (switch count, budget, progress).
  [[nodiscard]] const ModeHysteresis& hysteresis() const { return roll_fly_.hysteresis(); }

 private:
  void replan(const State& odom, const Clearance& clearance, double t,
              std::span<const Vec3f> bottom_cloud);
  void send(const ServiceRequest& request, double t);
  /// Flying: the z [m, odometry] to fly to at path node `wp`: the path's z, raised towards the
  /// §7.3 height the clearance sensors give (the middle of the passage, clamped) as far as the
  /// grid's column at `wp` is traversable. Not the path's z alone: A* air nodes cost the same at
  /// any height, so the path hugs the floor at rolling height.
  [[nodiscard]] double flyingZ(const State& odom, const Clearance& clearance,
                               const PathNode& wp) const;
  void setStuck(double t, std::string reason);
  /// Keeps every return of the scan below the body within 3 m of it for 2 s (flying only): the
  /// -15 deg ring sees the ground beside a landing spot from about 2-3 m away.
  void rememberNearReturns(const PointCloud& scan_sensor, const Transform3& T_odom_sensor, double t,
                           bool rolling);
  /// Highest remembered return within `radius` of `xy` below `below_z` (odometry frame [m]).
  [[nodiscard]] std::optional<double> highestNearReturn(const Vec2& xy, double radius,
                                                        double below_z) const;

  HybridSetup setup_;
  Vec3 goal_odom_;
  double floor_z_;
  double ceiling_z_;
  LocalMap map_;
  terrain::TerrainMapper terrain_;
  AStarPlanner astar_;
  AStarPlanner astar_flying_;          ///< unknown voxels at flying_unknown_cost_factor
  RollFlyPolicy roll_fly_;             ///< the roll / fly decision and its hysteresis
  std::optional<Vec3> last_position_;  ///< of the last update() [m, odometry]
  HybridClient client_;
  MobilityServices services_;
  VoxelGrid3 grid_;
  std::optional<TraversabilityLayer> layer_;  ///< of the last replan
  /// Terrain analysis of the last replan: its per-column elevation is the mission's ground model
  /// (steadier than the voxels: accumulated points, no free-space carving, no 0.2 m steps).
  std::optional<terrain::TerrainMap> terrain_map_;
  std::deque<ServiceRequest> queue_;
  double next_insert_t_{0.0};
  double next_replan_t_{0.0};
  std::uint64_t last_reset_count_{0};
  std::optional<double> rolling_contact_z_;
  bool vertical_fly_to_{false};  ///< the last plan asked for a climb / descent in place
  bool follow_walls_{false};     ///< setFollowWalls()
  std::optional<double> stuck_since_;
  std::optional<double> no_path_since_;
  /// Since when take-offs are held for a column that is not free [s], and the distance to the
  /// goal then [m].
  std::optional<double> held_take_off_since_;
  double held_take_off_to_goal_m_{0.0};
  std::string stuck_reason_;
  MissionStats stats_;
  std::deque<std::pair<double, std::vector<Vec3f>>> near_returns_;  ///< (stamp, odometry frame)
  std::vector<PathNode> last_path_;  ///< of the last replan (lastPath())
  std::vector<Vec3f> scratch_;
  std::vector<Vec3f> bottom_odom_;
  Vec3 bottom_origin_{Vec3::Zero()};
  std::optional<Vec3> body_odom_;
};

}  // namespace burrow::mission
