#include "burrow/scenario/runner.hpp"

#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <numbers>
#include <random>
#include <thread>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"
#include "burrow/mission/hybrid_mission.hpp"
#include "burrow/scenario/trace.hpp"
#include "burrow/sim/free_space.hpp"
#include "burrow/sim/world.hpp"
#include "explore_run.hpp"
#include "run_estimator.hpp"
#include "run_vehicle.hpp"

namespace burrow::scenario {
namespace {

constexpr int kFanRays = 48;
constexpr double kSonarLift = 0.05;  // [m]
// A flying vehicle uses the rolling collision volume until its sphere clears the rollable
// ground around it by this much [m] (sphereClearHeight).
constexpr double kGroundEffectBand = 0.05;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A wheel's ground probe looks this far below the ground under the body centre [m]: lower
// ground under a wheel is the edge of a drop, which the centre's column judges.
constexpr double kWheelProbeBelow = 0.3;

/// Maps a target computed in the odometry frame into the world frame the vehicle model reads.
PositionTarget toWorld(const PositionTarget& t, const Transform3& T_world_odom, double yaw_offset) {
  PositionTarget w = t;
  const double dz = T_world_odom.translation().z();
  if (t.xy_frame == Frame::Odometry) {
    const Vec3 p = T_world_odom * t.position;
    w.position.x() = p.x();
    w.position.y() = p.y();
    const Vec3 v = T_world_odom.linear() * t.velocity;
    w.velocity.x() = v.x();
    w.velocity.y() = v.y();
    w.yaw = wrapAngle(t.yaw - yaw_offset);
  }
  if (t.z_frame == ZFrame::Odometry && t.z_control == ControlMode::Position) {
    w.position.z() = t.position.z() + dz;
  }
  return w;
}

/// The hold target: zero velocity in the body frame.
PositionTarget holdTarget(MobilityMode mode) {
  PositionTarget t;
  t.mobility_mode = mode;
  t.xy_control = ControlMode::Velocity;
  t.z_control = ControlMode::Velocity;
  t.xy_frame = Frame::GravityAlignedBody;
  return t;
}

}  // namespace

struct EnvironmentRun::Impl {
  Impl(const PreparedRun& r, const SimOptions& o)
      : run(r),
        options((o.validate(), o)),
        spec(*r.spec),
        env(*r.environment),
        world(env.mesh, sim::WorldOptions{.robust_traversal = options.robust_ray_casting}),
        lidar(spec.lidar),
        vehicle(spec.vehicle, world),
        odometry(odometryParams(spec, r.seed)),
        energy(spec.vehicle.energy),
        rng(r.seed),
        height_rng(deriveSeed(r.seed, "height")) {
    spec.vehicle.body.validate("vehicle.body");
    if (options.record_replay) {
      replay = std::make_unique<ReplayRecorder>();
    }
    PlannerSetup setup = spec.planner;
    if (setup.local_planner.cloud.crop_boxes_body.empty()) {
      for (const auto& [lo, hi] :
           spec.vehicle.body.wheelCropBoxes(spec.vehicle.wheel_crop_margin_m)) {
        setup.local_planner.cloud.crop_boxes_body.push_back(Box{lo, hi});
      }
    }
    // BEGIN planner follows the body (issue 15): unset buffers derive from vehicle.body.radius_m.
    setup.planner.motion_primitives.cost.body_radius_m = spec.vehicle.body.radius_m;
    // END planner follows the body.
    T_body_sensor = setup.local_planner.cloud.T_body_sensor;
    planner = std::make_unique<LocalPlanner>(setup.local_planner, makePlanner(setup.planner));
    const MobilityMode initial =
        r.mode == RunMode::Aerial ? MobilityMode::Aerial : MobilityMode::Ground;
    planner->setMobilityMode(initial);
    const std::optional<Vec3> point_goal = spec.goal_point ? spec.goal_point : env.goal_point;
    planner->setGoal(point_goal ? Goal::inOdometry(*point_goal) : Goal::wallFollowing());
    if (!(spec.vehicle.climbable_step_m >= 0.0 &&
          spec.vehicle.climbable_step_m < 2.0 * spec.vehicle.body.half_height_m)) {
      throw ConfigError("vehicle.climbable_step_m must be in [0, 2 * body.half_height_m) (got " +
                        std::to_string(spec.vehicle.climbable_step_m) + ")");
    }

    sphere_clear_height = sphereClearHeight() + kGroundEffectBand;
    dt = options.dt_s;
    steps_per_scan = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::llround(1.0 / (spec.lidar.rate_hz * dt))));
    odometry_period = 1.0 / spec.odometry.rate_hz;
    for (int i = 0; i < kFanRays; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kFanRays;
      fan_dirs.emplace_back(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.0F);
    }
    fan_ranges.resize(fan_dirs.size());
    low_fan_dirs = fan_dirs;
    rolled_fan_dirs = fan_dirs;

