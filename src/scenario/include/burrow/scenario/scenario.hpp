#pragma once
/// @file
/// Typed description of a simulation suite: the multiple-environment unit-test runner of the
/// thesis (§9.3). A Suite lists ScenarioEnvironments; each is run once per mobility mode. The YAML
/// schema that fills these structs lives in burrow::config (scenario_config.hpp) and is documented
/// in docs/scenarios.md. Nothing here reads files except prepareRuns(), which loads meshes.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "burrow/core/modes.hpp"
#include "burrow/core/types.hpp"
#include "burrow/exploration/battery.hpp"
#include "burrow/mission/hybrid_setup.hpp"
#include "burrow/navigation/point_goal_navigator.hpp"
#include "burrow/planning/local_planner.hpp"
#include "burrow/planning/planner_factory.hpp"
#include "burrow/sim/cave.hpp"
#include "burrow/sim/environments.hpp"
#include "burrow/sim/sensors.hpp"
#include "burrow/control/dynamic_vehicle.hpp"
#include "burrow/estimation/ekf.hpp"
#include "burrow/sim/tunnel_network.hpp"
#include "burrow/vehicle/body.hpp"
#include "burrow/vehicle/encoder_simulator.hpp"
#include "burrow/vehicle/energy.hpp"
#include "burrow/vehicle/imu_simulator.hpp"
#include "burrow/vehicle/kinematic_vehicle.hpp"
#include "burrow/vehicle/odometry.hpp"

