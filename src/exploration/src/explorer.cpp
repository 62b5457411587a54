#include "burrow/exploration/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "burrow/core/validation.hpp"

namespace burrow::exploration {

void ExplorerParams::validate() const {
  map.validate();
  graph.validate();
  cluster.validate();
  score.validate();
  mission.validate();
  energy.validate();
  validation::requirePositive("ExplorerParams", "trail_spacing_m", trail_spacing_m);
  validation::requireNonNegative("ExplorerParams", "replan_period_s", replan_period_s);
  validation::requirePositive("ExplorerParams", "home_lookahead_m", home_lookahead_m);
  views.validate();
  validation::requirePositive("ExplorerParams", "realised_rate_min_m", realised_rate_min_m);
}

namespace {
const ExplorerParams& validated(const ExplorerParams& p) {
  p.validate();
  return p;
}
}  // namespace

Explorer::Explorer(const Vec3& base_odom, const ExplorerParams& params)
    : params_(validated(params)),
      base_(base_odom),
      map_(params_.map, params_.graph),
      planner_(params_.cluster, params_.score, params_.mission.ret, params_.energy),
      trail_(params_.trail_spacing_m),
      mission_(base_odom, params_.mission, params_.energy),
      views_(params_.views) {
  trail_.add(base_odom, MobilityMode::Ground);
  nominal_ = planner_.rates();
  effective_ = nominal_;
}

ExplorationInsertStats Explorer::insertScan(std::span<const Vec3f> points_odom,
                                            const Vec3& sensor_origin_odom) {
  Transform3 T = Transform3::Identity();
  T.translation() = sensor_origin_odom;
  return insertScan(points_odom, T);
}

ExplorationInsertStats Explorer::insertScan(std::span<const Vec3f> points_odom,
                                            const Transform3& T_odom_sensor) {
  const Vec3 origin = T_odom_sensor.translation();
  const ExplorationInsertStats stats = map_.insertScan(points_odom, origin);
  if (!stats.refused) {
    views_.observe(map_.grid(), map_.frontiers(), origin, T_odom_sensor.linear());
  }
  return stats;
}

bool Explorer::baseFree() const {
  if (!base_.allFinite()) {
    return false;
  }
  const VoxelGrid3& grid = map_.grid();
  const auto cell = grid.find(base_);
  if (!cell || grid.at(*cell) != Occupancy::Free) {
    return false;  // occupied, never seen (inside rock, out of sight) or off the map
  }
  AStarParams p = params_.graph;
  p.unknown_policy = UnknownPolicy::Free;
  return classifyNode(grid, p, *cell) != NodeClass::Blocked;
}

MissionOutput Explorer::step(const ExplorerInput& in) {
  if (!in.localisation_ok) {
    map_.markUntrusted();
  }
  // The trail is the way out; on the way back it is followed, not extended.
  const MissionState state = mission_.state();
  if (state == MissionState::Start || state == MissionState::TransitionToFrontier ||
      state == MissionState::PushFrontier) {
    trail_.add(in.position_odom, in.mode);
  }
  // Realised energy per metre, by the mode travelled in.
  const bool moving = state == MissionState::TransitionToFrontier ||
                      state == MissionState::PushFrontier || state == MissionState::ReturnToBase;
  if (moving && prev_position_ && in.position_odom.allFinite() && std::isfinite(in.energy_left_j)) {
    const int m = in.mode == MobilityMode::Aerial ? 1 : 0;
    spent_j_[m] += std::max(0.0, prev_energy_j_ - in.energy_left_j);
    travelled_m_[m] += (in.position_odom - *prev_position_).norm();
  }
  if (in.position_odom.allFinite() && std::isfinite(in.energy_left_j)) {
    prev_position_ = in.position_odom;
    prev_energy_j_ = in.energy_left_j;
  }
  effective_ = nominal_;
  home_air_share_ = 0.0;
  if (params_.realised_rates) {
    if (travelled_m_[0] >= params_.realised_rate_min_m) {
      effective_.ground_j_per_m = std::max(nominal_.ground_j_per_m, spent_j_[0] / travelled_m_[0]);
    }
    if (travelled_m_[1] >= params_.realised_rate_min_m) {
      effective_.air_j_per_m = std::max(nominal_.air_j_per_m, spent_j_[1] / travelled_m_[1]);
    }
    const double trail_m = trail_.groundLengthM() + trail_.airLengthM();
    if (trail_m > 0.0) {
      home_air_share_ = trail_.airLengthM() / trail_m;
    }
  }
  planner_.setRates(effective_, home_air_share_);
  const bool due = !last_replan_s_ || !std::isfinite(in.time_s) ||
                   in.time_s - *last_replan_s_ >= params_.replan_period_s ||
                   in.time_s < *last_replan_s_;
  // Landing or finished: nothing left to plan.
  if (due && state != MissionState::Land && state != MissionState::Finished) {
    const std::vector<std::uint8_t> excluded = views_.excludedSlots(map_.grid(), map_.frontiers());
    last_ = planner_.replan(map_.grid(), map_.frontiers(), in.position_odom, base_,
                            in.energy_left_j, excluded);
    last_replan_s_ = in.time_s;
    ++replans_;
  }
  MissionInput m;
  m.time_s = in.time_s;
  m.position_odom = in.position_odom;
  m.energy_left_j = in.energy_left_j;
  m.command = in.command;
  m.landed = in.landed;
  m.stuck = in.stuck;
  m.base_free = mission_.state() != MissionState::Start || baseFree();
  m.frontier_status = last_.status;
  if (last_.best) {
    const FrontierCluster& c = last_.frontiers[*last_.best].cluster;
    m.frontier_goal_odom = c.goal_odom;
    m.frontier_mode = c.goal_mode;
    m.frontier_centroid_odom = c.centroid_odom;
  }
  const VoxelGrid3& grid = map_.grid();
  const auto vehicle_cell = grid.find(in.position_odom);
  if (map_.trusted() && last_.home_known && vehicle_cell) {
    m.home_known = true;
    m.energy_home_j = last_.energy_home_j;
    // Walk the home field's tree from the vehicle to the lookahead.
    const auto path = planner_.homeField().pathToSource(grid.linear(*vehicle_cell));
    m.home_waypoint_odom = base_;
    m.home_mode = MobilityMode::Ground;
    double left = params_.home_lookahead_m;
    Vec3 prev = in.position_odom;
    for (std::size_t k = 1; k < path.size(); ++k) {
      const Vec3 p = grid.center(grid.unlinear(path[k]));
      m.home_mode = map_.frontiers().nodeClass(path[k]) == NodeClass::Air ? MobilityMode::Aerial
                                                                          : MobilityMode::Ground;
      left -= (p - prev).norm();
      prev = p;
      m.home_waypoint_odom = p;
      if (left <= 0.0) {
        break;
      }
    }
    if (path.size() <= 1 || left > 0.0) {
      m.home_waypoint_odom = base_;
    }
  } else if (const auto wp = trail_.homeWaypoint(in.position_odom, params_.home_lookahead_m)) {
    m.home_known = true;
    const EnergyRates& r = effective_;
    // The whole trail, plus the way to its end: an upper bound once part of it is behind.
    const double join = in.position_odom.allFinite()
                            ? (in.position_odom - trail_.points().back().position_odom).norm()
                            : 0.0;
    m.energy_home_j = r.pathJ(trail_.groundLengthM(), trail_.airLengthM()) +
                      join * (in.mode == MobilityMode::Aerial ? r.air_j_per_m : r.ground_j_per_m);
    m.home_waypoint_odom = wp->position_odom;
    m.home_mode = wp->mode;
  }
  return mission_.step(m);
}

}  // namespace burrow::exploration