    // The start's own column gives its ground and ceiling (multi-level meshes, overhangs); it
    // must be in the free space the mesh encloses, with a floor below (sim/free_space.hpp).
    // Mesh files are tested by ray parity (winding ignored); generated meshes face the free
    // space by construction and stand in a closed box, which only the facing test sees through.
    free_space_test = spec.source.kind == EnvironmentSource::Kind::Meshes
                          ? sim::FreeSpaceTest::Parity
                          : sim::FreeSpaceTest::Facing;
    if (const auto problem = sim::startProblem(world, env.start_position, free_space_test)) {
      throw ConfigError(spec.origin + ": environments[" + spec.name + "]: start: " + *problem);
    }
    State start;
    start.position = env.start_position;
    start.yaw = env.start_yaw_rad;
    ground_z = *sim::surfaceBelow(world, env.start_position, kInf);
    if (r.mode != RunMode::Aerial) {
      start.position.z() = ground_z + spec.vehicle.kinematics.wheel_radius_m;
    } else if (!spec.start_position) {
      // The middle of the local headroom (multi-level environments: not of the highest ceiling).
      const double ceiling = std::min(
          sim::surfaceAbove(world, env.start_position, kInf).value_or(kInf), env.ceiling_height_m);
      start.position.z() = ground_z + 0.5 * (ceiling - ground_z);
    }
    vehicle.reset(start, initial);
    if (spec.estimation.source == EstimationSource::Ekf) {
      estimator = std::make_unique<detail::RunEstimator>(spec.estimation, spec.odometry, r.seed,
                                                         spec.vehicle.model);
    }
    updateColumn();
    target = holdTarget(initial);
    if (spec.navigator.enabled && r.mode == RunMode::Ground && point_goal && !spec.explore) {
      navigator = std::make_unique<navigation::PointGoalNavigator>(
          spec.navigator.params, odometry.odomFromWorld() * *point_goal);
    }
    if (r.mode == RunMode::Hybrid) {
      const Eigen::AlignedBox3f box = env.mesh.bounds();
      Vec3 goal_world;
      if (spec.explore) {  // the explorer sets the goal each cycle; until then the base
        goal_world = spec.explore->base.value_or(start.position);
      } else if (spec.goal_point) {
        goal_world = *spec.goal_point;
      } else {
        // The mid-level planner needs a point: the centre of the success region, at rolling
        // height above the ground there (or the middle of its z range when it has one).
        const Vec2 c = 0.5 * (env.success.min + env.success.max);
        const double z_top = env.success.z_max.value_or(env.ceiling_height_m);
        const double g = sim::highestFloorBelow(world, c, z_top, free_space_test).value_or(0.0);
        double z = g + spec.vehicle.kinematics.wheel_radius_m + 0.1;
        if (env.success.z_min && env.success.z_max) {
          z = 0.5 * (*env.success.z_min + *env.success.z_max);
        } else if (env.success.z_min) {
          z = std::max(z, *env.success.z_min + 0.1);
        }
        goal_world = Vec3(c.x(), c.y(), z);
      }
      mission = std::make_unique<mission::HybridMission>(
          spec.hybrid, odometry.odomFromWorld() * goal_world, static_cast<double>(box.min().z()),
          static_cast<double>(box.max().z()));
    }