namespace burrow::scenario {

/// Status of one environment run, exactly the list of thesis §9.3.2 "Environment Management".
/// - NotTesting: disabled in the scenario file (`enabled: false`), never run.
/// - Incomplete: selected but not run (yet), or aborted by an internal error.
/// - InProgress: running; no terminal event so far.
/// - Stuck: the planner reported Stuck (for longer than `stuck_time_s`).
/// - Collided: the vehicle's collision volume touched the environment.
/// - Successful: the body origin entered the success region.
/// - Timeout: `timeout_s` of simulated time passed without another event.
enum class Status : std::uint8_t {
  NotTesting,
  Incomplete,
  InProgress,
  Stuck,
  Collided,
  Successful,
  Timeout
};

/// "not testing", "incomplete", "in progress", "stuck", "collided", "successful", "timeout".
std::string_view toString(Status status);
/// Parses the names of toString(); underscores may replace the spaces ("not_testing").
std::optional<Status> parseStatus(std::string_view text);
/// True for Stuck, Collided, Successful and Timeout.
bool isTerminal(Status status);

/// How a run moves: rolling only, flying only, or hybrid (roll where the ground carries the
/// vehicle, fly where it must: the local map, the hybrid A*, the hybrid client and the mobility
/// services decide; thesis §7.4).
enum class RunMode : std::uint8_t { Ground, Aerial, Hybrid };

/// "ground", "aerial", "hybrid".
std::string_view toString(RunMode mode);
/// Inverse of toString.
std::optional<RunMode> parseRunMode(std::string_view text);
/// Every run mode, in order.
inline constexpr RunMode kRunModes[] = {RunMode::Ground, RunMode::Aerial, RunMode::Hybrid};

/// Member `seed` of the seeded tunnel-network family (sim::tunnelNetworkFamilyParams, issue 19).
struct TunnelNetworkFamilyParams {
  std::uint64_t seed{1};
  /// Never fails (every seed is a member); here for the generators' common interface.
  void validate() const {}
};

/// Parameters of one of the procedural generators of burrow::sim.
using GeneratorParams =
    std::variant<sim::CorridorParams, sim::CornerParams, sim::CurveParams, sim::SinusoidMazeParams,
                 sim::VerticalSinusoidParams, sim::JunctionParams, sim::MultiPathParams,
                 sim::RoughTunnelParams, sim::DustyTunnelParams, sim::BarrierTunnelParams,
                 sim::RockFieldParams, sim::LowCeilingParams, sim::StepParams, sim::RampParams,
                 sim::GravelBumpsParams, sim::VerticalShaftParams, sim::PoleFieldParams,
                 sim::CaveParams, sim::CaveFamilyParams, sim::TunnelNetworkParams,
                 TunnelNetworkFamilyParams>;

/// Generator type names, in the order of GeneratorParams ("corridor", "corner", "curve",
/// "sinusoid_maze", "vertical_sinusoid", "junction", "multi_path", "rough_tunnel", "dusty_tunnel",
/// "barrier_tunnel", "rock_field", "low_ceiling", "step_up_down", "ramp", "gravel_bumps",
/// "vertical_shaft", "pole_field", "cave", "cave_family", "tunnel_network",
/// "tunnel_network_family").
std::vector<std::string> generatorTypeNames();
/// Default parameters of the generator called `type`; nullopt for an unknown name.
std::optional<GeneratorParams> defaultGeneratorParams(std::string_view type);
/// Type name of `params` (one of generatorTypeNames()).
std::string_view generatorTypeName(const GeneratorParams& params);
/// Runs the generator. @throws ConfigError when the parameters are invalid.
sim::Environment generate(const GeneratorParams& params);
/// The parameters of the network a `tunnel_network` / `tunnel_network_family` generator builds
/// (sim::tunnelNetwork of them gives its centre line); nullopt for the other generators.
std::optional<sim::TunnelNetworkParams> tunnelNetworkParamsOf(const GeneratorParams& params);

/// A mesh file placed in the world: v_world = pose * (scale * v_file).
struct MeshSource {
  std::filesystem::path path;               ///< absolute, or relative to the working directory
  double scale{1.0};                        ///< uniform scale (> 0)
  Transform3 pose{Transform3::Identity()};  ///< T_world_file
};

/// Where the geometry of an environment comes from: exactly one of the three.
struct EnvironmentSource {
  enum class Kind : std::uint8_t { Builtin, Generator, Meshes };
  Kind kind{Kind::Builtin};
  std::string builtin;                       ///< Builtin: a name of sim::builtinEnvironmentNames()
  std::optional<GeneratorParams> generator;  ///< Generator: type and parameters
  std::vector<MeshSource> meshes;            ///< Meshes: one or more files, merged
};

/// The local planner configuration of a run (the same content as config::LocalPlannerConfig).
struct PlannerSetup {
  LocalPlannerParams local_planner{};
  PlannerConfig planner{};
};

/// How the simulator moves the vehicle (issue 18).
enum class VehicleModelKind {
  Kinematic,  ///< the appendix's kinematic model (the thesis's reference, the default)
  Dynamic,    ///< controllers + wheeled rigid body (control::DynamicVehicle)
};

/// The simulated vehicle.
struct VehicleSetup {
  /// `vehicle.model`: kinematic (default) or dynamic.
  VehicleModelKind model{VehicleModelKind::Kinematic};
  /// `vehicle.dynamics`: the dynamic model's parameters. The wheel radius and offset come from
  /// kinematics.wheel_radius_m and body.wheel_offset_y_m (one geometry for both models).
  control::DynamicVehicleParams dynamics{};
  /// Collision volume and wheels. The 0.25 m radius fits the 0.8 m corridor.
  sim::VehicleBody body{.radius_m = 0.25};
  sim::KinematicParams kinematics{};
  sim::EnergyParams energy{};
  /// Margin of the wheel crop boxes handed to the cloud filter when the planner's cloud section
  /// lists none [m].
  double wheel_crop_margin_m{0.05};
  /// Rolling, the wheels climb over anything up to this height above the ground under the body
  /// origin: the lowest collision fan of the ground mode sits this high (>= 0, < 2 *
  /// half_height) [m]. Higher steps and rocks touch the body: a collision.
  double climbable_step_m{0.08};
};

/// What the planner and the controllers are given as the vehicle's state (issue 18).
enum class EstimationSource {
  Truth,  ///< the true state through the odometry simulator (noise, drift, dropouts, jumps)
  Ekf,    ///< only the error-state EKF's output, fed by simulated IMU, encoders and that VIO
};
/// "truth", "ekf".
std::string_view toString(EstimationSource source);

/// `estimation` (docs/scenarios.md "State estimation in the loop"): the sensors the runner
/// simulates from the vehicle's true motion and the filter that fuses them. With `Ekf` the VIO is
/// the odometry simulator (`odometry`); the filter's IMU and encoder noise are those of `imu` and
/// `encoders` (a filter tuned to its sensors), its VIO noise the larger of `filter`'s and the
/// odometry simulator's. The seeds of `imu` and `encoders` are derived from the run's seed.
struct EstimationSetup {
  EstimationSource source{EstimationSource::Truth};
  sim::ImuNoiseParams imu{};           ///< 200 Hz by default (the thesis's Pixhawk)
  sim::EncoderNoiseParams encoders{};  ///< 50 Hz, while rolling
  bool use_encoders{true};             ///< fuse the encoders while rolling
  /// The acceleration and yaw rate handed on are low-passed with this time constant [s], >= 0
  /// (0: the last IMU sample's). 0.02 s: one IMU sample's noise (0.28 m/s^2) is cut to 0.1 m/s^2
  /// with a lag of two simulator steps; 0.1 s lags the primitives' start acceleration enough to
  /// cost the default suite 8 runs (docs/evaluation.md "Estimator in the loop").
  double output_time_constant_s{0.02};
  /// Gating, localisation loss, the VIO noise floor. No history for late measurements: the
  /// simulated VIO arrives at its stamp.
  estimation::EkfParams filter{.max_measurement_delay_s = 0.0};

