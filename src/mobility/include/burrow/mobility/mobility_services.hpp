#pragma once
/// @file
/// Mobility services (thesis §3.3.2 "Mobility Services", Table "Mobility services state machine
/// transition", appendix "Mobility Service Algorithms").
///
/// A state machine of eight modes. Each mode turns the latest state and clearances into a goal for
/// the local planner (x, y in the odometry or gravity-aligned body frame, z in its own ZFrame) and
/// the mobility mode the planner should use. Requests are checked against the thesis's transition
/// table; a refused request says why and leaves the current mode untouched. An accepted request
/// preempts the running mode (the appendix's "Preempt has not been requested" loop condition).
/// Completion events are internal transitions, not requests: take-off complete -> Hover,
/// landed -> Idle, fly-to goal reached -> Hover, drive-to goal reached -> Idle.
/// See docs/mobility.md for the table, each mode's goal and the decisions taken.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "burrow/core/goal.hpp"
#include "burrow/core/modes.hpp"
#include "burrow/core/state.hpp"
#include "burrow/mobility/vertical_state_machine.hpp"
#include "burrow/mobility/z_reference.hpp"
#include "burrow/planning/planner.hpp"

namespace burrow {

/// The eight mobility services of §3.3.2, in the table's row / column order.
enum class MobilityServiceMode : std::uint8_t {
  Idle,
  Hover,
  TakeOff,
  Land,
  FlyTo,
  FlyForward,
  DriveTo,
  DriveForward,
};

inline constexpr std::size_t kMobilityServiceModeCount = 8;

/// Every mode in table order.
inline constexpr std::array<MobilityServiceMode, kMobilityServiceModeCount> kMobilityServiceModes{
    MobilityServiceMode::Idle,    MobilityServiceMode::Hover,       MobilityServiceMode::TakeOff,
    MobilityServiceMode::Land,    MobilityServiceMode::FlyTo,       MobilityServiceMode::FlyForward,
    MobilityServiceMode::DriveTo, MobilityServiceMode::DriveForward};

/// snake_case name: idle, hover, take_off, land, fly_to, fly_forward, drive_to, drive_forward.
std::string_view toString(MobilityServiceMode mode);
/// Inverse of toString; also accepts the thesis spelling with spaces ("take off", "fly to").
std::optional<MobilityServiceMode> parseMobilityServiceMode(std::string_view text);

/// One cell of the transition table.
enum class TransitionCell : std::uint8_t {
  Refused = 0,  ///< '0'
  Allowed = 1,  ///< '1'
  Same = 2,     ///< '-': the diagonal cells of Idle, Hover, Take off and Land
};

// clang-format off
namespace detail {
using C = TransitionCell;
// Row = from, column = to, copied from the thesis table (§3.3.2). Do not "fix" it here.
inline constexpr std::array<std::array<TransitionCell, kMobilityServiceModeCount>,
                            kMobilityServiceModeCount>
    kTransitionTable{{
        //   Idle        Hover       TakeOff     Land        FlyTo       FlyFwd      DriveTo     DriveFwd
        {{C::Same,    C::Refused, C::Allowed, C::Refused, C::Refused, C::Refused, C::Allowed, C::Allowed}},  // Idle
        {{C::Refused, C::Same,    C::Refused, C::Allowed, C::Allowed, C::Allowed, C::Refused, C::Refused}},  // Hover
        {{C::Refused, C::Allowed, C::Same,    C::Allowed, C::Allowed, C::Allowed, C::Refused, C::Refused}},  // TakeOff
        {{C::Refused, C::Allowed, C::Allowed, C::Same,    C::Allowed, C::Allowed, C::Refused, C::Refused}},  // Land
        {{C::Refused, C::Allowed, C::Refused, C::Allowed, C::Allowed, C::Allowed, C::Refused, C::Refused}},  // FlyTo
        {{C::Refused, C::Allowed, C::Refused, C::Allowed, C::Allowed, C::Allowed, C::Refused, C::Refused}},  // FlyForward
        {{C::Allowed, C::Allowed, C::Allowed, C::Refused, C::Refused, C::Refused, C::Allowed, C::Allowed}},  // DriveTo
        {{C::Allowed, C::Refused, C::Allowed, C::Refused, C::Refused, C::Refused, C::Allowed, C::Allowed}},  // DriveForward
    }};
}  // namespace detail
// clang-format on

/// The table cell for a request of `to` while in `from` (row `from`, column `to`).
[[nodiscard]] constexpr TransitionCell transitionCell(MobilityServiceMode from,
                                                      MobilityServiceMode to) {
  return detail::kTransitionTable[static_cast<std::size_t>(from)][static_cast<std::size_t>(to)];
}

/// True when the table holds 1 for row `from`, column `to`. The '-' cells are not transitions and
/// return false; MobilityServices::request treats them as an accepted no-op.
[[nodiscard]] constexpr bool transitionAllowed(MobilityServiceMode from, MobilityServiceMode to) {
  return transitionCell(from, to) == TransitionCell::Allowed;
}

/// Ground for Idle, Drive to and Drive forward; Aerial for the other five.
[[nodiscard]] MobilityMode mobilityModeOf(MobilityServiceMode mode);

/// A request for a service. Build it with the named constructors.
struct ServiceRequest {
  MobilityServiceMode mode{MobilityServiceMode::Idle};
  /// Fly to: x, y in the odometry frame [m], z in `target_z_frame` [m].
  /// Drive to: x, y in the odometry frame [m]; z is ignored (on the ground).
  Vec3 target{Vec3::Zero()};
  /// Fly to only. Ground (the appendix: "z in the ground frame") or Odometry.
  ZFrame target_z_frame{ZFrame::Ground};
  /// Take off only: desired height above the ground [m]; default the parameter.
  std::optional<double> takeoff_height_m;

