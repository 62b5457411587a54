#include "burrow/mission/hybrid_mission.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "burrow/core/error.hpp"
#include "burrow/mobility/vertical_state_machine.hpp"
#include "burrow/mobility/z_reference.hpp"
#include "burrow/terrain/terrain_map.hpp"

namespace burrow::mission {
namespace {

/// A return from the vehicle itself (wheels, frame): within `radius` horizontally and 0.5 m
/// vertically of the body origin `body` (odometry frame [m]).
bool isSelfReturn(const Vec3f& q, const Vec3f& body, double radius) {
  const auto r2 = static_cast<float>(radius * radius);
  return (q - body).head<2>().squaredNorm() < r2 && std::abs(q.z() - body.z()) < 0.5F;
}

constexpr double kPrimitiveElevation = 15.0 * std::numbers::pi / 180.0;  // §7.3 [rad]
constexpr double kInPlaceRadius = 0.3;  // a fly to within this horizontally is vertical [m]
// Returns kept for the landing check: the last seconds, within this horizontal radius [s, m].
constexpr double kNearMemoryS = 3.0;
constexpr double kHeightNoiseM = 0.03;  // height-sensor noise allowance [m]
constexpr float kNearMemoryRadiusM = 3.0F;
// Rolling on with a held take-off is progress (and restarts its timer) once it brings the vehicle
// this much nearer the goal [m].
constexpr double kHeldTakeOffProgressM = 0.5;
constexpr double kAirClearance = 0.3;  // climbs in place go this far above the path [m]
constexpr double kMaxRollSlope = 15.0 * std::numbers::pi / 180.0;  // landing check [rad]
// Approach height above the ground before a landing on ground not yet seen from near [m]: the
// -15 deg ring meets the floor 2.2 m ahead.
constexpr double kLandingApproachHeightM = 0.6;

bool isTransition(MobilityServiceMode m) {
  return m == MobilityServiceMode::TakeOff || m == MobilityServiceMode::Land;
}

bool usesPlanner(MobilityServiceMode m) {
  return m == MobilityServiceMode::FlyTo || m == MobilityServiceMode::FlyForward ||
         m == MobilityServiceMode::DriveTo || m == MobilityServiceMode::DriveForward;
}

/// An air node that is air because of what the map shows (an obstacle to climb over, a drop, a
/// shaft, ground the terrain layer closed), not merely because the floor under it was not observed
/// yet: scanning down its column, an occupied cell comes before any unknown one, or at least five
/// observed free cells do (a floor on a voxel boundary leaves two or three cells cleared by
/// grazing beams above the never observed space under the floor: not a drop).
bool knownAir(const VoxelGrid3& grid, const PathNode& n) {
  // A node in unknown space is air only because nobody has seen it (unknown voxels are never
  // ground nodes here): no reason to take off. At an open end of a drift the space right above
  // the last metres of seen floor stays unknown (no beam passes through it), and this made a
  // rolling vehicle take off there, and the landing rule land it again, for ever.
  if (n.mode != MobilityMode::Aerial || grid.at(n.cell) == Occupancy::Unknown) {
    return false;
  }
  int free_cells = 0;
  for (int k = 1; k <= 12; ++k) {
    const Occupancy o = grid.at(Index3(n.cell.x(), n.cell.y(), n.cell.z() - k));
    if (o == Occupancy::Occupied) {
      return true;
    }
    if (o == Occupancy::Unknown) {
      return free_cells >= 5;
    }
    ++free_cells;
  }
  return true;
}

/// Flying: whether the column under path node `n` can be rolled on from the ground at
/// `ground_z` [m], `horizontal_m` away: the first occupied cell below lies within the step and
/// slope tolerance of the current ground, or nothing but unobserved space lies under observed free
/// cells that stay above the current ground (optimistic: the hybrid client checks the landing spot
/// itself with the height sensor, and the rolling planner sees the floor ahead).
bool rollableColumn(const VoxelGrid3& grid, const TraversabilityLayer* terrain, const PathNode& n,
                    double ground_z, double horizontal_m) {
  if (terrain != nullptr &&
      terrain->atPoint(n.position.head<2>()) == Traversability::Untraversable) {
    return false;
  }
  const double res = grid.resolution();
  const double tolerance = 1.5 * res + std::tan(kMaxRollSlope) * horizontal_m;
  for (int k = 1; k <= 40; ++k) {
    const Index3 c(n.cell.x(), n.cell.y(), n.cell.z() - k);
    const Occupancy o = grid.at(c);
    if (o == Occupancy::Occupied) {
      const double top = grid.center(c).z() + 0.5 * res;
      return std::abs(top - ground_z) <= tolerance;
    }
    if (o == Occupancy::Unknown) {
      return grid.center(c).z() + 0.5 * res >= ground_z - tolerance;
    }
  }
  return false;
}

/// The ground under a path node as the mission's ground model sees it.
struct GroundSample {
  double z{0.0};            ///< surface height [m]
  double uncertainty{0.0};  ///< [m]: 0 for the terrain's elevation, a voxel for the map's
};

/// What the sensors have seen of the column under a path node.
struct ColumnView {
  /// The ground a vehicle at the node would roll on, when it has been seen: the terrain map's
  /// elevation of the column (the mean z of the ground points of the last scans: no free-space
  /// carving and no voxel steps, so a floor on a voxel boundary is one height) when it has points
  /// there at or below the node, else the top of the first occupied voxel under the node with
  /// only observed free cells between. Empty when neither has seen it (the floor under the edge
  /// of a step down, a sampling hole).
  std::optional<GroundSample> ground;
  /// Bottom of the observed free cells right under the node [m]: beams passed down to here.
  double free_bottom{0.0};
};

/// True when no voxel the map holds occupied lies within `radius` (horizontally, as a square of
/// cells) of `xy` between heights `z_lo` and `z_hi` [m]: the column a vertical manoeuvre sweeps.
bool columnClear(const VoxelGrid3& grid, const Vec2& xy, double z_lo, double z_hi, double radius) {
  const double res = grid.resolution();
  const Index3 c0 = grid.cellOf(Vec3(xy.x(), xy.y(), z_lo));
  const Index3 c1 = grid.cellOf(Vec3(xy.x(), xy.y(), z_hi));
  const int r = static_cast<int>(std::ceil(radius / res));
  for (int k = c0.z(); k <= c1.z(); ++k) {
    for (int i = -r; i <= r; ++i) {
      for (int j = -r; j <= r; ++j) {
        if (grid.at(Index3(c0.x() + i, c0.y() + j, k)) == Occupancy::Occupied) {
          return false;
        }
      }
    }
  }
  return true;
}

ColumnView viewColumn(const VoxelGrid3& grid, const terrain::TerrainMap* tm, const PathNode& n) {
  const double res = grid.resolution();
  ColumnView view;
  view.free_bottom = n.position.z() - 0.5 * res;
  for (int k = 1; k <= 40; ++k) {
    const Index3 c(n.cell.x(), n.cell.y(), n.cell.z() - k);
    const Occupancy o = grid.at(c);
    if (o == Occupancy::Occupied) {
      view.ground = GroundSample{grid.center(c).z() + 0.5 * res, res};
      break;
    }
    if (o == Occupancy::Unknown) {
      break;
    }
    view.free_bottom = grid.center(c).z() - 0.5 * res;
  }
  if (tm != nullptr) {
    if (const auto i = tm->grid.indexOf(n.position.x(), n.position.y()); i && tm->count[*i] > 0) {
      const double e = tm->elevation_m[*i];
      if (std::isfinite(e) && e <= n.position.z() + 0.5 * res) {
        view.ground = GroundSample{e, 0.0};
      }
    }
  }
  return view;
}

/// Follows the ground under a path from a known height, column by column, and says where it
/// stops being rollable: a change between two seen columns larger than a wheel rolls over on a
/// slope of at most 15 deg, or a stretch of unseen ground that is a drop, i.e. beams passed
/// below the ground before it (the floor at the vehicle's level is not there; the lower floor
/// beyond a ledge, hidden under its edge). Unseen ground without that evidence (the rings'
/// blind ring and their gaps, the floor behind an obstacle seen from above) is taken as
/// rollable: the hybrid client checks a landing spot with the height sensor, and the rolling
/// vehicle sees the floor as it comes closer.
class GroundRun {
 public:
  enum class Verdict { Ok, Drop, Step };