  /// @throws ConfigError naming the field ("estimation.imu.rate_hz must be > 0 ...").
  void validate(std::string_view prefix = "estimation") const;
};

/// Point-goal navigation of ground runs (issue 15, burrow::navigation): the local map and the
/// mid-level A* hand the local planner waypoints towards the point goal instead of the goal
/// itself. Ground runs with a point goal only (the scenario's or the environment's).
struct NavigatorSetup {
  bool enabled{false};
  navigation::PointGoalNavigatorParams params{};
};

/// How an exploration run picks where to go (docs/scenarios.md "Exploration runs").
enum class ExploreStrategy : std::uint8_t {
  FrontierScore,    ///< burrow::exploration: gain - path cost - energy, affordable frontiers
  NearestFrontier,  ///< Yamauchi 1997: the frontier of least path cost, no gain or energy term
  WallFollowing,    ///< the local planner's wall following; home along the trail
};
/// "frontier_score", "nearest_frontier", "wall_following".
std::string_view toString(ExploreStrategy strategy);
/// Inverse of toString.
std::optional<ExploreStrategy> parseExploreStrategy(std::string_view text);

/// The scenario goal `explore` (issue 19): explore from the base and come back before the battery
/// is empty. The runner drives a burrow::exploration::Explorer each planning cycle.
struct ExploreSetup {
  std::optional<Vec3> base;  ///< world frame [m]; empty: the start position
  exploration::BatteryParams battery{};
  ExploreStrategy strategy{ExploreStrategy::FrontierScore};
  /// The local planner's goal is this far along the exploration map's path to the frontier (or
  /// home) [m], > 0.
  double waypoint_lookahead_m{3.0};
  /// Hybrid runs: the hybrid mission's goal is this far along the exploration map's path to the
  /// frontier (or home) [m], > 0; inside the mission's A* grid (16 m around the vehicle), so the
  /// mission follows the map's way instead of heading for a far goal as the crow flies.
  double mission_lookahead_m{6.0};
  /// The mission's time [s] (> 0; empty: none): the run is commanded home (MissionCommand::
  /// ReturnHome) once time + 1.5 x the time home + 20 s reaches it; the time home is the
  /// exploration map's way home at the speed realised so far (at least 0.3 m/s). Below the run's
  /// timeout, it makes a run that cannot see the whole network in time come home.
  std::optional<double> time_limit_s;
  /// Scans go into the exploration map at most this often [s], >= 0 (0: every scan).
  double insert_period_s{0.2};
  /// The planner (or the hybrid mission) reporting stuck this long tells the explorer `stuck`,
  /// which sends it home [s], > 0.
  double stuck_s{5.0};
  /// A frontier goal is abandoned after the vehicle was within 4 m of it this long without it
  /// going away, or after 6 x this pursuing it [s], > 0.
  double goal_timeout_s{10.0};
  /// The explored volume is recorded every this [s] for the report's plot, > 0.
  double volume_sample_s{5.0};
  /// A centre-line sample counts as seen when its exploration-map cell is known; samples are this
  /// far apart [m], > 0.
  double centreline_sample_m{1.0};
  /// @throws ConfigError naming the bad field and its value.
  void validate() const;
};

/// One environment of a suite, run once per mode in `modes`.
struct ScenarioEnvironment {
  std::string name;    ///< unique in the suite
  std::string origin;  ///< "<file>:<line>" of its definition, for messages
  bool enabled{true};  ///< false: reported "not testing"
  EnvironmentSource source;
  std::optional<std::uint64_t> seed;  ///< generator seed; empty: derived from the suite seed

