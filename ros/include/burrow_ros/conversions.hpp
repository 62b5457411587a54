#pragma once
/// @file
/// Converters between ROS 1 messages and burrow's middleware-free types, in the style of
/// grid_map_ros: free functions `fromMessage(msg)` returning the value or the reason it was
/// rejected, and `toMessage(value, ..., msg)`. No algorithm code and no parameter reads here.
///
/// Frames: the names of burrow's four frames are the caller's (FrameNames, from parameters).
/// Conventions of the messages follow REP 103/105: nav_msgs/Odometry has its pose in
/// header.frame_id (the odometry frame) and its twist in child_frame_id (the body frame).

#include <burrow_msgs/MissionStatus.h>
#include <burrow_msgs/PlannerStatus.h>
#include <burrow_msgs/PositionTarget.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/Range.h>
#include <visualization_msgs/MarkerArray.h>

#include <expected>
#include <optional>
#include <string>
#include <string_view>

#include "burrow/cloud/processor.hpp"
#include "burrow/core/frames.hpp"
#include "burrow/core/goal.hpp"
#include "burrow/core/point_cloud.hpp"
#include "burrow/core/position_target.hpp"
#include "burrow/core/state.hpp"
#include "burrow/mobility/mobility_services.hpp"
#include "burrow/planning/planner.hpp"

#ifdef BURROW_ROS_HAS_TERRAIN
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>

#include <span>

#include "burrow/mapping/astar.hpp"
#include "burrow/terrain/terrain_map.hpp"
#endif

#ifdef BURROW_ROS_HAS_CONTROL
#include <burrow_msgs/ControllerStatus.h>
#include <burrow_msgs/RotorCommand.h>

#include "burrow/control/flight_controller.hpp"
#include "burrow/control/rolling_controller.hpp"
#include "burrow/vehicle/rigid_body.hpp"
#endif

#ifdef BURROW_ROS_HAS_EXPLORATION
#include <burrow_msgs/ExplorationStatus.h>
#include <sensor_msgs/BatteryState.h>

#include "burrow/exploration/explorer.hpp"
#endif

namespace burrow_ros {

/// A converted value, or why the message was rejected (a sentence for the log).
template <class T>
using Result = std::expected<T, std::string>;

/// tf frame names of burrow's frames.
struct FrameNames {
  std::string odom{"odom"};                   ///< Frame::Odometry
  std::string body{"base_link"};              ///< Frame::Body
  std::string stabilized{"base_stabilized"};  ///< Frame::GravityAlignedBody (yaw only)
  std::string sensor{"velodyne"};             ///< Frame::Sensor

