#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"
#include "require.hpp"
#include "burrow/planning/baselines.hpp"

namespace burrow {
namespace {

using detail::positive;
using detail::require;

// Points of the obstacle tree expressed in the gravity-aligned body frame.
template <typename F>
void forEachBodyPoint(const PlanningInput& input, F&& f) {
  if (input.obstacles == nullptr) {
    return;
  }
  const bool odom = input.frame == Frame::Odometry;
  const Transform3 T_body_odom = input.state.odomFromGravityAlignedBody().inverse();
  for (const Vec3f& p : input.obstacles->points()) {
    const Vec3 q = p.cast<double>();
    f(odom ? Vec3(T_body_odom * q) : q);
  }
}

PositionTarget bodyVelocityTarget(const PlanningInput& input, const Vec3& v_body, double yaw_rate) {
  PositionTarget t;
  t.stamp = input.stamp;
  t.mobility_mode = input.mode;
  t.xy_control = ControlMode::Velocity;
  t.z_control = ControlMode::Velocity;
  t.xy_frame = Frame::GravityAlignedBody;
  t.z_frame = ZFrame::Odometry;
  t.velocity = v_body;
  if (input.mode == MobilityMode::Ground) {
    t.velocity.z() = 0.0;
  }
  t.yaw_rate = yaw_rate;
  t.yaw = 0.0;
  return t;
}

void clearPrimitives(PlanResult& out) {
  out.primitives.primitives.clear();
  out.primitives.samples.clear();
  out.primitives.samples_per_primitive = 0;
  out.evaluations.clear();
  out.selected.reset();
}

}  // namespace

void WallFollowerParams::validate() const {
  require(positive(desired_distance_m), "wall_follower.desired_distance_m", desired_distance_m, "must be > 0");
  require(positive(forward_speed_mps), "wall_follower.forward_speed_mps", forward_speed_mps, "must be > 0");
  require(std::isfinite(gain_distance) && gain_distance >= 0.0, "wall_follower.gain_distance", gain_distance, "must be >= 0");
  require(std::isfinite(gain_angle) && gain_angle >= 0.0, "wall_follower.gain_angle", gain_angle, "must be >= 0");
  require(positive(max_yaw_rate_rad_s), "wall_follower.max_yaw_rate_rad_s", max_yaw_rate_rad_s, "must be > 0");
  require(std::isfinite(pass_z_min_m) && std::isfinite(pass_z_max_m) && pass_z_max_m > pass_z_min_m,
          "wall_follower.pass_z_max_m", pass_z_max_m, "must be greater than pass_z_min_m");
  require(std::isfinite(pass_x_min_m) && std::isfinite(pass_x_max_m) && pass_x_max_m > pass_x_min_m,
          "wall_follower.pass_x_max_m", pass_x_max_m, "must be greater than pass_x_min_m");
  require(positive(max_lateral_m), "wall_follower.max_lateral_m", max_lateral_m, "must be > 0");
  require(ransac_iterations > 0, "wall_follower.ransac_iterations", ransac_iterations, "must be > 0");
  require(positive(ransac_threshold_m), "wall_follower.ransac_threshold_m", ransac_threshold_m, "must be > 0");
  require(min_inliers >= 3, "wall_follower.min_inliers", min_inliers, "must be >= 3");
}

WallFollowerPlanner::WallFollowerPlanner(WallFollowerParams params)
    : params_((params.validate(), params)), rng_(params_.seed) {}

void WallFollowerPlanner::plan(const PlanningInput& input, PlanResult& out) {
  clearPrimitives(out);
  rng_.seed(params_.seed);
  left_.clear();
  right_.clear();
  double nearest_left = std::numeric_limits<double>::infinity();
  double nearest_right = std::numeric_limits<double>::infinity();
  forEachBodyPoint(input, [&](const Vec3& p) {
    if (p.x() < params_.pass_x_min_m || p.x() > params_.pass_x_max_m || p.z() < params_.pass_z_min_m ||
        p.z() > params_.pass_z_max_m || std::abs(p.y()) > params_.max_lateral_m) {
      return;
    }
    if (p.y() >= 0.0) {
      left_.push_back(p);
      nearest_left = std::min(nearest_left, p.y());
    } else {
      right_.push_back(p);
      nearest_right = std::min(nearest_right, -p.y());
    }
  });
  bool use_left = params_.side == WallFollowerParams::Side::Left;
  if (params_.side == WallFollowerParams::Side::Nearest) {
    use_left = nearest_left <= nearest_right;
  }
  const std::vector<Vec3>& pts = use_left ? left_ : right_;

  // RANSAC for a near-vertical plane; the pass-through already removed floor and ceiling.
  Vec3 best_n = Vec3::Zero();
  double best_d = 0.0;
  std::uint32_t best_inliers = 0;
  if (pts.size() >= 3) {
    std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
    const double thr = params_.ransac_threshold_m;
    for (std::uint32_t it = 0; it < params_.ransac_iterations; ++it) {
      const Vec3& a = pts[pick(rng_)];
      const Vec3& b = pts[pick(rng_)];
      const Vec3& c = pts[pick(rng_)];
      Vec3 n = (b - a).cross(c - a);
      const double norm = n.norm();
      if (norm < 1e-9) {
        continue;
      }
      n /= norm;
      if (std::abs(n.z()) > 0.3) {
        continue;
      }
      const double d = -n.dot(a);
      std::uint32_t inliers = 0;
      for (const Vec3& p : pts) {
        inliers += std::abs(n.dot(p) + d) < thr ? 1U : 0U;
      }
      if (inliers > best_inliers) {
        best_inliers = inliers;
        best_n = n;
        best_d = d;
      }
    }
  }

  double yaw_rate = 0.0;
  if (best_inliers >= params_.min_inliers) {
    const double distance = std::abs(best_d);  // body origin to the wall plane
    Vec2 tangent(-best_n.y(), best_n.x());
    if (tangent.x() < 0.0) {
      tangent = -tangent;
    }
    const double wall_angle = std::atan2(tangent.y(), tangent.x());
    const double side = use_left ? 1.0 : -1.0;
    const double error = distance - params_.desired_distance_m;  // > 0: too far from the wall
    yaw_rate = side * params_.gain_distance * error + params_.gain_angle * wall_angle;
    out.reason.clear();
  } else {
    out.reason = "no wall found; driving straight";
  }
  yaw_rate = std::clamp(yaw_rate, -params_.max_yaw_rate_rad_s, params_.max_yaw_rate_rad_s);
  out.status = PlannerStatus::Running;
  out.target = bodyVelocityTarget(input, Vec3(params_.forward_speed_mps, 0.0, 0.0), yaw_rate);
}

void PotentialFieldParams::validate() const {
  require(positive(attraction_gain), "potential_field.attraction_gain", attraction_gain, "must be > 0");
  require(std::isfinite(repulsion_gain) && repulsion_gain >= 0.0, "potential_field.repulsion_gain", repulsion_gain, "must be >= 0");
  require(positive(influence_distance_m), "potential_field.influence_distance_m", influence_distance_m, "must be > 0");
  require(positive(max_speed_mps), "potential_field.max_speed_mps", max_speed_mps, "must be > 0");
  require(positive(speed_gain), "potential_field.speed_gain", speed_gain, "must be > 0");
  require(positive(max_yaw_rate_rad_s), "potential_field.max_yaw_rate_rad_s", max_yaw_rate_rad_s, "must be > 0");
  require(std::isfinite(yaw_gain) && yaw_gain >= 0.0, "potential_field.yaw_gain", yaw_gain, "must be >= 0");
  require(std::isfinite(stuck_force) && stuck_force >= 0.0, "potential_field.stuck_force", stuck_force, "must be >= 0");
  require(max_points > 0, "potential_field.max_points", max_points, "must be > 0");
}

PotentialFieldPlanner::PotentialFieldPlanner(PotentialFieldParams params)
    : params_((params.validate(), params)) {}

void PotentialFieldPlanner::plan(const PlanningInput& input, PlanResult& out) {
  clearPrimitives(out);
  const PrimitiveStart start = startInPlanningFrame(input.state, input.frame);
  const Vec3 goal = goalInPlanningFrame(input.goal, input.state, input.frame);
  Vec3 to_goal = goal - start.position;
  if (input.mode == MobilityMode::Ground) {
    to_goal.z() = 0.0;
  }
  Vec3 force = Vec3::Zero();
  if (to_goal.norm() > 1e-6) {
    force = params_.attraction_gain * to_goal.normalized();
  }
  const double d0 = params_.influence_distance_m;
  if (input.obstacles != nullptr && !input.obstacles->empty()) {
    input.obstacles->radiusSearch(start.position.cast<float>(), static_cast<float>(d0), neighbours_);
    std::sort(neighbours_.begin(), neighbours_.end());
    const std::size_t n = std::min<std::size_t>(neighbours_.size(), params_.max_points);
    const auto& pts = input.obstacles->points();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 away = start.position - pts[neighbours_[i]].cast<double>();
      const double d = away.norm();
      if (d < 1e-3 || d >= d0) {
        continue;
      }
      force += params_.repulsion_gain * (1.0 / d - 1.0 / d0) / (d * d) * (away / d);
    }
  }
  if (input.mode == MobilityMode::Ground) {
    force.z() = 0.0;
  }
  const double magnitude = force.norm();
  if (!(magnitude > params_.stuck_force)) {
    out.status = PlannerStatus::Stuck;
    out.reason = "potential field local minimum";
    out.target = bodyVelocityTarget(input, Vec3::Zero(), params_.max_yaw_rate_rad_s);
    return;
  }
  const double speed = std::min(params_.max_speed_mps, params_.speed_gain * magnitude);
  const Vec3 dir_plan = force / magnitude;
  const Vec3 dir_body = Eigen::AngleAxisd(-start.heading_rad, Vec3::UnitZ()) * dir_plan;
  const double heading_error = std::atan2(dir_body.y(), dir_body.x());
  const double yaw_rate =
      std::clamp(params_.yaw_gain * heading_error, -params_.max_yaw_rate_rad_s, params_.max_yaw_rate_rad_s);
  Vec3 v_body = speed * dir_body;
  if (input.mode == MobilityMode::Ground) {
    v_body = Vec3(speed * std::max(0.0, std::cos(heading_error)), 0.0, 0.0);
  }
  out.status = PlannerStatus::Running;
  out.reason.clear();
  out.target = bodyVelocityTarget(input, v_body, yaw_rate);
}

}  // namespace burrow