  /// @param z, xy ground at the start (under the wheels, or below the flying vehicle) [m]
  /// @param step_m max_roll_step_m; @param res voxel size [m]
  /// @param drop_within, drop_gap a drop counts when its unseen stretch begins within
  ///        drop_within along the path and is at least drop_gap long [m]
  GroundRun(double z, const Vec2& xy, double step_m, double res, double drop_within,
            double drop_gap)
      : z_(z), xy_(xy), step_(step_m), res_(res), drop_within_(drop_within), drop_gap_(drop_gap) {}

  /// The next node along the path, `arc` from its start [m].
  Verdict add(const ColumnView& view, const Vec2& xy, double arc) {
    if (!view.ground) {
      if (view.free_bottom < z_ - uncertainty_ - (step_ + res_)) {
        dropped_ = true;
      }
      return dropped_ && last_arc_ <= drop_within_ && arc - last_arc_ >= drop_gap_ ? Verdict::Drop
                                                                                   : Verdict::Ok;
    }
    const GroundSample& g = *view.ground;
    const double run = (xy - xy_).norm();
    const double allowed = step_ + std::tan(kMaxRollSlope) * run + uncertainty_ + g.uncertainty;
    if (std::abs(g.z - z_) > allowed) {
      return Verdict::Step;
    }
    z_ = g.z;
    uncertainty_ = g.uncertainty;
    xy_ = xy;
    last_arc_ = arc;
    dropped_ = false;
    return Verdict::Ok;
  }

 private:
  double z_;
  double uncertainty_{0.0};
  Vec2 xy_;
  double step_;
  double res_;
  double drop_within_;
  double drop_gap_;
  double last_arc_{0.0};
  bool dropped_{false};
};

/// Distance along the path from its first node to each node [m].
std::vector<double> arcLengths(const std::vector<PathNode>& path) {
  std::vector<double> arc(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    arc[i] = arc[i - 1] + (path[i].position - path[i - 1].position).norm();
  }
  return arc;
}

/// Flying at a height of its own, the vehicle follows the path's x-y only: the node `lookahead`
/// along the path measured horizontally (a path that first drops to the floor, where air nodes
/// cost the least, would put the arc-length waypoint straight below the vehicle). The last node
/// when the path is shorter.
PathNode horizontalWaypoint(const std::vector<PathNode>& path, double lookahead) {
  double run = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    run += (path[i].position - path[i - 1].position).head<2>().norm();
    if (run >= lookahead) {
      return path[i];
    }
  }
  return path.back();
}

/// Distance along the path to the first node after the start satisfying `pred`; infinity if none.
template <typename Pred>
double distanceToFirst(const std::vector<PathNode>& path, const std::vector<double>& arc,
                       Pred pred) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (pred(path[i])) {
      return arc[i];
    }
  }
  return std::numeric_limits<double>::infinity();
}