  /// @name Overrides of what the environment itself defines (world frame [m], [rad]).
  ///@{
  std::optional<Vec3> start_position;  ///< body origin; z only matters in aerial mode
  std::optional<double> start_yaw_rad;
  std::optional<sim::Region> success;
  std::optional<double> ceiling_height_m;  ///< floor (z = 0) to ceiling; also a collision bound
  /// Grows the success region by this much on every side in x-y, clipped to the mesh bounds [m]
  /// (>= 0). The built-in regions start 2 m before a closed end, which is where a planner with a
  /// 2 m horizon stops; a margin makes "reached the end of the passage" reachable.
  double success_margin_m{0.0};
  ///@}

  /// Modes to run; empty: ground and aerial, or aerial alone when the environment requires flight.
  std::vector<RunMode> modes;
  /// `modes: applicable`: every mode the generated environment allows (ground unless it requires
  /// flight, aerial unless it requires rolling, hybrid always); `modes` is then ignored.
  bool modes_applicable{false};
  /// Expected status per mode; a mode not listed expects `expected_default`.
  std::map<RunMode, Status> expected;
  Status expected_default{Status::Successful};

  /// Goal in the world frame (= the odometry frame at the start); empty: the environment's own
  /// point goal (sim::Environment::goal_point) if it has one, else wall following.
  std::optional<Vec3> goal_point;
  NavigatorSetup navigator{};  ///< ground runs with a point goal only
  /// Set: the goal is `explore` (goal_point and the success region are then ignored).
  std::optional<ExploreSetup> explore;
  double timeout_s{60.0};    ///< simulated time [s] (> 0)
  double stuck_time_s{0.0};  ///< Stuck when the planner reports stuck for longer than this [s]

  sim::LidarParams lidar{};             ///< VLP-16 by default (28,800 rays, 10 Hz)
  bool dust{true};                      ///< false: the environment's dust volumes are removed
  sim::OdometryNoiseParams odometry{};  ///< noise, drift, dropouts, jumps (its seed is derived)
  PlannerSetup planner{};
  VehicleSetup vehicle{};
  EstimationSetup estimation{};   ///< truth (default) or the EKF in the loop (issue 18)
  mission::HybridSetup hybrid{};  ///< hybrid runs only

  /// Expected status in `mode`.
  [[nodiscard]] Status expectedIn(RunMode mode) const;
};

/// Options of the fixed-step simulation loop.
struct SimOptions {
  double dt_s{0.01};  ///< kinematics step [s] (100 Hz); the clock never reads wall time
  double trajectory_sample_s{0.1};        ///< trajectory recorded for the report every this [s]
  double clearance_sensor_range_m{10.0};  ///< range of the sonars / top ray [m]
  /// Embree's robust traversal for every ray of the run (sim::WorldOptions). Off (default):
  /// scans 8-15 % faster; only rays meeting a shared edge exactly from an origin on its plane
  /// can slip through (a few per million in the built-in environments).
  bool robust_ray_casting{false};
  /// Records every planning cycle for the report's replay (RunResult::replay, docs/report.md):
  /// a few hundred bytes and about 1 % of a cycle's CPU time.
  bool record_replay{true};
  /// @throws ConfigError naming the bad field.
  void validate() const;
};

/// A suite: environments in order, with the seed every random stream derives from.
struct Suite {
  std::string name;
  std::filesystem::path file;  ///< the top-level scenario file
  std::uint64_t seed{1};
  SimOptions sim{};
  std::vector<ScenarioEnvironment> environments;
};

/// 64-bit seed of a stream named `name` in a suite seeded with `suite_seed` (splitmix64 of FNV-1a),
/// independent of the order and number of environments.
std::uint64_t deriveSeed(std::uint64_t suite_seed, std::string_view name);

/// One (environment, mode) pair ready to run.
struct PreparedRun {
  std::string id;                            ///< "<name>/<mode>"
  const ScenarioEnvironment* spec{nullptr};  ///< points into the Suite, which must outlive this
  std::shared_ptr<const sim::Environment> environment;  ///< geometry with the overrides applied
  RunMode mode{RunMode::Ground};
  Status expected{Status::Successful};
  std::uint64_t seed{0};  ///< seed of the run's random streams
};

/// Builds (generates or loads) every environment and expands the modes.
/// @throws ConfigError "<file>:<line>: environments[<name>]: ..." for a missing, unreadable or
///         empty mesh, an unknown built-in name, invalid generator parameters or a non-finite
///         override.
std::vector<PreparedRun> prepareRuns(const Suite& suite);

}  // namespace burrow::scenario
