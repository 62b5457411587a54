#include "explore_run.hpp"

#include <algorithm>
#include <cmath>

#include "burrow/sim/tunnel_network.hpp"

namespace burrow::scenario::detail {
namespace {

using exploration::MissionOutcome;
using exploration::MissionState;

exploration::ExplorerParams explorerParams(const ExploreSetup& setup, RunMode mode,
                                           const sim::EnergyParams& energy) {
  exploration::ExplorerParams p;
  p.energy = energy;
  if (mode == RunMode::Ground) {
    // Rolling only: paths avoid air nodes where a rolling one exists, and a frontier only
    // reached flying (more than two voxels of it) is no goal.
    p.graph.air_cost_factor = 20.0;
    p.score.max_air_m = 0.8;
  }
  p.home_lookahead_m = setup.waypoint_lookahead_m;
  if (setup.strategy == ExploreStrategy::NearestFrontier) {
    // Yamauchi: the closest frontier by path cost; no gain, no energy in the choice. The return
    // decision (battery) is the same as ours.
    p.score.gain_weight_per_m3 = 0.0;
    p.score.energy_weight_per_kj = 0.0;
    p.score.cost_weight = 1.0;
  }
  return p;
}

std::string outcomeName(MissionOutcome o) {
  switch (o) {
    case MissionOutcome::Returned:
      return "returned";
    case MissionOutcome::BatteryEmpty:
      return "battery empty";
    default: {
      std::string s(exploration::toString(o));
      std::replace(s.begin(), s.end(), '_', ' ');
      return s;
    }
  }
}

}  // namespace

ExploreRun::ExploreRun(const ExploreSetup& setup, RunMode mode, const Vec3& base_odom,
                       const sim::EnergyParams& energy,
                       const std::optional<sim::TunnelNetworkParams>& network,
                       const Transform3& T_odom_world)
    : setup_(setup),
      mode_(mode),
      base_(base_odom),
      explorer_(base_odom, explorerParams(setup, mode, energy)),
      watchdog_(exploration::GoalWatchdogParams{.near_timeout_s = setup.goal_timeout_s}),
      sample_m_(setup.centreline_sample_m) {
  setup_.validate();
  if (network) {
    const sim::TunnelNetwork net = sim::tunnelNetwork(*network);
    centreline_m_ = net.centreline_length_m;
    // Rolling reaches the first level only: its floors lie within max_ramp_steps ramps of z = 0.
    const double ground_top =
        network->ramp_rise_m * network->max_ramp_steps + network->centreline_height_m + 0.5;
    for (const auto& seg : net.centreline) {
      const double len = (seg.b - seg.a).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / sample_m_)));
      for (int i = 0; i < n; ++i) {
        const Vec3 p = seg.a + (seg.b - seg.a) * ((i + 0.5) / n);
        if (mode_ == RunMode::Ground && p.z() > ground_top) {
          continue;
        }
        centreline_odom_.push_back(T_odom_world * p);
        centreline_w_.push_back(len / n);  // the metres this sample stands for
      }
    }
  }
}

Vec3 ExploreRun::carrot(const std::vector<Vec3>& path, const Vec3& position, double lookahead_m,
                        const Vec3& fallback) {
  if (path.empty()) {
    return fallback;
  }
  std::size_t nearest = 0;
  double best = (path[0] - position).squaredNorm();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double d = (path[i] - position).squaredNorm();
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  double left = lookahead_m;
  for (std::size_t i = nearest + 1; i < path.size(); ++i) {
    left -= (path[i] - path[i - 1]).norm();
    if (left <= 0.0) {
      return path[i];
    }
  }
  return path.back();
}

Vec3 ExploreRun::missionCarrot(const std::vector<Vec3>& path, const std::vector<char>& air,
                               const Vec3& position, double lookahead_m, const Vec3& fallback) {
  if (path.empty() || air.size() != path.size()) {
    return fallback;
  }
  std::size_t k = 0;
  double best = (path[0] - position).squaredNorm();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double d = (path[i] - position).squaredNorm();
    if (d < best) {
      best = d;
      k = i;
    }
  }
  double left = lookahead_m;
  while (k + 1 < path.size() && left > 0.0) {
    left -= (path[k + 1] - path[k]).norm();
    ++k;
  }
  constexpr double kWindowM = 7.0;
  while (k + 1 < path.size() && air[k] != 0 &&
         (path[k + 1] - position).head<2>().norm() <= kWindowM) {
    ++k;
  }
  return path[k];
}

std::vector<Vec3> ExploreRun::fieldPath(const exploration::CostField& field, const Vec3& from,
                                        std::vector<char>& air) const {
  std::vector<Vec3> out;
  air.clear();
  const VoxelGrid3& grid = explorer_.map().grid();
  const auto cell = grid.find(from);
  if (!cell) {
    return out;
  }
  for (const auto c : field.pathToSource(grid.linear(*cell))) {
    Vec3 p = grid.center(grid.unlinear(c));
    const bool rolling_layer = explorer_.map().frontiers().nodeClass(c) != NodeClass::Air;
    if (mode_ == RunMode::Aerial && rolling_layer) {
      p.z() += 0.8;  // fly above the rolling layer
    } else if (mode_ == RunMode::Hybrid && rolling_layer) {
      // The centre of a 0.4 m rolling-layer cell lies up to 0.6 m above the floor: an air node
      // on the mission's finer grid (a take-off for every goal). Below the cell's bottom, the
      // mission moves it up its column to the first traversable node: the rolling one.
      p.z() -= 0.75 * grid.resolution();
    }
    out.push_back(p);
    air.push_back(rolling_layer ? 0 : 1);
  }
  return out;
}