  static ServiceRequest idle() {
    return {MobilityServiceMode::Idle, Vec3::Zero(), ZFrame::Ground, std::nullopt};
  }
  static ServiceRequest hover() {
    return {MobilityServiceMode::Hover, Vec3::Zero(), ZFrame::Ground, std::nullopt};
  }
  static ServiceRequest takeOff(std::optional<double> height_m = std::nullopt) {
    return {MobilityServiceMode::TakeOff, Vec3::Zero(), ZFrame::Ground, height_m};
  }
  static ServiceRequest land() {
    return {MobilityServiceMode::Land, Vec3::Zero(), ZFrame::Ground, std::nullopt};
  }
  /// @param target x, y in the odometry frame, z in `z_frame` [m]
  static ServiceRequest flyTo(const Vec3& target, ZFrame z_frame = ZFrame::Ground) {
    return {MobilityServiceMode::FlyTo, target, z_frame, std::nullopt};
  }
  static ServiceRequest flyForward() {
    return {MobilityServiceMode::FlyForward, Vec3::Zero(), ZFrame::Ground, std::nullopt};
  }
  /// @param x_odom, y_odom goal in the odometry frame [m]
  static ServiceRequest driveTo(double x_odom, double y_odom) {
    return {MobilityServiceMode::DriveTo, Vec3(x_odom, y_odom, 0.0), ZFrame::Ground, std::nullopt};
  }
  static ServiceRequest driveForward() {
    return {MobilityServiceMode::DriveForward, Vec3::Zero(), ZFrame::Ground, std::nullopt};
  }
};

/// What a request did.
enum class TransitionStatus : std::uint8_t {
  Started,    ///< table 1: the new mode preempted the previous one
  Restarted,  ///< table 1 on the diagonal (fly to / fly forward / drive to / drive forward): the
              ///< same mode restarted with the new request (e.g. a new fly-to goal)
  Unchanged,  ///< table '-': already in this mode; nothing reset (accepted, no-op)
  Refused,    ///< table 0: the current mode is untouched
  Invalid,    ///< the request itself is malformed (non-finite goal, bad height); mode untouched
};
std::string_view toString(TransitionStatus status);

/// Result of MobilityServices::request.
struct TransitionResult {
  bool accepted{false};  ///< Started, Restarted or Unchanged
  TransitionStatus status{TransitionStatus::Refused};
  MobilityServiceMode from{MobilityServiceMode::Idle};  ///< mode before the request
  MobilityServiceMode to{MobilityServiceMode::Idle};    ///< requested mode
  std::string reason;  ///< why refused / invalid / unchanged; empty when Started or Restarted
};

/// Completion events reported by MobilityServices::update.
enum class ServiceEvent : std::uint8_t {
  None,
  TakeOffComplete,  ///< |desired height - bottom clearance| < tolerance; now Hover
  Landed,           ///< filtered bottom clearance below landed_clearance_m; now Idle
  FlyToReached,     ///< fly-to goal within tolerance; now Hover
  DriveToReached,   ///< drive-to goal within tolerance; now Idle
};
std::string_view toString(ServiceEvent event);

/// The event that ends `mode` on its own (None for modes that run until preempted).
[[nodiscard]] ServiceEvent completionEvent(MobilityServiceMode mode);

/// Parameters of MobilityServices (defaults are plausible for a 1 kg rollocopter).
struct MobilityServicesParams {
  double takeoff_height_m{1.0};          ///< default desired height above the ground [m]
  double takeoff_tolerance_m{0.1};       ///< take-off completes within this of the height [m]
  double land_speed_mps{0.3};            ///< descent speed while landing, z-dot_land = -this [m/s]
  double landing_filter_alpha{0.3};      ///< low-pass weight of a new height reading, (0, 1]
  double landed_clearance_m{0.15};       ///< filtered bottom clearance below this is landed [m]
  double fly_forward_distance_m{1.0};    ///< body-frame goal x of Fly forward [m]
  double drive_forward_distance_m{1.0};  ///< body-frame goal x of Drive forward [m]
  double fly_to_tolerance_m{0.3};        ///< fly-to goal reached within this (x-y and z) [m]
  double drive_to_tolerance_m{0.3};      ///< drive-to goal reached within this (x-y) [m]
  bool complete_on_arrival{true};        ///< report FlyToReached / DriveToReached and hover / idle
  double publish_rate_hz{30.0};          ///< goal publication rate of the appendix [Hz]
  VerticalParams vertical{};             ///< height planning of Fly forward (§7.3)