/// The A* parameters of a flying vehicle: unknown voxels cost flying_unknown_cost_factor times
/// known ones (never free), so the path stays in observed space wherever it can.
AStarParams flyingAStarParams(const HybridSetup& setup) {
  AStarParams p = setup.astar;
  if (p.unknown_policy != UnknownPolicy::Occupied) {
    p.unknown_policy = UnknownPolicy::Penalised;
    p.unknown_cost_factor = std::max(p.unknown_cost_factor, setup.flying_unknown_cost_factor);
  }
  return p;
}

}  // namespace

void HybridSetup::validate() const {
  map.validate();
  astar.validate();
  terrain.validate();
  client.validate();
  services.validate();
  const auto positive = [](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw ConfigError(std::string("hybrid.") + field + " must be > 0 (got " + std::to_string(v) +
                        ")");
    }
  };
  positive(replan_period_s, "replan_period_s");
  positive(map_insert_period_s, "map_insert_period_s");
  positive(grid_size_xy_m, "grid_size_xy_m");
  positive(waypoint_lookahead_m, "waypoint_lookahead_m");
  positive(takeoff_lookahead_m, "takeoff_lookahead_m");
  positive(landing_lookahead_m, "landing_lookahead_m");
  positive(no_path_stuck_s, "no_path_stuck_s");
  positive(unseen_ground_lookahead_m, "unseen_ground_lookahead_m");
  positive(unseen_ground_gap_m, "unseen_ground_gap_m");
  const auto non_negative = [](double v, const char* field) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw ConfigError(std::string("hybrid.") + field + " must be >= 0 (got " + std::to_string(v) +
                        ")");
    }
  };
  non_negative(max_roll_step_m, "max_roll_step_m");
  hysteresis.validate();
  if (!(std::isfinite(flying_unknown_cost_factor) && flying_unknown_cost_factor >= 1.0)) {
    throw ConfigError("hybrid.flying_unknown_cost_factor must be >= 1 (got " +
                      std::to_string(flying_unknown_cost_factor) + ")");
  }
  non_negative(self_filter_radius_m, "self_filter_radius_m");
  if (!(std::isfinite(grid_margin_z_m) && grid_margin_z_m >= 0.0)) {
    throw ConfigError("hybrid.grid_margin_z_m must be >= 0 (got " +
                      std::to_string(grid_margin_z_m) + ")");
  }
  if (map_insert_decimation < 1) {
    throw ConfigError("hybrid.map_insert_decimation must be >= 1 (got " +
                      std::to_string(map_insert_decimation) + ")");
  }
  if (grid_size_xy_m / map.resolution_m > 2000.0) {
    throw ConfigError("hybrid.grid_size_xy_m / map.resolution_m must be <= 2000 (got " +
                      std::to_string(grid_size_xy_m / map.resolution_m) + ")");
  }
}

HybridMission::HybridMission(const HybridSetup& setup, const Vec3& goal_odom, double floor_z,
                             double ceiling_z)
    : setup_((setup.validate(), setup)),
      goal_odom_(goal_odom),
      floor_z_(floor_z),
      ceiling_z_(ceiling_z),
      map_(setup.map),
      terrain_(setup.terrain),
      astar_(setup.astar),
      astar_flying_(flyingAStarParams(setup)),
      roll_fly_(setup.hysteresis),
      client_(setup.client),
      services_(setup.services, MobilityServiceMode::Idle) {}

void HybridMission::onOdometry(const State& measured) {
  if (map_.onState(measured)) {
    terrain_.reset();
    ++stats_.map_resets;
    next_replan_t_ = measured.stamp;  // the old path lived in the forgotten map
  }
}

void HybridMission::rememberNearReturns(const PointCloud& scan_sensor,
                                        const Transform3& T_odom_sensor, double t, bool rolling) {
  while (!near_returns_.empty() && near_returns_.front().first < t - kNearMemoryS) {
    near_returns_.pop_front();
  }
  if (rolling) {
    near_returns_.clear();  // only a landing looks at them
    return;
  }
  const Eigen::Matrix3f R = T_odom_sensor.linear().cast<float>();
  const Vec3f p0 = T_odom_sensor.translation().cast<float>();
  const Vec3f body = body_odom_ ? body_odom_->cast<float>() : p0;
  constexpr float kRadius2 = kNearMemoryRadiusM * kNearMemoryRadiusM;
  std::vector<Vec3f> kept;
  for (const Point& raw : scan_sensor.points) {
    const Vec3f p = raw.xyz();
    if (!p.allFinite()) {
      continue;
    }
    const Vec3f q = R * p + p0;
    if (q.z() > body.z() || (q - body).head<2>().squaredNorm() > kRadius2 ||
        isSelfReturn(q, body, setup_.self_filter_radius_m)) {
      continue;
    }
    kept.push_back(q);
  }
  near_returns_.emplace_back(t, std::move(kept));
}

std::optional<double> HybridMission::highestNearReturn(const Vec2& xy, double radius,
                                                       double below_z) const {
  const auto r2 = static_cast<float>(radius * radius);
  const Eigen::Vector2f c = xy.cast<float>();
  std::optional<double> top;
  for (const auto& [stamp, points] : near_returns_) {
    for (const Vec3f& q : points) {
      if (q.z() < below_z && (q.head<2>() - c).squaredNorm() < r2 && (!top || q.z() > *top)) {
        top = q.z();
      }
    }
  }
  return top;
}