ExploreCommand ExploreRun::cycle(const ExploreCycleInput& in) {
  ExploreCommand cmd;
  if (!in.odom || finished()) {
    return cmd;
  }
  const State& s = *in.odom;
  const Transform3 T_odom_sensor = s.odomFromBody() * in.T_body_sensor;
  if (!last_insert_ || in.t - *last_insert_ >= setup_.insert_period_s - 1e-9) {
    points_.clear();
    points_.reserve(in.cloud.points.size());
    const Eigen::Matrix3f R = T_odom_sensor.linear().cast<float>();
    const Eigen::Vector3f o = T_odom_sensor.translation().cast<float>();
    for (const auto& p : in.cloud.points) {
      points_.push_back(R * p.xyz() + o);
    }
    explorer_.insertScan(points_, T_odom_sensor);
    last_insert_ = in.t;
  }
  exploration::ExplorerInput e;
  e.time_s = in.t;
  e.position_odom = s.position;
  e.mode = in.vehicle_mode;
  e.energy_left_j =
      std::max(0.0, setup_.battery.capacity_j * setup_.battery.initial_fraction - in.energy_used_j);
  e.localisation_ok = !in.localisation_lost;
  e.stuck = in.stuck;
  e.landed = last_out_.state == MissionState::Land && in.speed_mps < 0.05;
  if (last_position_) {
    travelled_m_ += (s.position - *last_position_).norm();
  }
  last_position_ = s.position;
  if (setup_.time_limit_s && !time_up_) {
    const auto& r = explorer_.lastReplan();
    const double speed = std::max(0.3, in.t > 0.0 ? travelled_m_ / in.t : 0.0);
    const double home_s = r.home_known ? (r.home_ground_m + r.home_air_m) / speed : 0.0;
    time_up_ = in.t + 1.5 * home_s + 20.0 >= *setup_.time_limit_s;
  }
  if (time_up_) {
    e.command = exploration::MissionCommand::ReturnHome;
  }
  last_out_ = explorer_.step(e);
  // A goal the vehicle stays near without the frontier going away (or never reaches) is
  // abandoned: the sensor cannot observe it from where the vehicle can be. (Not for wall
  // following: it never pursues the goals.)
  if (setup_.strategy != ExploreStrategy::WallFollowing) {
    (void)watchdog_.update(explorer_, last_out_.state, s.position, in.t);
  }
  if (in.t >= next_volume_t_) {
    volume_.emplace_back(in.t, explorer_.map().knownVolumeM3());
    next_volume_t_ = in.t + setup_.volume_sample_s;
  }
  if (explorer_.replanCount() != seen_replans_) {
    // The replan's vehicle field matches the current grid: keep its path to the goal as points.
    seen_replans_ = explorer_.replanCount();
    path_.clear();
    const auto& r = explorer_.lastReplan();
    if (r.best) {
      path_ = fieldPath(explorer_.planner().vehicleField(), r.frontiers[*r.best].cluster.goal_odom,
                        path_air_);
      std::reverse(path_.begin(), path_.end());  // vehicle first
      std::reverse(path_air_.begin(), path_air_.end());
    }
    home_path_.clear();
    if (r.home_known && explorer_.map().trusted()) {
      home_path_ = fieldPath(explorer_.planner().homeField(), s.position, home_air_);
    }
  }
  // The hybrid mission plans on its own local grid (16 m around the vehicle) towards the goal it
  // is given: a far goal handed as it is (a frontier or the base behind bends, loops and shafts)
  // is clamped into that grid as the crow flies. It gets a point along the exploration map's way.
  const double mission_ahead = setup_.mission_lookahead_m;
  const bool walls = setup_.strategy == ExploreStrategy::WallFollowing;
  cmd.mode = last_out_.mode;
  switch (last_out_.state) {
    case MissionState::TransitionToFrontier:
      cmd.hold = false;
      cmd.goal = walls ? Goal::wallFollowing()
                       : Goal::inOdometry(carrot(path_, s.position, setup_.waypoint_lookahead_m,
                                                 last_out_.goal_odom.value_or(s.position)));
      cmd.follow_walls = walls;
      if (last_out_.goal_odom && !walls) {
        cmd.mission_goal_odom =
            missionCarrot(path_, path_air_, s.position, mission_ahead, *last_out_.goal_odom);
      }
      break;
    case MissionState::PushFrontier: {
      cmd.hold = false;
      Vec3 ahead = s.position + setup_.waypoint_lookahead_m * last_out_.push_direction;
      if (mode_ != RunMode::Aerial) {
        ahead.z() = s.position.z();
      }
      cmd.goal = walls ? Goal::wallFollowing() : Goal::inOdometry(ahead);
      cmd.follow_walls = walls;
      if (!walls) {
        cmd.mission_goal_odom = ahead;
      }
      break;
    }
    case MissionState::ReturnToBase: {
      cmd.hold = false;
      Vec3 wp = last_out_.goal_odom.value_or(base_);
      if (walls) {
        // Wall following has no map path of its own: home along the trail it came.
        if (const auto t =
                explorer_.trail().homeWaypoint(s.position, setup_.waypoint_lookahead_m)) {
          wp = t->position_odom;
        }
      }
      cmd.goal = Goal::inOdometry(wp);
      if (walls || home_path_.empty()) {
        const auto t = explorer_.trail().homeWaypoint(s.position, mission_ahead);
        cmd.mission_goal_odom = t ? t->position_odom : base_;
      } else {
        cmd.mission_goal_odom =
            missionCarrot(home_path_, home_air_, s.position, mission_ahead, base_);
      }
      break;
    }
    default:
      break;  // Start, Land, Finished: hold
  }
  if (cmd.mission_goal_odom) {
    if (mission_goal_ && (*mission_goal_ - *cmd.mission_goal_odom).norm() <= 1.0) {
      cmd.mission_goal_odom.reset();
    } else {
      mission_goal_ = cmd.mission_goal_odom;
    }
  }
  return cmd;
}

