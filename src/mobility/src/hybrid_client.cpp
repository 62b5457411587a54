#include "burrow/mobility/hybrid_client.hpp"

#include <cmath>
#include <string>

#include "burrow/core/error.hpp"

namespace burrow {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw ConfigError(std::string(field) + " " + rule + " (got " + std::to_string(value) + ")");
  }
}

std::string number(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') {
    s.pop_back();
  }
  return s;
}

}  // namespace

void HybridClientParams::validate() const {
  require(std::isfinite(min_takeoff_top_clearance_m) && min_takeoff_top_clearance_m > 0.0,
          "hybrid.min_takeoff_top_clearance_m", min_takeoff_top_clearance_m, "must be > 0");
  require(std::isfinite(max_ground_variance_m2) && max_ground_variance_m2 >= 0.0,
          "hybrid.max_ground_variance_m2", max_ground_variance_m2, "must be >= 0");
  require(min_ground_points >= 2, "hybrid.min_ground_points",
          static_cast<double>(min_ground_points), "must be >= 2");
  require(std::isfinite(stay_airborne_height_m) && stay_airborne_height_m > 0.0,
          "hybrid.stay_airborne_height_m", stay_airborne_height_m, "must be > 0");
  if (takeoff_height_m) {
    require(std::isfinite(*takeoff_height_m) && *takeoff_height_m > 0.0, "hybrid.takeoff_height_m",
            *takeoff_height_m, "must be > 0");
  }
}

GroundAssessment assessGround(std::span<const Vec3f> bottom_cloud,
                              const HybridClientParams& params) {
  GroundAssessment a;
  // Welford: one pass, stable for clouds far from the origin.
  double mean = 0.0;
  double m2 = 0.0;
  for (const Vec3f& p : bottom_cloud) {
    if (!p.allFinite()) {
      continue;
    }
    ++a.points;
    const double z = p.z();
    const double delta = z - mean;
    mean += delta / static_cast<double>(a.points);
    m2 += delta * (z - mean);
  }
  a.mean_z_m = mean;
  a.variance_m2 = a.points > 0 ? m2 / static_cast<double>(a.points) : 0.0;
  a.assessed = a.points >= params.min_ground_points;
  a.rough = a.assessed && a.variance_m2 > params.max_ground_variance_m2;
  return a;
}

std::string_view toString(HybridStatus status) {
  switch (status) {
    case HybridStatus::Ok:
      return "ok";
    case HybridStatus::StayAirborne:
      return "stay_airborne";
    case HybridStatus::Stuck:
      return "stuck";
  }
  return "unknown";
}

HybridClient::HybridClient(HybridClientParams params) : params_((params.validate(), params)) {}

std::optional<std::string> HybridClient::takeOffVeto(const Clearance& clearance) const {
  if (clearance.top_m && std::isfinite(*clearance.top_m) &&
      *clearance.top_m < params_.min_takeoff_top_clearance_m) {
    return "top clearance " + number(*clearance.top_m) + " m is below the " +
           number(params_.min_takeoff_top_clearance_m) + " m needed to take off";
  }
  return std::nullopt;
}

HybridPlan HybridClient::plan(const Waypoint& previous, const Waypoint& next,
                              const Clearance& clearance,
                              std::span<const Vec3f> bottom_cloud) const {
  HybridPlan out;
  const Vec3& p = next.position;
  const ServiceRequest fly_to_node = ServiceRequest::flyTo(p, ZFrame::Odometry);
  const ServiceRequest fly_over_ground =
      ServiceRequest::flyTo(Vec3(p.x(), p.y(), params_.stay_airborne_height_m), ZFrame::Ground);
  const auto ground_reason = [&](const GroundAssessment& g) {
    return g.assessed ? "bottom cloud variance " + number(g.variance_m2) + " m^2 exceeds " +
                            number(params_.max_ground_variance_m2) + " m^2 (rough or sloped ground)"
                      : "bottom cloud has " + std::to_string(g.points) + " finite points (needs " +
                            std::to_string(params_.min_ground_points) + "); ground not assessed";
  };

  if (previous.mode == MobilityMode::Aerial && next.mode == MobilityMode::Aerial) {
    out.requests = {fly_to_node};
    return out;
  }

  if (previous.mode == MobilityMode::Ground && next.mode == MobilityMode::Aerial) {
    if (auto veto = takeOffVeto(clearance)) {
      out.status = HybridStatus::Stuck;
      out.reason = std::move(*veto);
      return out;
    }
    out.requests = {ServiceRequest::takeOff(params_.takeoff_height_m), fly_to_node};
    return out;
  }

  out.ground = assessGround(bottom_cloud, params_);
  if (previous.mode == MobilityMode::Aerial) {  // aerial -> ground
    if (out.ground.rough || (!out.ground.assessed && !params_.land_on_unknown_ground)) {
      out.status = HybridStatus::StayAirborne;
      out.reason = ground_reason(out.ground) + "; staying in the air instead of landing";
      out.requests = {fly_over_ground};
      return out;
    }
    out.requests = {ServiceRequest::land(), ServiceRequest::driveTo(p.x(), p.y())};
    return out;
  }

  // ground -> ground: an unassessed cloud is no evidence against the ground already rolled on.
  if (out.ground.rough) {
    if (auto veto = takeOffVeto(clearance)) {
      out.status = HybridStatus::Stuck;
      out.reason = ground_reason(out.ground) + " and " + *veto;
      return out;
    }
    out.status = HybridStatus::StayAirborne;
    out.reason = ground_reason(out.ground) + "; flying instead of rolling";
    out.requests = {ServiceRequest::takeOff(params_.takeoff_height_m), fly_over_ground};
    return out;
  }
  out.requests = {ServiceRequest::driveTo(p.x(), p.y())};
  return out;
}

}  // namespace burrow