    if (spec.explore) {  // BEGIN explore (issue 19): docs/scenarios.md "Exploration runs"
      explore = std::make_unique<detail::ExploreRun>(
          *spec.explore, r.mode, odometry.odomFromWorld() * spec.explore->base.value_or(start.position),
          spec.vehicle.energy,
          spec.source.generator ? tunnelNetworkParamsOf(*spec.source.generator) : std::nullopt,
          odometry.odomFromWorld());
    }  // END explore
    result.id = r.id;
    result.name = spec.name;
    result.mode = r.mode;
    result.planner = setup.planner.kind;
    result.expected = r.expected;
    result.status = Status::InProgress;
    result.min_clearance_m = kInf;
    result.environment = r.environment;
    if (env.shortest_path_m) {
      result.optimal_path_m = env.shortest_path_m;
      result.optimal_time_s =
          *env.shortest_path_m / spec.planner.planner.motion_primitives.ground.speed_mps;
    }
    sample(true);
  }

  static sim::OdometryNoiseParams odometryParams(const ScenarioEnvironment& spec,
                                                 std::uint64_t seed) {
    sim::OdometryNoiseParams p = spec.odometry;
    p.seed = deriveSeed(seed, "odometry");
    return p;
  }

  [[nodiscard]] double now() const { return static_cast<double>(step_index) * dt; }

  void sample(bool force) {
    const double t = vehicle.state().stamp;
    if (!force && t + 1e-9 < next_sample_t) {
      return;
    }
    next_sample_t = t + options.trajectory_sample_s;
    result.trajectory.push_back({t, vehicle.state().position, vehicle.state().yaw, vehicle.mode(),
                                 planner->result().status});
  }

  /// `estimation: ekf`: the IMU and encoders since the last step and the VIO into the filter;
  /// the planner, the navigator and the mission get only its estimate, at the odometry rate.
  void feedEstimate() {
    const State& truth = vehicle.state();
    estimator->advance(truth, vehicle.mode() == MobilityMode::Ground);
    if (auto m = odometry.measure(truth)) {
      const estimation::UpdateResult u = estimator->onVio(*m);
      if (u == estimation::UpdateResult::Accepted || u == estimation::UpdateResult::Initialised) {
        // The filter follows the VIO's frame while it accepts its poses; a gated jump leaves it
        // in the frame before the jump, a reset takes it into the new one.
        T_world_estimate = odometry.odomFromWorld().inverse();
        estimate_yaw_offset = odometry.yawOffset();
      }
    }
    if (!estimator->initialised() || truth.stamp - last_fed < odometry_period - 1e-9) {
      return;
    }
    const bool body_frame = spec.planner.local_planner.planning_frame == Frame::GravityAlignedBody;
    const bool lost = estimator->localisationLost();
    if (lost && !body_frame) {
      return;  // no pose to plan with in the odometry frame, as without the filter
    }
    State s = estimator->state();
    s.stamp = truth.stamp;
    estimator->recordError(truth, T_world_estimate);
    planner->onState(s);
    if (observer != nullptr) {
      observer->onOdometry(s.stamp, s);
    }
    last_fed = truth.stamp;
    if (lost) {
      return;  // body frame: attitude and velocity serve; the position is not trusted
    }
    if (navigator) {
      navigator->onState(s);
    }
    last_odom = s;
    if (mission) {
      mission->onOdometry(s);
    }
  }

  [[nodiscard]] bool localisationLost(double t) const {
    return estimator ? estimator->localisationLost() : odometry.localisationLost(t);
  }

  /// The frame of the planner's targets as (T_world_frame, its yaw offset): the VIO's odometry
  /// frame; with the estimator the frame the filter is in (the VIO's at its last accepted pose),
  /// and with the dynamic model the frame in which the estimate is the truth, so that the
  /// controllers' position and yaw loops act on the command's difference to the estimate.
  [[nodiscard]] std::pair<Transform3, double> commandFrame() const {
    if (estimator && spec.vehicle.model != VehicleModelKind::Dynamic) {
      return {T_world_estimate, estimate_yaw_offset};
    }
    if (estimator && estimator->initialised()) {
      const State e = estimator->state();
      const State& t = vehicle.state();
      const Transform3 T =
          makeYawTransform(t.yaw, t.position) * makeYawTransform(e.yaw, e.position).inverse();
      return {T, angleDifference(e.yaw, t.yaw)};
    }
    return {odometry.odomFromWorld().inverse(), odometry.yawOffset()};
  }

  void feedOdometry() {
    if (estimator) {
      feedEstimate();
      return;
    }
    const State& truth = vehicle.state();
    if (auto m = odometry.measure(truth)) {
      planner->onState(*m);
      if (navigator) {
        navigator->onState(*m);
      }
      last_odom = *m;
      if (mission) {
        mission->onOdometry(*m);
      }
      if (observer != nullptr) {
        observer->onOdometry(m->stamp, *m);
      }
      yaw_estimate = m->yaw;
      last_fed = m->stamp;
      return;
    }
    // Without localisation the IMU and encoders still give attitude, yaw rate and body velocity:
    // enough for planning in the gravity-aligned body frame (thesis ch. 7).
    const bool body_frame = spec.planner.local_planner.planning_frame == Frame::GravityAlignedBody;
    if (!body_frame || !odometry.localisationLost(truth.stamp) ||
        truth.stamp - last_fed < odometry_period - 1e-9) {
      return;
    }
    const sim::InertialMeasurement im = odometry.measureInertial(truth);
    yaw_estimate = wrapAngle(yaw_estimate + im.yaw_rate * (truth.stamp - last_fed));
    State s;
    s.stamp = truth.stamp;
    s.position = last_odom ? last_odom->position : Vec3::Zero();
    const Mat3 R = makeYawTransform(yaw_estimate, Vec3::Zero()).linear();
    s.velocity = R * im.velocity_body;
    s.acceleration = R * im.acceleration_body;
    s.roll = im.roll;
    s.pitch = im.pitch;
    s.yaw = yaw_estimate;
    s.yaw_rate = im.yaw_rate;
    planner->onState(s);
    if (observer != nullptr) {
      observer->onOdometry(s.stamp, s);
    }
    last_fed = truth.stamp;
  }

  void planCycle() {
    const State& truth = vehicle.state();
    const Transform3 T_world_body = truth.odomFromBody();
    const auto& body = spec.vehicle.body;
    const auto sonars = body.sonarPositions();
    Clearance c;
    // The sonars sit kSonarLift above the bottom of the wheels, so they still read the floor
    // when the wheels rest on it (a ray starting on the surface misses it).
    const Vec3 lift(0.0, 0.0, kSonarLift);
    c.bottom_m = sim::sonarBottomClearance(
        world, T_world_body * (sonars[0] + lift), T_world_body * (sonars[1] + lift),
        body.wheel_radius_m - kSonarLift, options.clearance_sensor_range_m);
    c.top_m = sim::topClearance(world, truth.position, options.clearance_sensor_range_m);
    top_clearance = c.top_m;
    bottom_clearance = c.bottom_m;
    // Range sensors report single precision (sensor_msgs/Range): the planner gets what a recorded
    // bag replays, so a replay reproduces its decisions (the clearance planes use the values).
    const auto single = [](const std::optional<double>& v) {
      return v ? std::optional<double>(static_cast<double>(static_cast<float>(*v))) : v;
    };
    c.bottom_m = single(c.bottom_m);
    c.top_m = single(c.top_m);
    planner->setClearance(c);
    lidar.scan(world, T_world_body * T_body_sensor, truth.stamp, env.dust, rng, scan_cloud);
    const PointCloud& cloud = scan_cloud;
    std::optional<detail::ExploreCommand> xc;
    if (explore) {  // BEGIN explore: the explorer's goal to the hybrid mission or the planner
      const auto late = [&](const std::optional<double>& since) {
        return since && truth.stamp - *since >= spec.explore->stuck_s;
      };
      xc = explore->cycle({truth.stamp, last_odom, cloud, T_body_sensor, vehicle.mode(),
                           localisationLost(truth.stamp),
                           late(stuck_since) || late(mission_stuck_since), result.energy_j,
                           truth.velocity.norm()});
      if (mission) {
        mission->setFollowWalls(xc->follow_walls && !xc->hold);
      }
      if (mission && xc->mission_goal_odom) {
        mission->setGoal(*xc->mission_goal_odom);
      } else if (!mission && !xc->hold) {
        planner->setGoal(xc->goal);
      }
    }  // END explore
    std::optional<mission::MissionCommand> cmd;
    if (mission) {
      const PointCloud bottom = sim::heightCloud(world, T_world_body, false, {}, height_rng);
      bottom_points.clear();
      for (const auto& p : bottom.points) {
        bottom_points.push_back(p.xyz());
      }
      if (last_odom) {
        mission->onBottomCloud(bottom_points, last_odom->odomFromBody());
        // Rolling, the wheels feel the ground under the body: evidence the LIDAR (0.5 m minimum
        // range, +-15 deg rings) never gives about the floor right under the vehicle.
        std::optional<double> contact_z;
        if (vehicle.mode() == MobilityMode::Ground) {
          contact_z = last_odom->position.z() - spec.vehicle.kinematics.wheel_radius_m;
        }
        mission->onScan(cloud, last_odom->odomFromBody() * T_body_sensor, truth.stamp, contact_z);
      }
      cmd = mission->update(last_odom, c, planner->result().status, truth.stamp, bottom_points);
      if (cmd->use_planner) {
        planner->setGoal(cmd->goal);
        planner->setMobilityMode(cmd->mode);
      }
    }
    if (navigator && last_odom) {
      // Rolling: the floor is a wheel radius under the body origin.
      const double floor_z = last_odom->position.z() - spec.vehicle.kinematics.wheel_radius_m;
      navigator->onScan(cloud, last_odom->odomFromBody() * T_body_sensor, floor_z, truth.stamp);
      planner->setGoal(navigator->update(*last_odom, floor_z, truth.stamp));
    }
    const PlanResult& plan =
        (!cmd || cmd->use_planner) ? planner->onCloud(cloud) : planner->result();
    ++result.planner_cycles;
    switch (cmd && !cmd->use_planner ? PlannerStatus::Running : plan.status) {
      case PlannerStatus::Running:
        stuck_since.reset();
        break;
      case PlannerStatus::Stuck:
        ++result.stuck_cycles;
        if (!stuck_since) {
          stuck_since = truth.stamp;
          stuck_reason = plan.reason;
        }
        break;
      case PlannerStatus::Waiting:
        ++result.waiting_cycles;
        break;
    }
    const auto [T_world_odom, yaw_offset] = commandFrame();
    planner_drives = !cmd || cmd->use_planner;
    if (cmd && !cmd->use_planner) {
      target = toWorld(cmd->direct, T_world_odom, yaw_offset);
    } else {
      target = toWorld(planner->command(truth.stamp), T_world_odom, yaw_offset);
    }
    target.mobility_mode = cmd ? cmd->mode : vehicle.mode();
    if (xc && xc->hold) {  // explore: Start, Land, Finished hold the vehicle
      target = holdTarget(vehicle.mode());
      planner_drives = false;
    }
    if (mission) {
      const auto& st = mission->stats();
      result.take_offs = st.take_offs;
      result.landings = st.landings;
      result.replans = st.replans;
      if (const auto& since = mission->stuckSince()) {
        if (!mission_stuck_since) {
          mission_stuck_since = since;
        }
      } else {
        mission_stuck_since.reset();
      }
    }
    if (observer != nullptr || replay) {
      const bool direct = cmd && !cmd->use_planner;
      PositionTarget command = direct ? cmd->direct : plan.target;
      command.mobility_mode = target.mobility_mode;
      const CycleView view{
          .t = truth.stamp,
          .truth = truth,
          .odometry = last_odom,
          .localisation_lost = localisationLost(truth.stamp),
          .cloud = cloud,
          .T_body_sensor = T_body_sensor,
          .clearance = c,
          .plan = plan,
          .target_world = target,
          .mode = vehicle.mode(),
          .planner_goal = planner->goal(),
          .planner_mode = planner->mobilityMode(),
          .planner_ran = !direct,
          .command = command,
          .service_mode =
              mission ? std::optional<MobilityServiceMode>(mission->serviceMode()) : std::nullopt,
          .mission_stuck_reason = mission && mission->stuckSince()
                                      ? std::string_view(mission->stuckReason())
                                      : std::string_view(),
          .processed = &planner->processedCloud()};
      if (replay) {
        replay->onCycle(view);
      }
      if (observer != nullptr) {
        observer->onCycle(view);
      }
    }
  }

  /// The ground and roof of the vehicle's column: the nearest surfaces straight below and above
  /// the body origin, whichever way they are wound. Rolling, the origin is lifted to at least
  /// climbable_step_m above the wheels' bottom, so a step the wheels climb is under it, and the
  /// ground is where the wheels rest (wheelContactGround), also flying below the height where the
  /// sphere applies (taking off, landing). Returns false when nothing is below
  /// the body origin (ground_z keeps its last value).
  bool updateColumn() {
    const State& s = vehicle.state();
    Vec3 o = s.position;
    const bool rolling = vehicle.mode() == MobilityMode::Ground;
    if (rolling) {
      o.z() = std::max(o.z(), o.z() - spec.vehicle.kinematics.wheel_radius_m +
                                  spec.vehicle.climbable_step_m + 0.01);
    }
    ceiling_z = sim::surfaceAbove(world, o, kInf).value_or(kInf);
    if (const auto g = sim::surfaceBelow(world, o, kInf)) {
      centre_ground_z = *g;
      // Taking off and landing the wheels are still the ground's reference (the rolling volume
      // applies there): the ground does not jump when the mode does.
      const bool wheels = rolling || s.position.z() - *g < sphere_clear_height;
      axle_cross_slope = 0.0;
      ground_z = wheels ? wheelContactGround(o, *g) : *g;
      return true;
    }
    return false;
  }

  /// Rolling, the body rests on its two wheels (discs in the body's x-z plane at
  /// +-wheel_offset_y_m), not on the point under its centre: each wheel's axle height is the
  /// highest of ground + the disc's height over it along the wheel, and the body sits at the
  /// mean of the two, its collision volume rolled with the axle (axle_cross_slope, rollFans). A
  /// trough narrower than a wheel, or the foot of a wall under one wheel, is bridged as the wheels
  /// do. Returns the ground z that puts the body origin a wheel radius above it. Probes that find
  /// no ground within reach of `centre_ground` (inside rock, past a drop) are skipped; a wheel with
  /// none keeps the centre's ground.
  double wheelContactGround(const Vec3& origin, double centre_ground) {
    const double R = spec.vehicle.kinematics.wheel_radius_m;
    const double y = spec.vehicle.body.wheel_offset_y_m;
    const double yaw = vehicle.state().yaw;
    const Vec3 fwd(std::cos(yaw), std::sin(yaw), 0.0);
    const Vec3 left(-fwd.y(), fwd.x(), 0.0);
    constexpr std::array<double, 3> kAlong{-0.6, 0.0, 0.6};  // of the wheel radius
    const double reach = origin.z() - centre_ground + kWheelProbeBelow;
    double sum = 0.0;
    double left_axle = 0.0;
    for (const double side : {1.0, -1.0}) {
      double axle = centre_ground + R;
      bool found = false;
      for (const double a : kAlong) {
        const Vec3 q = origin + side * y * left + a * R * fwd;
        const auto g = sim::surfaceBelow(world, q, reach);
        if (!g) {
          continue;
        }
        const double z = *g + R * std::sqrt(1.0 - a * a);
        axle = found ? std::max(axle, z) : z;
        found = true;
      }
      sum += axle;
      if (side > 0.0) {
        left_axle = axle;
      } else {
        axle_cross_slope = (left_axle - axle) / (2.0 * y);
      }
    }
    return 0.5 * sum - R;
  }

  /// Height above the ground under the body at which the collision sphere clears every ground the
  /// wheels roll on around it (a climbable step plus the steepest rollable slope out to the
  /// radius, as the lowest fan of the rolling volume allows) [m]. Taking off or landing below
  /// it, the rolling volume applies: lifting straight up from a place the wheels stood cannot
  /// touch the ground under the body's edge, which the sphere's lower cap would.
  [[nodiscard]] double sphereClearHeight() const {
    const double r = spec.vehicle.body.radius_m;
    const double step = spec.vehicle.climbable_step_m;
    const double slope = std::tan(deg2rad(sim::kMaxRollableSlopeDeg));
    double h = r;
    constexpr int kSamples = 50;
    for (int i = 0; i <= kSamples; ++i) {
      const double rho = r * i / kSamples;
      h = std::max(h, std::sqrt(r * r - rho * rho) + step + rho * slope);
    }
    return h;
  }

  /// Gap between the collision volume and the environment [m]; negative when overlapping.
  double clearanceGap() {
    gap_fan = nullptr;
    const State& s = vehicle.state();
    const auto& body = spec.vehicle.body;
    const double r = body.radius_m;
    // The roof of the vehicle's own column, and the top of the world.
    const double roof = std::min(ceiling_z, env.ceiling_height_m);
    double gap = roof - (s.position.z() + body.half_height_m);
    const double above_ground = s.position.z() - ground_z;
    // Flying clear of the ground: the sphere. Near the ground (taking off, landing) the wheels
    // may touch the floor, so the rolling volume applies, plus the wheels not sinking in.
    if (vehicle.mode() == MobilityMode::Aerial && above_ground >= sphere_clear_height) {
      gap = std::min(gap, world.distanceToSurface(s.position, r + 2.0) - r);
      return gap;
    }
    if (vehicle.mode() == MobilityMode::Aerial) {
      gap = std::min(gap, above_ground - spec.vehicle.kinematics.wheel_radius_m + 0.01);
    }
    const auto max_range = static_cast<float>(r + 2.0);
    // From the ground under the body centre, or the wheels' where they stand higher (the foot of
    // a wall under one wheel): what rises more than the climbable step above it touches the body.
    const double low_ground = std::max(ground_z, centre_ground_z);
    const double dz_low =
        std::max(-body.half_height_m, low_ground + spec.vehicle.climbable_step_m - s.position.z());
    const auto fan = [&](const Vec3& origin, const std::vector<Vec3f>& dirs, const char* name) {
      world.castRays(origin.cast<float>(), dirs, max_range, fan_ranges);
      for (std::size_t i = 0; i < dirs.size(); ++i) {
        const double g = static_cast<double>(std::min(fan_ranges[i], max_range)) - r;
        if (g < gap) {
          gap = g;
          gap_fan = name;
          gap_hit = origin + static_cast<double>(fan_ranges[i]) * dirs[i].cast<double>();
        }
      }
    };
    rollFans();
    fan(s.position, rolled_fan_dirs, "middle fan");
    fan(s.position + Vec3(0.0, 0.0, body.half_height_m), rolled_fan_dirs, "top fan");
    // The lowest fan follows the ground: a slope the wheels roll up or a bump lower than the
    // climbable step is ground, not a wall (the fan was horizontal, and met a 18 deg slope).
    const Vec3 low = s.position + Vec3(0.0, 0.0, dz_low);
    tiltLowFan(low);
    fan(low, low_fan_dirs, "lowest fan");
    return gap;
  }

  /// Where the rolling volume's fans met the surface in the last clearanceGap(), for the
  /// collision reason: " (lowest fan, 112 deg left of the heading, 0.080 m above the wheels'
  /// ground)"; empty when the roof, the wheels or the flying sphere set the gap.
  [[nodiscard]] std::string gapWhere() const {
    if (gap_fan == nullptr) {
      return {};
    }
    const State& s = vehicle.state();
    const Vec3 d = gap_hit - s.position;
    const double rel =
        rad2deg(std::remainder(std::atan2(d.y(), d.x()) - s.yaw, 2.0 * std::numbers::pi));
    std::array<char, 160> text{};
    std::snprintf(text.data(), text.size(),
                  " (%s, %.0f deg %s of the heading, %.3f m above the wheels' ground)", gap_fan,
                  std::abs(rel), rel >= 0.0 ? "left" : "right", gap_hit.z() - ground_z);
    return text.data();
  }

  /// The rolling volume rolls with its axle: the rays of the fans rise on the side of the higher
  /// wheel and fall on the other by the axle's cross slope (axle_cross_slope) at the body's
  /// radius. The body origin stays on the axle, so the fans keep their origins.
  void rollFans() {
    const double yaw = vehicle.state().yaw;
    const Vec3 left(-std::sin(yaw), std::cos(yaw), 0.0);
    for (std::size_t i = 0; i < fan_dirs.size(); ++i) {
      const Vec3 d = fan_dirs[i].cast<double>();
      rolled_fan_dirs[i] =
          (d + Vec3(0.0, 0.0, d.dot(left) * axle_cross_slope)).normalized().cast<float>();
    }
  }

  /// Tilts each ray of the lowest collision fan (from `low`, climbable_step_m above the ground
  /// under the body) to the ground at the body's radius in its direction, up or down by at most
  /// what the wheels roll over: the steepest rollable slope plus a climbable step on it (a bumpy
  /// slope, a hump the vehicle has just rolled down). The ray stays as the axle rolls it
  /// (rollFans) where that ground is not found within this rise (a wall, a drop) or is no plane
  /// (the ground half way is off the line by more than half the climbable step: a block's edge,
  /// not a slope).
  void tiltLowFan(const Vec3& low) {
    const double r = spec.vehicle.body.radius_m;
    const double step = spec.vehicle.climbable_step_m;
    const double slope_rise = r * std::tan(deg2rad(sim::kMaxRollableSlopeDeg));
    const double rise = slope_rise + step;
    const double ground = low.z() - step;
    const auto groundAt = [&](double distance, const Vec3f& dir) -> std::optional<double> {
      const Vec3 q = low + distance * dir.cast<double>();
      const double reach = slope_rise * distance / r + step;
      return sim::surfaceBelow(world, Vec3(q.x(), q.y(), ground + reach), 2.0 * reach);
    };
    for (std::size_t i = 0; i < fan_dirs.size(); ++i) {
      double dz = static_cast<double>(rolled_fan_dirs[i].z()) /
                  std::max(1e-6, static_cast<double>(rolled_fan_dirs[i].head<2>().norm())) * r;
      if (const auto end = groundAt(r, fan_dirs[i])) {
        const auto mid = groundAt(0.5 * r, fan_dirs[i]);
        if (mid && std::abs(*mid - 0.5 * (ground + *end)) <= 0.5 * step) {
          dz = std::clamp(*end - ground, -rise, rise);
        }
      }
      low_fan_dirs[i] =
          Vec3(fan_dirs[i].x() * r, fan_dirs[i].y() * r, dz).normalized().cast<float>();
    }
  }

  void finish(Status status, std::string reason) {
    result.status = status;
    result.event_time_s = vehicle.state().stamp;
    if (status == Status::Successful && result.optimal_time_s > 0.0) {
      const double t_opt = result.optimal_time_s;
      result.barn_metric = t_opt / std::clamp(result.event_time_s, 2.0 * t_opt, 8.0 * t_opt);
    }
    result.reason = std::move(reason);
    result.event_position = vehicle.state().position;
    if (explore) {
      result.exploration = explore->summary(status, result.energy_j, vehicle.state().stamp);
    }
    if (estimator) {
      result.estimation = estimator->summary();
    }
    sample(true);
    if (replay) {
      result.replay = replay->take();
    }
    if (observer != nullptr) {
      observer->onFinished(result);
    }
  }

  Status step() {
    if (isTerminal(result.status)) {
      return result.status;
    }
    feedOdometry();
    if (step_index % steps_per_scan == 0) {
      planCycle();
    } else if (planner_drives && planner->tracking()) {
      // Between cycles the planner follows its primitive at the simulator's rate.
      const MobilityMode mode = target.mobility_mode;
      const auto [T_world_odom, yaw_offset] = commandFrame();
      target = toWorld(planner->command(vehicle.state().stamp), T_world_odom, yaw_offset);
      target.mobility_mode = mode;
    }
    const Vec3 p_before = vehicle.state().position;
    sim::VehicleInputs inputs;
    // ground_z is the ground under p_before: set at the start and after every step below.
    const double ground_before = ground_z;
    inputs.ground_height_m = ground_z;
    inputs.bottom_clearance_m = bottom_clearance;
    inputs.top_clearance_m = top_clearance;
    vehicle.step(target, inputs, dt);
    ++step_index;

    const State& s = vehicle.state();
    result.distance_m += (s.position - p_before).norm();
    energy.add(vehicle.mode(), s.velocity.head<2>().norm(), s.velocity.z(), dt);
    result.energy_j = energy.joules();
    result.aerial_time_s = energy.secondsIn(MobilityMode::Aerial);
    result.sim_time_s = s.stamp;
    if (estimator) {
      estimator->countLost(dt);
    }

    if (observer != nullptr) {
      observer->onStep(s.stamp, s, vehicle.mode());
    }
    const bool floor_found = updateColumn();
    const double drop = ground_before - ground_z;
    const double gap = clearanceGap();
    result.min_clearance_m = std::min(result.min_clearance_m, gap);
    if (vehicle.mode() == MobilityMode::Ground && !floor_found) {
      finish(Status::Collided, "rolled off the mesh: no surface below the wheels");
    } else if (vehicle.mode() == MobilityMode::Ground && drop > spec.vehicle.climbable_step_m) {
      finish(Status::Collided, "rolled off a drop of " + std::to_string(drop) + " m");
    } else if (gap < 0.0) {
      finish(Status::Collided,
             "collision volume within " + std::to_string(-gap) + " m of a surface" + gapWhere());
    } else if (!explore && env.success.contains(s.position)) {
      finish(Status::Successful, "reached the success region");
    } else if (explore && explore->finished()) {
      finish(explore->status(), explore->reason());
    } else if (stuck_since && s.stamp - *stuck_since >= spec.stuck_time_s) {
      finish(Status::Stuck,
             "planner stuck since t = " + std::to_string(*stuck_since) + " s: " + stuck_reason);
    } else if (mission_stuck_since && s.stamp - *mission_stuck_since >= spec.stuck_time_s) {
      finish(Status::Stuck, "mission stuck since t = " + std::to_string(*mission_stuck_since) +
                                " s: " + mission->stuckReason());
    } else if (s.stamp >= spec.timeout_s - 1e-9) {
      finish(Status::Timeout, "no event within " + std::to_string(spec.timeout_s) + " s");
    } else {
      sample(false);
    }
    return result.status;
  }

  PreparedRun run;
  SimOptions options;
  const ScenarioEnvironment& spec;
  const sim::Environment& env;
  sim::World world;
  sim::Lidar lidar;
  RunVehicle vehicle;  // kinematic or dynamic (vehicle.model)
  sim::OdometrySimulator odometry;
  std::unique_ptr<detail::RunEstimator> estimator;      // `estimation: ekf`
  Transform3 T_world_estimate{Transform3::Identity()};  // the filter's frame (feedEstimate)
  double estimate_yaw_offset{0.0};
  sim::EnergyMeter energy;
  std::unique_ptr<LocalPlanner> planner;
  std::unique_ptr<mission::HybridMission> mission;
  std::unique_ptr<navigation::PointGoalNavigator> navigator;  // ground point-goal runs
  std::unique_ptr<detail::ExploreRun> explore;                // goal `explore` (issue 19)
  std::optional<double> mission_stuck_since;
  std::vector<Vec3f> bottom_points;
  PointCloud scan_cloud;  // the LIDAR's storage, reused scan after scan
  std::mt19937_64 rng;
  std::mt19937_64 height_rng;
  Transform3 T_body_sensor{Transform3::Identity()};
  std::vector<Vec3f> fan_dirs;
  std::vector<Vec3f> low_fan_dirs;  ///< the lowest fan, tilted to the ground (tiltLowFan)
  std::vector<Vec3f> rolled_fan_dirs;  ///< the fans rolled with the axle (rollFans)
  std::vector<float> fan_ranges;
  const char* gap_fan{nullptr};  ///< the fan that set the last clearanceGap(), if one did
  Vec3 gap_hit{Vec3::Zero()};    ///< where its ray met the surface (world) [m]
  double dt{0.01};
  double odometry_period{0.02};
  std::uint64_t steps_per_scan{10};
  std::uint64_t step_index{0};
  double ground_z{0.0};             // the surface below the body: the start's, then updateColumn()
  double ceiling_z{kInf};           // the surface above the body (updateColumn)
  double centre_ground_z{0.0};      // the surface straight below the body origin (updateColumn)
  double axle_cross_slope{0.0};  // (left - right axle height) / wheel track, rolling (updateColumn)
  double sphere_clear_height{0.3};  // flying above this over the ground: the sphere (ctor)
  sim::FreeSpaceTest free_space_test{sim::FreeSpaceTest::Parity};
  std::optional<double> top_clearance;
  std::optional<double> bottom_clearance;
  PositionTarget target;
  bool planner_drives{true};  // the last cycle's target came from the planner, not the mission
  std::optional<double> stuck_since;
  std::string stuck_reason;
  std::optional<State> last_odom;
  double yaw_estimate{0.0};
  double last_fed{-kInf};
  double next_sample_t{0.0};
  RunObserver* observer{nullptr};
  std::unique_ptr<ReplayRecorder> replay;  // SimOptions::record_replay
  RunResult result;
};