  /// @throws ConfigError naming the field and its value.
  void validate() const;
};

/// Output of one MobilityServices::update: the goal for the local planner and the controller.
struct ServiceOutput {
  MobilityServiceMode mode{MobilityServiceMode::Idle};  ///< mode after this update
  ServiceEvent event{ServiceEvent::None};               ///< completion that happened in this update
  /// x, y of the goal (Odometry or GravityAlignedBody frame). position.z is `z` converted to the
  /// goal's frame with the latest clearance (absolute in Odometry, a displacement in the body
  /// frame).
  Goal goal{};
  ZReference z{};                                    ///< the goal's z with its own frame
  MobilityMode mobility_mode{MobilityMode::Ground};  ///< for the local planner
  std::optional<double> yaw_rad;  ///< desired heading in the odometry frame [rad]; empty: planner's
  std::optional<VerticalState> vertical_state;  ///< Fly forward only
  std::optional<double> filtered_bottom_m;      ///< Land only: the low-pass filtered height [m]
  bool publish{false};      ///< true when the goal is due at publish_rate_hz (or the mode changed)
  bool state_valid{false};  ///< a finite state has been received; otherwise the goal is a default
};

/// The mobility services state machine. Deterministic and middleware free: the caller feeds the
/// latest state, clearance and planner status at its own rate. Not thread safe.
class MobilityServices {
 public:
  /// Starts in `initial` (Idle: on the ground) without a request.
  /// @throws ConfigError on invalid parameters.
  explicit MobilityServices(MobilityServicesParams params = {},
                            MobilityServiceMode initial = MobilityServiceMode::Idle);

  /// Requests a service. Checked against the transition table from the current mode:
  /// 1 -> Started / Restarted (preempts), '-' -> Unchanged (accepted no-op), 0 -> Refused.
  /// A refused or invalid request leaves the mode and its goal untouched.
  TransitionResult request(const ServiceRequest& request);

  /// One cycle of the current mode's algorithm (appendix "Mobility Service Algorithms").
  /// The first update after a transition latches the mode's hold point from `latest`.
  /// @param latest latest state in the odometry frame; non-finite states are ignored
  /// @param clearance latest bottom / top clearance [m] (the height sensors)
  /// @param planner_status status of the local planner's latest cycle (Fly forward's vertical
  ///        state machine)
  /// @param t time [s], only used to pace `publish`
  ServiceOutput update(const State& latest, const Clearance& clearance,
                       PlannerStatus planner_status, double t);

  [[nodiscard]] MobilityServiceMode mode() const { return mode_; }
  [[nodiscard]] const ServiceRequest& activeRequest() const { return request_; }
  [[nodiscard]] const MobilityServicesParams& params() const { return params_; }

 private:
  void enter(const ServiceRequest& request);
  void complete(MobilityServiceMode next, const State& latest);
  ServiceOutput goalFor(const State& latest, const Clearance& clearance,
                        PlannerStatus planner_status);

  MobilityServicesParams params_;
  MobilityServiceMode mode_;
  ServiceRequest request_{};
  bool latched_{false};
  State hold_{};  ///< state latched at mode entry
  std::optional<State> last_state_;
  std::optional<double> filtered_bottom_m_;
  VerticalStateMachine vertical_;
  std::optional<double> next_publish_t_;
  std::optional<double> last_t_;
  bool force_publish_{true};
};

}  // namespace burrow
