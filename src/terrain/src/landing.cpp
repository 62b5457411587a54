#include "burrow/terrain/landing.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "burrow/terrain/plane_fit.hpp"

namespace burrow::terrain {
namespace {

std::string format(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), fmt, a, b);
  return buf;
}

}  // namespace

std::string_view toString(LandingRefusal refusal) {
  switch (refusal) {
    case LandingRefusal::None:
      return "none";
    case LandingRefusal::TooFewPoints:
      return "too_few_points";
    case LandingRefusal::Degenerate:
      return "degenerate";
    case LandingRefusal::TooSteep:
      return "too_steep";
    case LandingRefusal::TooRough:
      return "too_rough";
    case LandingRefusal::Obstacle:
      return "obstacle";
  }
  return "none";
}

LandingVerdict checkLandingSite(std::span<const Vec3f> cloud_body, const LandingParams& params,
                                const Mat3& R_gravity_body) {
  params.validate();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  LandingVerdict v;
  v.slope_rad = v.roughness_m = v.max_deviation_m = v.ground_distance_m = kNaN;

  std::vector<Vec3> points;
  points.reserve(cloud_body.size());
  PlaneMoments moments;
  for (const Vec3f& p : cloud_body) {
    if (!p.allFinite()) {
      continue;
    }
    const Vec3 q = R_gravity_body * p.cast<double>();
    points.push_back(q);
    moments.add(q.x(), q.y(), q.z());
  }
  v.points_used = points.size();

  auto refuse = [&](LandingRefusal why, const std::string& text) {
    if (v.refusal == LandingRefusal::None) {
      v.refusal = why;
    }
    v.reason += v.reason.empty() ? text : "; " + text;
  };
  v.refusal = LandingRefusal::None;

  if (points.size() < params.min_points) {
    refuse(LandingRefusal::TooFewPoints,
           format("too few points: %.0f finite, need %.0f", static_cast<double>(points.size()),
                  params.min_points));
    return v;
  }
  const auto fit = moments.fit();
  if (!fit || fit->minor_spread_m < params.min_spread_m) {
    refuse(LandingRefusal::Degenerate,
           format("points too collinear to define the ground plane (spread %.3f m < %.3f m)",
                  fit ? fit->minor_spread_m : 0.0, params.min_spread_m));
    return v;
  }
  v.normal_gravity = fit->normal;
  v.slope_rad = fit->slope_rad;
  v.roughness_m = std::sqrt(fit->variance_m2);
  v.ground_distance_m = std::abs(fit->normal.dot(fit->centroid));
  double max_dev = 0.0;
  for (const Vec3& q : points) {
    max_dev = std::max(max_dev, std::abs(fit->normal.dot(q - fit->centroid)));
  }
  v.max_deviation_m = max_dev;

  if (v.slope_rad > params.max_slope_rad) {
    refuse(LandingRefusal::TooSteep, format("slope %.1f deg > %.1f deg", rad2deg(v.slope_rad),
                                            rad2deg(params.max_slope_rad)));
  }
  if (v.roughness_m > params.max_roughness_m) {
    refuse(LandingRefusal::TooRough,
           format("roughness %.3f m > %.3f m", v.roughness_m, params.max_roughness_m));
  }
  if (max_dev > params.max_deviation_m) {
    refuse(LandingRefusal::Obstacle,
           format("a point %.3f m off the ground plane > %.3f m (rock or edge)", max_dev,
                  params.max_deviation_m));
  }
  v.ok = v.refusal == LandingRefusal::None;
  return v;
}

}  // namespace burrow::terrain