bool ExploreRun::finished() const { return last_out_.state == MissionState::Finished; }

Status ExploreRun::status() const {
  return last_out_.outcome == MissionOutcome::Returned ? Status::Successful : Status::Stuck;
}

std::string ExploreRun::reason() const {
  std::string r = "exploration: " + outcomeName(last_out_.outcome);
  const auto& log = explorer_.mission().transitions();
  if (!log.empty()) {
    r += " (" + log.back().reason + ")";
  }
  return r;
}

ExplorationResult ExploreRun::summary(Status run_status, double energy_used_j, double t) const {
  ExplorationResult x;
  x.strategy = std::string(toString(setup_.strategy));
  const MissionOutcome o = explorer_.mission().outcome();
  if (o != MissionOutcome::Running) {
    x.outcome = outcomeName(o);
  } else if (run_status == Status::Collided) {
    x.outcome = "collided";
  } else if (run_status == Status::Stuck) {
    x.outcome = "stuck";
  } else {
    x.outcome = std::string(toString(run_status));
  }
  x.return_reason = std::string(exploration::toString(explorer_.mission().returnReason()));
  if (time_up_ && x.return_reason == "commanded") {
    x.return_reason = "time limit";
  }
  x.returned = o == MissionOutcome::Returned;
  x.capacity_j = setup_.battery.capacity_j * setup_.battery.initial_fraction;
  x.energy_left_j = std::max(0.0, x.capacity_j - energy_used_j);
  x.known_volume_m3 = explorer_.map().knownVolumeM3();
  x.centreline_m = centreline_m_;
  x.transitions = explorer_.mission().transitions().size();
  x.abandoned_goals = watchdog_.abandoned();
  for (const auto& tr : explorer_.mission().transitions()) {
    if (x.transition_log.size() >= 50) {
      break;
    }
    x.transition_log.push_back(std::to_string(tr.time_s) + ": " +
                               std::string(exploration::toString(tr.from)) + " -> " +
                               std::string(exploration::toString(tr.to)) + ": " + tr.reason);
  }
  // Seen: the sample's exploration-map cell is known (free or occupied).
  for (std::size_t i = 0; i < centreline_odom_.size(); ++i) {
    x.reachable_centreline_m += centreline_w_[i];
    if (explorer_.map().occupancy(centreline_odom_[i]) != Occupancy::Unknown) {
      x.seen_centreline_m += centreline_w_[i];
    }
  }
  if (x.reachable_centreline_m > 0.0) {
    x.seen_share = x.seen_centreline_m / x.reachable_centreline_m;
  }
  {
    const auto& r = explorer_.lastReplan();
    std::string d = "last replan: " + std::string(exploration::toString(r.status)) + ", " +
                    std::to_string(r.frontiers.size()) + " clusters, " +
                    std::to_string(r.frontier_cells) + " frontier cells";
    const auto excluded =
        explorer_.views().excludedSlots(explorer_.map().grid(), explorer_.map().frontiers());
    d += " (" + std::to_string(std::count(excluded.begin(), excluded.end(), std::uint8_t{1})) +
         " in view and unresolved, left out)";
    if (r.best) {
      const auto& f = r.frontiers[*r.best];
      d += ", goal (" + std::to_string(f.cluster.goal_odom.x()) + ", " +
           std::to_string(f.cluster.goal_odom.y()) + ", " +
           std::to_string(f.cluster.goal_odom.z()) + ") gain " + std::to_string(f.gain_m3) +
           " m3, cost " + std::to_string(f.path_cost);
    }
    x.transition_log.push_back(d);
  }
  x.volume_over_time = volume_;
  x.volume_over_time.emplace_back(t, x.known_volume_m3);
  return x;
}

}  // namespace burrow::scenario::detail
