#pragma once
/// @file
/// The hybrid client of the mobility services (thesis §7.4.2 "Executing Hybrid Functionality").
///
/// Converts the step from one hybrid-planner node to the next into a sequence of service requests:
/// - same mode on both sides: Fly to / Drive to the next node;
/// - ground -> aerial: Take off, then Fly to;
/// - aerial -> ground: Land, then Drive to.
/// The height sensors veto transitions: a top clearance too low for take-off gives no take-off
/// and the status Stuck; a bottom height-sensor cloud with a high variance of z (rough or sloped
/// ground) keeps the vehicle in the air (a flying command) instead of landing or rolling.
///
/// Each request but the last ends with its completion event (completionEvent(): Take off ->
/// TakeOffComplete, Land -> Landed); send the next request when that event is reported. Sending it
/// earlier preempts the previous one.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "burrow/core/modes.hpp"
#include "burrow/core/types.hpp"
#include "burrow/mobility/mobility_services.hpp"
#include "burrow/planning/planner.hpp"

namespace burrow {

/// A node of the hybrid planner's path.
struct Waypoint {
  Vec3 position{Vec3::Zero()};  ///< odometry frame [m]
  MobilityMode mode{MobilityMode::Ground};
};

/// Parameters of HybridClient.
struct HybridClientParams {
  /// Take-off needs at least this much top clearance [m]; an unknown top clearance (no return in
  /// range) counts as enough.
  double min_takeoff_top_clearance_m{1.0};
  /// Variance of z of the bottom cloud above which the ground is too rough or sloped [m^2].
  double max_ground_variance_m2{0.01};
  /// The bottom cloud needs this many finite points to be assessed.
  std::size_t min_ground_points{5};
  /// Land on ground that could not be assessed (too few points). Default: keep flying.
  bool land_on_unknown_ground{false};
  /// Height above the ground of the flying command that replaces a landing or a drive [m].
  double stay_airborne_height_m{1.0};
  /// Desired take-off height [m]; empty: the mobility services' default.
  std::optional<double> takeoff_height_m;

  /// @throws ConfigError naming the field and its value.
  void validate() const;
};

/// Roughness of the ground under the vehicle from the downward height-sensor cloud.
struct GroundAssessment {
  std::size_t points{0};    ///< finite points used
  double mean_z_m{0.0};     ///< mean z [m]
  double variance_m2{0.0};  ///< population variance of z [m^2]
  bool assessed{false};     ///< at least min_ground_points finite points
  bool rough{false};        ///< assessed and variance_m2 > max_ground_variance_m2
};

/// Variance of z of `bottom_cloud` (a gravity-aligned frame: z along -gravity; any origin).
/// Non-finite points are skipped. Slope shows up as variance too, as the thesis intends.
[[nodiscard]] GroundAssessment assessGround(std::span<const Vec3f> bottom_cloud,
                                            const HybridClientParams& params);

/// Outcome of HybridClient::plan.
enum class HybridStatus : std::uint8_t {
  Ok,            ///< the requests carry out the planned transition
  StayAirborne,  ///< rough / unknown ground: a flying command replaces the landing or the drive
  Stuck,         ///< the top clearance is too low to take off: no requests
};
std::string_view toString(HybridStatus status);

/// Requests for one step of the hybrid path.
struct HybridPlan {
  HybridStatus status{HybridStatus::Ok};
  std::vector<ServiceRequest> requests;  ///< in order; empty when Stuck
  std::string reason;                    ///< why StayAirborne / Stuck; empty when Ok
  GroundAssessment ground{};             ///< the bottom cloud's assessment, when one was needed
};

/// The hybrid client. Stateless apart from its parameters; safe to call from several threads.
class HybridClient {
 public:
  /// @throws ConfigError on invalid parameters.
  explicit HybridClient(HybridClientParams params = {});

  /// Requests taking the vehicle from `previous` to `next`.
  /// @param clearance current top / bottom clearance [m] (top: take-off check)
  /// @param bottom_cloud downward height-sensor cloud in a gravity-aligned frame [m] (roughness
  ///        check before landing or rolling); may be empty
  /// Ground -> ground on rough ground becomes Take off + Fly to (Stuck if the top is too low);
  /// aerial -> ground on rough or unassessed ground becomes a Fly to the next node's x, y at
  /// stay_airborne_height_m above the ground. Fly to the next node otherwise uses its odometry z.
  [[nodiscard]] HybridPlan plan(const Waypoint& previous, const Waypoint& next,
                                const Clearance& clearance,
                                std::span<const Vec3f> bottom_cloud = {}) const;

  [[nodiscard]] const HybridClientParams& params() const { return params_; }

 private:
  [[nodiscard]] std::optional<std::string> takeOffVeto(const Clearance& clearance) const;

  HybridClientParams params_;
};

}  // namespace burrow