EnvironmentRun::EnvironmentRun(const PreparedRun& run, const SimOptions& options) {
  if (run.spec == nullptr || !run.environment) {
    throw ConfigError("EnvironmentRun: run '" + run.id + "' has no environment");
  }
  try {
    impl_ = std::make_unique<Impl>(run, options);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(run.spec->origin + ": environments[" + run.spec->name + "]: " + e.what());
  }
}

EnvironmentRun::~EnvironmentRun() = default;

Status EnvironmentRun::step() { return impl_->step(); }
void EnvironmentRun::setObserver(RunObserver* observer) { impl_->observer = observer; }

namespace {
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

const RunResult& EnvironmentRun::run(const std::atomic<bool>* cancel) {
  const double c0 = threadCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  while (!isTerminal(impl_->step())) {
    if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
      impl_->result.status = Status::Incomplete;
      impl_->result.cancelled = true;
      impl_->result.reason = "cancelled at t = " + std::to_string(time()) + " s";
      break;
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  auto& r = impl_->result;
  r.wall_time_s = std::chrono::duration<double>(t1 - t0).count();
  r.cpu_time_s = threadCpuSeconds() - c0;
  r.real_time_factor = r.wall_time_s > 0.0 ? r.sim_time_s / r.wall_time_s : kInf;
  return r;
}

Status EnvironmentRun::status() const { return impl_->result.status; }
double EnvironmentRun::time() const { return impl_->vehicle.state().stamp; }
const State& EnvironmentRun::truth() const { return impl_->vehicle.state(); }
const RunResult& EnvironmentRun::result() const { return impl_->result; }

RunResult runOne(const PreparedRun& run, const SimOptions& options, RunObserver* observer,
                 const std::atomic<bool>* cancel) {
  if (run.spec != nullptr && !run.spec->enabled) {
    RunResult r;
    r.id = run.id;
    r.name = run.spec->name;
    r.mode = run.mode;
    r.planner = run.spec->planner.planner.kind;
    r.status = Status::NotTesting;
    r.expected = run.expected;
    r.reason = "disabled in the scenario";
    r.environment = run.environment;
    return r;
  }
  EnvironmentRun sim(run, options);
  sim.setObserver(observer);
  return sim.run(cancel);
}

bool SuiteResult::allMet() const {
  return std::all_of(runs.begin(), runs.end(), [](const RunResult& r) { return r.met(); });
}

SuiteResult runSuite(const std::vector<PreparedRun>& runs, const SimOptions& options,
                     const RunSuiteOptions& suite_options) {
  SuiteResult out;
  out.runs.resize(runs.size());
  unsigned jobs =
      suite_options.jobs != 0 ? suite_options.jobs : std::thread::hardware_concurrency();
  jobs = std::clamp<unsigned>(jobs, 1, std::max<unsigned>(1, static_cast<unsigned>(runs.size())));
  out.jobs = jobs;
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      RunResult r;
      try {
        if (suite_options.cancel != nullptr && suite_options.cancel->load()) {
          r.id = runs[i].id;
          r.name = runs[i].spec != nullptr ? runs[i].spec->name : runs[i].id;
          r.mode = runs[i].mode;
          r.expected = runs[i].expected;
          r.status = Status::Incomplete;
          r.cancelled = true;
          r.reason = "not started: cancelled";
          r.environment = runs[i].environment;
        } else {
          std::unique_ptr<RunObserver> observer;
          if (suite_options.make_observer) {
            observer = suite_options.make_observer(runs[i]);
          }
          r = runOne(runs[i], options, observer.get(), suite_options.cancel);
        }
      } catch (const std::exception& e) {
        r.id = runs[i].id;
        r.name = runs[i].spec != nullptr ? runs[i].spec->name : runs[i].id;
        r.mode = runs[i].mode;
        r.expected = runs[i].expected;
        r.status = Status::Incomplete;
        r.reason = e.what();
        r.environment = runs[i].environment;
      }
      std::lock_guard lock(mutex);
      out.runs[i] = std::move(r);
      ++done;
      if (suite_options.on_finished) {
        suite_options.on_finished(out.runs[i], done, runs.size());
      }
    }
  };
  std::vector<std::thread> threads;
  for (unsigned j = 1; j < jobs; ++j) {
    threads.emplace_back(worker);
  }
  worker();
  for (auto& t : threads) {
    t.join();
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace burrow::scenario