void HybridMission::onScan(const PointCloud& scan_sensor, const Transform3& T_odom_sensor, double t,
                           std::optional<double> contact_z_odom) {
  rolling_contact_z_ = contact_z_odom;
  rememberNearReturns(scan_sensor, T_odom_sensor, t, contact_z_odom.has_value());
  if (t + 1e-9 < next_insert_t_) {
    return;
  }
  next_insert_t_ = t + setup_.map_insert_period_s;
  const auto n = scan_sensor.size();
  scratch_.clear();
  scratch_.reserve(n / static_cast<std::size_t>(setup_.map_insert_decimation) + 9);
  const Eigen::Matrix3f R = T_odom_sensor.linear().cast<float>();
  const Vec3f p0 = T_odom_sensor.translation().cast<float>();
  const Vec3f body = body_odom_ ? body_odom_->cast<float>() : p0;
  for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(setup_.map_insert_decimation)) {
    const Vec3f p = scan_sensor.points[i].xyz();
    if (!p.allFinite()) {
      continue;
    }
    const Vec3f q = R * p + p0;
    // Returns from the vehicle itself (wheels, frame) are neither map nor terrain.
    if (isSelfReturn(q, body, setup_.self_filter_radius_m)) {
      continue;
    }
    scratch_.push_back(q);
  }
  if (setup_.use_terrain && body_odom_) {
    terrain_.insertScan(scratch_, *body_odom_);
  }
  if (contact_z_odom) {
    const double res = setup_.map.resolution_m;
    const Vec3 c = T_odom_sensor.translation();
    // One point in the middle of each voxel under the body (within +-0.3 m), half a voxel below
    // the contact so a floor on a voxel boundary still supports the cells above it.
    const auto z = static_cast<float>(*contact_z_odom - 0.5 * res);
    const double x0 = (std::floor(c.x() / res) + 0.5) * res;
    const double y0 = (std::floor(c.y() / res) + 0.5) * res;
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        scratch_.emplace_back(static_cast<float>(x0 + i * res), static_cast<float>(y0 + j * res),
                              z);
      }
    }
  }
  map_.insertScan(scratch_, T_odom_sensor.translation());
  if (!bottom_odom_.empty()) {
    map_.insertScan(bottom_odom_, bottom_origin_);
    bottom_odom_.clear();
  }
}

void HybridMission::onBottomCloud(std::span<const Vec3f> points_body,
                                  const Transform3& T_odom_body) {
  bottom_odom_.clear();
  const Eigen::Matrix3f R = T_odom_body.linear().cast<float>();
  const Vec3f p0 = T_odom_body.translation().cast<float>();
  for (const Vec3f& p : points_body) {
    if (p.allFinite()) {
      bottom_odom_.push_back(R * p + p0);
    }
  }
  bottom_origin_ = T_odom_body.translation();
  body_odom_ = T_odom_body.translation();
}

void HybridMission::setStuck(double t, std::string reason) {
  if (!stuck_since_) {
    stuck_since_ = t;
  }
  stuck_reason_ = std::move(reason);
}

void HybridMission::send(const ServiceRequest& request, double t) {
  const TransitionResult r = services_.request(request);
  if (!r.accepted) {
    ++stats_.refused;
    queue_.clear();
    return;
  }
  if (request.mode == MobilityServiceMode::TakeOff && r.status == TransitionStatus::Started) {
    ++stats_.take_offs;
    roll_fly_.recordSwitch(MobilityMode::Aerial, t);
  } else if (request.mode == MobilityServiceMode::Land && r.status == TransitionStatus::Started) {
    ++stats_.landings;
    roll_fly_.recordSwitch(MobilityMode::Ground, t);
  }
}

void HybridMission::setFollowWalls(bool on) {
  if (follow_walls_ && !on) {
    next_replan_t_ = -std::numeric_limits<double>::infinity();  // plan towards the goal now
  }
  follow_walls_ = on;
}

void HybridMission::setGoal(const Vec3& goal_odom) {
  goal_odom_ = goal_odom;
  next_replan_t_ = -std::numeric_limits<double>::infinity();
  if (last_position_) {
    roll_fly_.newGoal((goal_odom_ - *last_position_).norm());
  }
}

double HybridMission::flyingZ(const State& odom, const Clearance& clearance,
                              const PathNode& wp) const {
  const ZReference ref = heightTarget(clearance, setup_.services.vertical);
  double z_wanted = zInOdometry(ref, odom.position.z(), clearance);
  if (ref.frame == ZFrame::Ground && clearance.bottom_m) {
    // Raised by as much as the ground under the node, when seen, lies above the ground under the
    // vehicle (the top of a block ahead); a lower ground ahead lowers nothing (the path does).
    const terrain::TerrainMap* tm = terrain_map_ ? &*terrain_map_ : nullptr;
    if (const auto g = viewColumn(grid_, tm, wp).ground) {
      z_wanted += std::max(0.0, g->z - (odom.position.z() - *clearance.bottom_m));
    }
  }
  if (!(z_wanted > wp.position.z())) {
    return wp.position.z();
  }
  // Up the waypoint's column only while the nodes stay traversable (a hanging obstacle, the
  // roof of a low section).
  const double res = grid_.resolution();
  double z = wp.position.z();
  for (Index3 c = wp.cell + Index3(0, 0, 1);
       grid_.contains(c) && grid_.center(c).z() <= z_wanted + 0.5 * res &&
       classifyNode(grid_, setup_.astar, c) != NodeClass::Blocked;
       c.z() += 1) {
    z = std::min(grid_.center(c).z(), z_wanted);
  }
  return z;
}