  [[nodiscard]] const std::string& name(burrow::Frame frame) const;
  /// The burrow frame called `frame_id`; empty for an unknown name.
  [[nodiscard]] std::optional<burrow::Frame> frameOf(std::string_view frame_id) const;
};

/// Options of the point-cloud converter.
struct CloudOptions {
  /// An organised or unorganised cloud with zero points is rejected unless this is set (a VLP-16
  /// always returns points; an empty message usually means a driver fault).
  bool allow_empty{false};
};

/// Time of a ROS stamp [s].
inline double toSeconds(const ros::Time& t) { return t.toSec(); }
/// ROS stamp of a time [s] (clamped to 0 for negative or non-finite input).
ros::Time toRosTime(double t_s);

/// PointCloud2 (VLP-16 layout: float32 x, y, z; optional intensity, ring, return_type; any point
/// step) -> PointCloud in the sensor frame. Rejected: missing or non-numeric x/y/z fields, big
/// endian data, fields outside the point step, data shorter than width * height * point_step,
/// a zero stamp, an empty cloud (unless allowed).
Result<burrow::PointCloud> fromMessage(const sensor_msgs::PointCloud2& msg,
                                       const CloudOptions& options = {});

/// PointCloud -> PointCloud2 with fields x, y, z, intensity (float32), ring (uint16),
/// return_type (uint8); unorganised (height 1).
void toMessage(const burrow::PointCloud& cloud, const std::string& frame_id,
               sensor_msgs::PointCloud2& msg);

/// Processed cloud (bare points) -> PointCloud2 with float32 x, y, z.
void toMessage(const burrow::ProcessedCloud& cloud, const std::string& frame_id,
               sensor_msgs::PointCloud2& msg);

/// Odometry -> State in the odometry frame. The twist is in child_frame_id (the body frame) and
/// is rotated into the odometry frame. Rejected: header.frame_id not the odometry frame, a zero
/// stamp, non-finite pose or twist, a quaternion whose norm is not within 10 % of 1.
Result<burrow::State> fromMessage(const nav_msgs::Odometry& msg, const FrameNames& frames);

/// State -> Odometry (pose in the odometry frame, twist in the body frame).
void toMessage(const burrow::State& state, const FrameNames& frames, nav_msgs::Odometry& msg);

/// Goal pose -> Goal. The odometry frame gives an odometry goal; the body or the gravity-aligned
/// body frame gives a body goal (moving with the vehicle: x = 1, y = 0 is wall following).
/// Rejected: another frame, non-finite position.
Result<burrow::Goal> fromMessage(const geometry_msgs::PoseStamped& msg, const FrameNames& frames);

/// Goal -> PoseStamped (orientation identity).
void toMessage(const burrow::Goal& goal, double stamp, const FrameNames& frames,
               geometry_msgs::PoseStamped& msg);

/// Range -> clearance [m]. Rejected: non-finite range, or outside [min_range, max_range] (no
/// return; the clearance is then unknown).
Result<double> fromMessage(const sensor_msgs::Range& msg);

/// PositionTarget <-> burrow_msgs/PositionTarget. header.frame_id names the xy frame.
void toMessage(const burrow::PositionTarget& target, const FrameNames& frames,
               burrow_msgs::PositionTarget& msg);
/// Rejected: unknown enum values, non-finite fields used by the control modes.
Result<burrow::PositionTarget> fromMessage(const burrow_msgs::PositionTarget& msg);

/// The Position Target as a velocity command in the gravity-aligned body frame, for vehicles that
/// take velocity commands: velocity control as is (rotated into the body frame); position control
/// as (target - current) / horizon_s, clamped to max_speed_mps, and the yaw error / horizon_s.
void toTwist(const burrow::PositionTarget& target, const burrow::State& latest, double horizon_s,
             double max_speed_mps, const FrameNames& frames, geometry_msgs::TwistStamped& msg);

/// PlanResult -> burrow_msgs/PlannerStatus (counts per class; no geometry).
void toMessage(const burrow::PlanResult& plan, double stamp, std::string_view planner,
               const std::string& frame_id, burrow_msgs::PlannerStatus& msg);

/// Colour of a primitive class in the markers (RGBA): Free blue, NearCollision orange,
/// Collision red, Infeasible grey; the selected primitive is green.
std_msgs::ColorRGBA colorOf(burrow::PrimitiveClass c);

/// Every primitive of a cycle as a MarkerArray in the planning frame `frame_id`:
/// id 0 "primitives" LINE_LIST with a colour per vertex (colorOf), id 1 "selected" LINE_STRIP
/// (green; DELETE when nothing was selected), id 2 "target" SPHERE at the target position
/// (position control; DELETE otherwise).
void toMarkers(const burrow::PlanResult& plan, double stamp, const std::string& frame_id,
               visualization_msgs::MarkerArray& msg);

/// T_a_b -> TransformStamped (parent a, child b).
void toMessage(const burrow::Transform3& T_a_b, double stamp, const std::string& parent,
               const std::string& child, geometry_msgs::TransformStamped& msg);

/// One mid-level planner cycle -> burrow_msgs/MissionStatus (header frame: the odometry frame).
/// @param stamp time of the cycle [s]
/// @param goal the local planner's goal (odometry or gravity-aligned body frame [m])
/// @param stuck_reason set while the mission is stuck (empty otherwise)
void toMessage(double stamp, bool use_planner, burrow::MobilityServiceMode service_mode,
               burrow::MobilityMode mobility_mode, const burrow::Goal& goal,
               const std::optional<std::string>& stuck_reason, const FrameNames& frames,
               burrow_msgs::MissionStatus& msg);

#ifdef BURROW_ROS_HAS_TERRAIN
/// OccupancyGrid value of a terrain class: Easy 0, Difficult 50, Untraversable 100, Unknown -1.
std::int8_t toOccupancy(burrow::terrain::TerrainClass terrain_class);
/// Inverse of toOccupancy for its four values. Rejected: any other value.
Result<burrow::terrain::TerrainClass> terrainClassFromOccupancy(std::int8_t value);

/// Terrain classes -> OccupancyGrid (toOccupancy per cell). The grid is the map's: same
/// resolution, cells (width = cols along x, height = rows along y, row-major from the min corner,
/// as GridSpec::index), origin at the min corner, identity orientation.
/// @param frame_id the map's frame (the odometry frame; the map is gravity aligned)
/// @param origin_z_m z of the grid's plane in that frame [m] (display only)
void toMessage(const burrow::terrain::TerrainMap& map, double stamp, const std::string& frame_id,
               double origin_z_m, nav_msgs::OccupancyGrid& msg);

/// The cells of `map` that hold ground points -> PointCloud2 (height 1), float32 fields
/// x, y (cell centre [m]), z (the fitted plane at the centre, else the mean elevation [m]),
/// elevation (mean z [m]), roughness (variance about the plane [m^2]; NaN without a plane),
/// slope [rad] (NaN without a plane), class (TerrainClass value: 0 unknown, 1 easy, 2 difficult,
/// 3 untraversable), cost (0 easy, (0, 1] difficult, +inf untraversable, NaN unknown).
void toMessage(const burrow::terrain::TerrainMap& map, double stamp, const std::string& frame_id,
               sensor_msgs::PointCloud2& msg);

/// A* path (node centres, the grid's frame) -> nav_msgs/Path; each pose faces the next node (the
/// last one keeps the previous heading). An empty path gives an empty message.
void toMessage(std::span<const burrow::PathNode> path, double stamp, const std::string& frame_id,
               nav_msgs::Path& msg);
#endif

#ifdef BURROW_ROS_HAS_CONTROL
/// Odometry -> the controllers' rigid-body state (odometry frame = the controllers' world frame):
/// pose in header.frame_id, the linear twist (child frame, REP 105) rotated into the odometry
/// frame, the angular twist kept in the body frame [rad/s]. Rotor speeds are not measured: zero.
/// Rejected as fromMessage(const nav_msgs::Odometry&, const FrameNames&).
Result<burrow::vehicle::RigidBodyState> rigidBodyFromMessage(const nav_msgs::Odometry& msg,
                                                             const FrameNames& frames);

/// `target` with its z reference in a frame the controllers take (Odometry or Body): a Ground or
/// Ceiling position becomes an odometry z through the clearances (burrow::zInOdometry; with the
/// clearance unknown, `z_odom`: hold the height); a Ground or Ceiling velocity stays the same
/// vertical velocity, in the odometry frame. Odometry and Body targets are returned unchanged.
/// @param z_odom current z of the body origin in the odometry frame [m]
/// @param clearance latest bottom / top clearances [m]
burrow::PositionTarget withControllerZ(const burrow::PositionTarget& target, double z_odom,
                                       const burrow::Clearance& clearance);

/// Rotor speed commands -> burrow_msgs/RotorCommand. throttle = speed / max_speed_radps clamped
/// to [0, 1]; a non-finite speed is sent as 0 (motors off rather than NaN).
/// @param speed_radps commands [rad/s], RotorVector order (0 FL, 1 RL, 2 RR, 3 FR)
/// @param max_speed_radps the vehicle's maximum rotor speed [rad/s], > 0
/// @param frame_id the body frame
void toMessage(const burrow::vehicle::RotorVector& speed_radps, double max_speed_radps,
               burrow::MobilityMode mode, bool safe_command, double stamp,
               const std::string& frame_id, burrow_msgs::RotorCommand& msg);

/// Snake-case name of a controller status for ControllerStatus.status: ok, non_finite_state,
/// non_finite_target, unsupported_frame, bad_time_step.
std::string statusName(burrow::control::CommandStatus status);
std::string statusName(burrow::control::RollingStatus status);

/// The controller's side of a ControllerStatus: status (statusName), reason (the library's
/// sentence, empty when ok), velocity setpoint (odometry frame [m/s]), collective [N], saturated
/// (tilt or thrust limited). The node's fields (ages, counters, mode) are left as they are.
void toMessage(const burrow::control::FlightCommand& command, burrow_msgs::ControllerStatus& msg);
/// Rolling: velocity_setpoint.x is the forward speed setpoint [m/s] (yawed frame), y and z 0;
/// saturated is the pitch limit.
void toMessage(const burrow::control::RollingCommand& command, burrow_msgs::ControllerStatus& msg);
#endif

#ifdef BURROW_ROS_HAS_EXPLORATION
/// BatteryState -> remaining energy [J]: `percentage` (0..1) x `capacity_j` when it is finite and
/// in [0, 1], else `charge` [Ah] x `voltage` [V] x 3600 when both are finite and >= 0. Rejected:
/// `present` false, or neither usable.
/// @param capacity_j the battery's usable energy when full [J] (BatteryParams::capacity_j)
Result<double> energyFromMessage(const sensor_msgs::BatteryState& msg, double capacity_j);

/// Colour of a scored frontier cluster (RGBA): the goal green, affordable blue, reachable but not
/// affordable (or too little gain) orange, unreachable grey.
std_msgs::ColorRGBA colorOf(const burrow::exploration::ScoredFrontier& frontier, bool goal);

/// The frontiers of a replan as a MarkerArray in `frame_id` (the odometry frame): id 0 ns
/// "frontier_cells" CUBE_LIST (each cluster's cells at the cell centres of `grid`, a cube of the
/// resolution, coloured by colorOf), id 1 ns "frontier_goals" SPHERE_LIST (each cluster's goal,
/// same colours), id 2 ns "mission_goal" SPHERE at `goal_odom` (DELETE when empty), id 3 ns "base"
/// CUBE at the base. Empty lists are DELETE. `grid` must be the one of the replan (the cells are
/// its linear indices): convert right after the Explorer step that replanned.
void toMarkers(const burrow::exploration::ReplanResult& replan, const burrow::VoxelGrid3& grid,
               const std::optional<burrow::Vec3>& goal_odom, const burrow::Vec3& base_odom,
               double stamp, const std::string& frame_id, visualization_msgs::MarkerArray& msg);

/// One Explorer step -> burrow_msgs/ExplorationStatus (header frame `frame_id`, the odometry
/// frame): behaviour and outcome of `out`, return reason, the last replan and transition of
/// `explorer`, the energy left [J].
void toMessage(const burrow::exploration::MissionOutput& out,
               const burrow::exploration::Explorer& explorer, double energy_left_j, double stamp,
               const std::string& frame_id, burrow_msgs::ExplorationStatus& msg);
#endif

/// Rejects a stamp older than `now - max_age_s` or newer than `now + max_age_s` [s]
/// (max_age_s <= 0 disables the check). Returns the age [s].
Result<double> checkStamp(double stamp, double now, double max_age_s);

}  // namespace burrow_ros
