#include "burrow/scenario/trace.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace burrow::scenario {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string optionalValue(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? fmt::format("{:.3f}", *v) : std::string();
}

/// CSV field: quoted when it holds a separator, a quote or a line break.
std::string csvField(std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) {
    return std::string(s);
  }
  std::string q = "\"";
  for (char c : s) {
    q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' || c == '\r' ? ' ' : c);
  }
  return q + "\"";
}

}  // namespace

CycleTraceWriter::CycleTraceWriter(const std::filesystem::path& path)
    : path_(path), out_(path, std::ios::trunc) {
  if (!out_) {
    throw std::runtime_error("cannot write the trace " + path.string());
  }
  out_ << header() << '\n';
}

std::string CycleTraceWriter::header() {
  return "t_s,x_m,y_m,z_m,yaw_deg,mode,localisation_lost,status,reason,cloud_points,"
         "bottom_clearance_m,top_clearance_m,selected,selected_azimuth_deg,"
         "selected_elevation_deg,selected_min_distance_m,selected_goal_angle_deg,free,"
         "near_collision,collision,infeasible,target_x_m,target_y_m,target_z_m,target_vx_mps,"
         "target_vy_mps,service_mode,mission_stuck_reason,revisit";
}

void CycleTraceWriter::onCycle(const CycleView& v) {
  const PlanResult& plan = v.plan;
  std::array<std::size_t, 4> counts{};
  std::size_t revisit = 0;
  for (const PrimitiveEvaluation& e : plan.evaluations) {
    ++counts[static_cast<std::size_t>(e.classification)];
    revisit += e.revisit ? 1U : 0U;
  }
  std::string selected;
  std::string azimuth;
  std::string elevation;
  std::string distance;
  std::string goal_angle;
  if (plan.selected && *plan.selected < plan.primitives.primitives.size()) {
    const Primitive& p = plan.primitives.primitives[*plan.selected];
    selected = std::to_string(*plan.selected);
    azimuth = fmt::format("{:.1f}", p.azimuth_rad * kDeg);
    elevation = fmt::format("{:.1f}", p.elevation_rad * kDeg);
    if (*plan.selected < plan.evaluations.size()) {
      const PrimitiveEvaluation& e = plan.evaluations[*plan.selected];
      distance = fmt::format("{:.3f}", e.min_distance_m);
      goal_angle = fmt::format("{:.1f}", e.goal_angle_rad * kDeg);
    }
  }
  const PositionTarget& tw = v.target_world;
  out_ << fmt::format(
      "{:.2f},{:.3f},{:.3f},{:.3f},{:.1f},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.3f},"
      "{:.3f},{:.3f},{:.3f},{:.3f},{},{},{}\n",
      v.t, v.truth.position.x(), v.truth.position.y(), v.truth.position.z(), v.truth.yaw * kDeg,
      toString(v.mode), v.localisation_lost ? 1 : 0, toString(plan.status), csvField(plan.reason),
      v.cloud.points.size(), optionalValue(v.clearance.bottom_m), optionalValue(v.clearance.top_m),
      selected, azimuth, elevation, distance, goal_angle, counts[0], counts[1], counts[2],
      counts[3], tw.position.x(), tw.position.y(), tw.position.z(), tw.velocity.x(),
      tw.velocity.y(), v.service_mode ? toString(*v.service_mode) : std::string_view(),
      csvField(v.mission_stuck_reason), revisit);
}

void CycleTraceWriter::onFinished(const RunResult& /*result*/) {
  out_.flush();
  if (!out_) {
    throw std::runtime_error("writing the trace " + path_.string() + " failed");
  }
}

}  // namespace burrow::scenario