void HybridMission::replan(const State& odom, const Clearance& clearance, double t,
                           std::span<const Vec3f> bottom_cloud) {
  ++stats_.replans;
  next_replan_t_ = t + setup_.replan_period_s;
  const double res = setup_.map.resolution_m;
  const int nxy = std::max(3, static_cast<int>(std::ceil(setup_.grid_size_xy_m / res)));
  const double z_lo = floor_z_ - setup_.grid_margin_z_m;
  const double z_hi = ceiling_z_ + setup_.grid_margin_z_m;
  const int nz = std::max(3, static_cast<int>(std::ceil((z_hi - z_lo) / res)));
  const Vec3 center(odom.position.x(), odom.position.y(), 0.5 * (z_lo + z_hi));
  map_.exportGrid(center, Index3(nxy, nxy, nz), grid_);

  // The goal, clamped into the grid one cell inside its border, moved to the nearest
  // traversable cell of its column when it lies in an obstacle or its inflation.
  const Vec3 lo = grid_.origin() + Vec3::Constant(1.5 * res);
  const Vec3 hi = grid_.origin() + grid_.dims().cast<double>() * res - Vec3::Constant(1.5 * res);
  Vec3 goal = goal_odom_.cwiseMax(lo).cwiseMin(hi);
  Index3 gc = grid_.cellOf(goal);
  if (classifyNode(grid_, setup_.astar, gc) == NodeClass::Blocked) {
    for (int dk = 1; dk < grid_.dims().z(); ++dk) {
      bool moved = false;
      for (const int s : {1, -1}) {
        const Index3 c(gc.x(), gc.y(), gc.z() + s * dk);
        if (grid_.contains(c) && classifyNode(grid_, setup_.astar, c) != NodeClass::Blocked) {
          gc = c;
          moved = true;
          break;
        }
      }
      if (moved) {
        break;
      }
    }
    goal = grid_.center(gc);
  }

  // Rolling, the start is the free cell right above the ground under the wheels.
  Vec3 start = odom.position;
  if (rolling_contact_z_) {
    for (const double k : {0.5, 1.5, 2.5}) {
      const Vec3 s(odom.position.x(), odom.position.y(), *rolling_contact_z_ + k * res);
      if (grid_.atPoint(s) != Occupancy::Occupied) {
        start = s;
        break;
      }
    }
  }
  layer_.reset();
  terrain_map_.reset();
  if (setup_.use_terrain) {
    if (auto tm = terrain_.analyze()) {
      layer_ = terrain::toTraversabilityLayer(*tm, setup_.terrain.inflate_untraversable_m);
      terrain_map_ = std::move(*tm);
    } else {
      ++stats_.terrain_failures;
    }
  }
  const MobilityMode current = mobilityModeOf(services_.mode());
  AStarPlanner& astar = current == MobilityMode::Aerial ? astar_flying_ : astar_;
  const PathResult path =
      layer_ ? astar.plan(grid_, *layer_, start, goal) : astar.plan(grid_, start, goal);
  last_path_ = path.path;  // for lastPath() (visualisation) only
  if (!path.found() || path.path.size() < 2) {
    if (!no_path_since_) {
      no_path_since_ = t;
    }
    if (t - *no_path_since_ >= setup_.no_path_stuck_s) {
      setStuck(*no_path_since_, "hybrid A*: " + std::string(toString(path.status)) + " for " +
                                    std::to_string(t - *no_path_since_) + " s");
    }
    return;
  }
  ++stats_.paths_found;
  no_path_since_.reset();
  const std::vector<double> arc = arcLengths(path.path);

  MobilityMode next_mode = current;
  bool footprint_seen = false;  // flying: the terrain layer knows the ground under the body
  bool spot_covered = false;    // flying: the last seconds' returns include the ground under it
  const auto known_air = [&](const PathNode& n) { return knownAir(grid_, n); };
  const terrain::TerrainMap* tm = terrain_map_ ? &*terrain_map_ : nullptr;
  if (current == MobilityMode::Ground) {
    if (distanceToFirst(path.path, arc, known_air) <= setup_.takeoff_lookahead_m) {
      next_mode = MobilityMode::Aerial;
    }
    // The ground along the path, followed from the ground under the wheels: a step up or down
    // the wheels cannot roll, or ground never seen just ahead (the lower floor beyond a ledge,
    // hidden under its edge: the rolling planner drops the points below the vehicle and would
    // roll off), needs flight too.
    const double contact =
        rolling_contact_z_.value_or(odom.position.z() - clearance.bottom_m.value_or(0.0));
    GroundRun run(contact, odom.position.head<2>(), setup_.max_roll_step_m, res,
                  setup_.unseen_ground_lookahead_m, setup_.unseen_ground_gap_m);
    for (std::size_t i = 1; next_mode == MobilityMode::Ground && i < path.path.size() &&
                            arc[i] <= setup_.takeoff_lookahead_m;
         ++i) {
      const PathNode& n = path.path[i];
      if (run.add(viewColumn(grid_, tm, n), n.position.head<2>(), arc[i]) !=
          GroundRun::Verdict::Ok) {
        next_mode = MobilityMode::Aerial;
      }
    }
    // Take off only where the column the body climbs through is free, up to the take-off height
    // plus the body, as wide as the landing's column: the top clearance sensor sees straight up
    // only and the rings miss a shelf's lip over the body's edge; under a low roof the client
    // would refuse the take-off and the mission idle. Rolling on along the path moves the
    // vehicle out from under it (the next replan checks again). Held for no_path_stuck_s
    // without coming kHeldTakeOffProgressM nearer the goal, a low roof goes to the client (whose
    // veto reports it) and a lip makes the mission stuck: never a freeze reported as running.
    // The hold's timer restarts only when rolling on brings the vehicle kHeldTakeOffProgressM
    // nearer the goal than it has been since (not when it turns back and comes again).
    const double to_goal = (goal_odom_ - odom.position).norm();
    if (held_take_off_since_ && to_goal < held_take_off_to_goal_m_ - kHeldTakeOffProgressM) {
      held_take_off_since_ = t;
      held_take_off_to_goal_m_ = to_goal;
    }
    if (next_mode == MobilityMode::Aerial) {
      const double height =
          setup_.client.takeoff_height_m.value_or(setup_.services.takeoff_height_m);
      const double margin = setup_.astar.clearance_m + res;
      const bool column =
          columnClear(grid_, odom.position.head<2>(), contact + setup_.max_roll_step_m + res,
                      contact + height + margin, margin);
      const bool low_roof = clearance.top_m && std::isfinite(*clearance.top_m) &&
                            *clearance.top_m < setup_.client.min_takeoff_top_clearance_m;
      if (!column || low_roof) {
        if (!held_take_off_since_) {
          held_take_off_since_ = t;
          held_take_off_to_goal_m_ = to_goal;
        }
        if (t - *held_take_off_since_ < setup_.no_path_stuck_s) {
          ++stats_.held_take_offs;
          next_mode = MobilityMode::Ground;
        } else if (!column) {
          setStuck(*held_take_off_since_,
                   "take-off held for " + std::to_string(t - *held_take_off_since_) +
                       " s: the column above the body is not free up to the take-off height");
          return;
        }
      } else {
        held_take_off_since_.reset();
      }
    }
  } else {
    held_take_off_since_.reset();
    const double length = arc.back();
    // Land when every column along the next landing_lookahead_m of the path can be rolled on
    // from the ground under the vehicle and the ground followed column by column has no step
    // and no drop (the rule that makes a rolling vehicle take off, over the whole lookahead: no
    // landing on a block's top or in front of a ledge, only to take off again). Unseen ground
    // without a drop does not keep the vehicle in the air (the rings do not reach the floor
    // under and just ahead of a flying vehicle); the hybrid client checks the ground under it
    // with the height sensor.
    bool ground_run = clearance.bottom_m.has_value();
    footprint_seen = layer_.has_value();
    if (ground_run) {
      const double ground_z = odom.position.z() - *clearance.bottom_m;
      const double lookahead = std::min(setup_.landing_lookahead_m, length);
      GroundRun run(ground_z, odom.position.head<2>(), setup_.max_roll_step_m, res, lookahead,
                    setup_.unseen_ground_gap_m);
      for (std::size_t i = 1; i < path.path.size() && arc[i - 1] <= lookahead; ++i) {
        const PathNode& n = path.path[i];
        const double horizontal = (n.position - odom.position).head<2>().norm();
        if (!rollableColumn(grid_, layer_ ? &*layer_ : nullptr, n, ground_z, horizontal) ||
            run.add(viewColumn(grid_, tm, n), n.position.head<2>(), arc[i]) !=
                GroundRun::Verdict::Ok) {
          ground_run = false;
          break;
        }
      }
    }
    // Land descends in place: the column the body sweeps down to the ground must be clear of
    // everything the map holds (a block beside the vehicle is outside the height sensor's cone).
    if (ground_run) {
      const double ground_z = odom.position.z() - *clearance.bottom_m;
      ground_run =
          columnClear(grid_, odom.position.head<2>(), ground_z + setup_.max_roll_step_m + res,
                      odom.position.z(), setup_.astar.clearance_m + res);
      // ... and of the last seconds' returns around it, every one of them: the map holds every
      // 4th return, and a block's top seen at a grazing angle may never make a voxel occupied.
      const auto top = highestNearReturn(odom.position.head<2>(), setup_.astar.clearance_m + res,
                                         odom.position.z());
      ground_run = ground_run && (!top || *top <= ground_z + setup_.max_roll_step_m);
      spot_covered = top.has_value();
      // The downward height sensor's cone (gravity aligned, from the body origin): from high up
      // it covers the whole footprint, and every point in it must lie at the ground's height.
      const double r_spot = setup_.astar.clearance_m + 0.5 * res;
      double reach = 0.0;
      for (const Vec3f& q : bottom_cloud) {
        if (!q.allFinite()) {
          continue;
        }
        const double r = q.head<2>().cast<double>().norm();
        if (r <= r_spot + res &&
            std::abs(q.z() + *clearance.bottom_m) > setup_.max_roll_step_m + kHeightNoiseM) {
          // A rock under or beside the body (between the two sonars), or the body over a rock
          // whose top a sonar reads as the ground.
          ground_run = false;
        }
        reach = std::max(reach, r);
      }
      spot_covered = spot_covered || reach >= r_spot;
      // ... and the footprint itself must not be terrain closed to rolling: a rock between the
      // two sonars reads as floor, and from the passage's middle the rings never saw it near.
      if (layer_) {
        const Vec2 c = odom.position.head<2>();
        const double r = setup_.astar.clearance_m + res;
        for (int k = 0; k <= 8 && ground_run; ++k) {
          const double a = k * std::numbers::pi / 4.0;
          const Traversability tr =
              layer_->atPoint(k == 8 ? c : Vec2(c + r * Vec2(std::cos(a), std::sin(a))));
          ground_run = tr != Traversability::Untraversable;
          footprint_seen = footprint_seen && tr != Traversability::Unknown;
        }
      }
    }
    if (ground_run) {
      next_mode = MobilityMode::Ground;
    }
  }

  auto wp = nextWaypoint(path, setup_.waypoint_lookahead_m);
  if (!wp) {
    return;
  }
  bool vertical = false;
  // The roll / fly policy: a landing the hysteresis holds back (dwell, budget) is no landing, fly
  // on. Flying at the passage's middle, the +-15 deg rings see the ground no nearer than 4-6 m
  // and too sparsely for the terrain analysis: a rock beside or under the landing spot (between
  // the two sonars) goes unseen. Land only on ground the terrain layer knows or the last
  // seconds' returns cover; else come down first (in place) to the approach height and fly on
  // along the path there, where the rings see the ground 2 m ahead.
  const ModeDecision decision =
      roll_fly_.decide(RollFlyEvidence{.current = current,
                                       .switch_wanted = next_mode != current,
                                       .landing_spot_seen = footprint_seen || spot_covered},
                       t);
  if (decision.held) {
    ++stats_.held_switches;
  }
  next_mode = decision.mode;
  const bool pre_landing = decision.approach_landing;
  if (next_mode == MobilityMode::Aerial) {
    // The primitives climb or sink at most 15 deg; the 26-connected path may rise at 45 deg and
    // straight up a shaft. A height change the primitives cannot make by the waypoint is flown
    // first, in place (a fly to straight up or down, which update() commands directly).
    double path_top = odom.position.z();
    double path_bottom = odom.position.z();
    for (std::size_t i = 1; i < path.path.size() && arc[i - 1] <= setup_.takeoff_lookahead_m; ++i) {
      path_top = std::max(path_top, path.path[i].position.z() + kAirClearance);
      if (arc[i] <= setup_.waypoint_lookahead_m) {
        // Not the node's own z: air nodes cost the same at any height and hug the floor; the
        // vehicle flies at the clearance sensors' height wherever the column allows it.
        path_bottom = std::min(path_bottom, pre_landing ? path.path[i].position.z()
                                                        : flyingZ(odom, clearance, path.path[i]));
      }
    }
    const double approach_z =
        pre_landing && clearance.bottom_m
            ? odom.position.z() - *clearance.bottom_m + kLandingApproachHeightM
            : -std::numeric_limits<double>::infinity();
    if (pre_landing && odom.position.z() > approach_z + setup_.services.fly_to_tolerance_m) {
      path_bottom = std::min(path_bottom, approach_z);
    }
    const double horizontal = (wp->position - odom.position).head<2>().norm();
    const double reachable = std::tan(kPrimitiveElevation) * horizontal + 0.5 * res;
    double z_target = wp->position.z();
    if (path_top - odom.position.z() > reachable) {
      z_target = path_top;
    } else if (odom.position.z() - path_bottom > reachable) {
      z_target = path_bottom;
    }
    if (std::abs(z_target - wp->position.z()) > 1e-9) {
      // Straight up or down only as far as the column around the vehicle is free (the shaft may
      // start a little ahead, under the tunnel's ceiling). The column is the A* clearance plus a
      // cell wide, as the margin below: the body (0.25 m) reaches past the 0.2 m clearance, and
      // with only the clearance a climb 0.16 m inside a shaft's rim met the rim.
      const double margin = setup_.astar.clearance_m + res;
      const Index3 c0 = grid_.cellOf(odom.position);
      const int r = static_cast<int>(std::ceil(margin / res));
      const int dir = z_target > odom.position.z() ? 1 : -1;
      const int steps = static_cast<int>(std::ceil(std::abs(z_target - odom.position.z()) / res));
      for (int k = 1; k <= steps + r; ++k) {
        bool blocked = false;
        for (int i = -r; i <= r && !blocked; ++i) {
          for (int j = -r; j <= r && !blocked; ++j) {
            blocked =
                grid_.at(Index3(c0.x() + i, c0.y() + j, c0.z() + dir * k)) == Occupancy::Occupied;
          }
        }
        if (blocked) {
          const double limit = grid_.center(Index3(c0.x(), c0.y(), c0.z() + dir * k)).z() -
                               dir * (0.5 * res + margin);
          z_target = dir > 0 ? std::min(z_target, limit) : std::max(z_target, limit);
          break;
        }
      }
      // The ceiling straight above is outside the rings' +-15 deg: the top clearance sensor
      // bounds a climb the map cannot.
      if (dir > 0 && clearance.top_m) {
        z_target = std::min(z_target, odom.position.z() + *clearance.top_m - margin);
      }
      // A descent stops above the highest return of the last seconds around the body (a block
      // beside the vehicle, below the rings and outside the height sensor's cone).
      if (dir < 0) {
        if (const auto top =
                highestNearReturn(odom.position.head<2>(), margin, odom.position.z())) {
          z_target = std::max(z_target, *top + margin);
        }
      }
      // A climb or descent shorter than the fly-to tolerance would complete at once and be
      // planned again from the same spot (under a ceiling, before a shaft): fly on towards the
      // waypoint at this height instead, until the column above or below is free.
      const double min_move = std::max(0.5 * res, setup_.services.fly_to_tolerance_m);
      if (std::abs(z_target - odom.position.z()) > min_move) {
        wp->position = Vec3(odom.position.x(), odom.position.y(), z_target);
        vertical = true;
      } else {
        wp->position.z() = std::clamp(wp->position.z(), odom.position.z() - reachable,
                                      odom.position.z() + reachable);
      }
    }
    if (!vertical) {
      *wp = horizontalWaypoint(path.path, setup_.waypoint_lookahead_m);
      if (pre_landing) {
        const double h = (wp->position - odom.position).head<2>().norm();
        const double dz = std::tan(kPrimitiveElevation) * h + 0.5 * res;
        wp->position.z() = std::clamp(std::max(wp->position.z(), approach_z),
                                      odom.position.z() - dz, odom.position.z() + dz);
      } else {
        wp->position.z() = flyingZ(odom, clearance, *wp);
      }
    }
  }
  const HybridPlan plan = client_.plan(Waypoint{odom.position, current},
                                       Waypoint{wp->position, next_mode}, clearance, bottom_cloud);
  if (plan.status == HybridStatus::Stuck) {
    setStuck(t, "hybrid client: " + plan.reason);
    return;
  }
  stuck_since_.reset();
  queue_.assign(plan.requests.begin(), plan.requests.end());
  vertical_fly_to_ = vertical;
  const MobilityServiceMode first_mode = queue_.empty() ? services_.mode() : queue_.front().mode;
  if (first_mode == MobilityServiceMode::TakeOff || first_mode == MobilityServiceMode::Land) {
    const MobilityMode to =
        first_mode == MobilityServiceMode::TakeOff ? MobilityMode::Aerial : MobilityMode::Ground;
    const SwitchAdmission admission = roll_fly_.admit(current, to, t);
    if (admission.action != SwitchAdmission::Action::Proceed) {
      ++stats_.held_switches;
      queue_.clear();
      vertical_fly_to_ = false;
      if (admission.action == SwitchAdmission::Action::FlyOn) {
        // Flying on is always safe: towards the waypoint at the flying height.
        const PathNode at{wp->position, MobilityMode::Aerial, grid_.cellOf(wp->position)};
        queue_.push_back(ServiceRequest::flyTo(
            Vec3(wp->position.x(), wp->position.y(), flyingZ(odom, clearance, at)),
            ZFrame::Odometry));
      } else {
        // Rolling on towards what made the planner want to fly (a ledge) is not: stop.
        queue_.push_back(ServiceRequest::idle());
        if (!admission.stuck_reason.empty()) {
          setStuck(t, admission.stuck_reason);
        }
      }
    }
  }
  if (!queue_.empty()) {
    const ServiceRequest first = queue_.front();
    queue_.pop_front();
    send(first, t);
  }
}

MissionCommand HybridMission::update(const std::optional<State>& odom, const Clearance& clearance,
                                     PlannerStatus planner_status, double t,
                                     std::span<const Vec3f> bottom_cloud) {
  MissionCommand cmd;
  if (!odom) {
    cmd.direct.mobility_mode = MobilityMode::Ground;
    cmd.direct.xy_control = ControlMode::Velocity;
    cmd.direct.z_control = ControlMode::Velocity;
    cmd.direct.xy_frame = Frame::GravityAlignedBody;
    return cmd;
  }
  roll_fly_.observe(mobilityModeOf(services_.mode()), (goal_odom_ - odom->position).norm());
  last_position_ = odom->position;
  ServiceOutput out = services_.update(*odom, clearance, planner_status, t);
  const bool completed = out.event != ServiceEvent::None;
  if ((out.event == ServiceEvent::TakeOffComplete || out.event == ServiceEvent::Landed) &&
      !queue_.empty()) {
    const ServiceRequest next = queue_.front();
    queue_.pop_front();
    send(next, t);
    out = services_.update(*odom, clearance, planner_status, t);
  }
  const MobilityServiceMode mode = services_.mode();
  if (follow_walls_ && !isTransition(mode) && mobilityModeOf(mode) == MobilityMode::Ground) {
    queue_.clear();
    vertical_fly_to_ = false;
    if (mode != MobilityServiceMode::DriveForward) {
      send(ServiceRequest::driveForward(), t);
    }
    cmd.use_planner = true;
    cmd.goal = Goal::wallFollowing();
    cmd.mode = MobilityMode::Ground;
    return cmd;
  }
  const bool planner_stuck = planner_status == PlannerStatus::Stuck && usesPlanner(mode);
  if (!isTransition(mode) && (t + 1e-9 >= next_replan_t_ || completed || planner_stuck)) {
    replan(*odom, clearance, t, bottom_cloud);
    out = services_.update(*odom, clearance, planner_status, t);
  }

  cmd.mode = out.mobility_mode;
  const ServiceRequest& active = services_.activeRequest();
  const bool vertical_fly_to =
      vertical_fly_to_ && services_.mode() == MobilityServiceMode::FlyTo &&
      (active.target.head<2>() - odom->position.head<2>()).norm() < kInPlaceRadius;
  if (usesPlanner(services_.mode()) && !vertical_fly_to) {
    cmd.use_planner = true;
    cmd.goal = out.goal;
    return cmd;
  }
  // Idle / Hover / Take off / Land: the mode's goal is a setpoint in place.
  PositionTarget& d = cmd.direct;
  d.stamp = t;
  d.mobility_mode = out.mobility_mode;
  d.xy_frame = Frame::Odometry;
  d.xy_control = ControlMode::Position;
  d.position = out.goal.frame == Frame::Odometry ? out.goal.position : odom->position;
  d.yaw = out.yaw_rad.value_or(odom->yaw);
  d.z_frame = ZFrame::Odometry;
  if (out.z.control == ControlMode::Velocity) {
    d.z_control = ControlMode::Velocity;
    d.velocity.z() = out.z.velocity_mps;
    d.position.z() = odom->position.z();
  } else {
    d.z_control = ControlMode::Position;
    d.position.z() = zInOdometry(out.z, odom->position.z(), clearance);
  }
  return cmd;
}

}  // namespace burrow::mission
