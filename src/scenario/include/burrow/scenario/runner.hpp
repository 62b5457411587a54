#pragma once
/// @file
/// The fixed-step runner of the unit-test simulator (thesis §9.2, §9.3). Each run owns its world,
/// sensors, vehicle, odometry and local planner; the clock is simulated (never wall time), so a
/// run is a deterministic function of its PreparedRun.
///
/// One step of `dt_s` (100 Hz by default):
///  1. odometry: OdometrySimulator::measure(truth) -> LocalPlanner::onState (in the gravity-aligned
///     body planning frame an IMU-only state bridges odometry dropouts: held position, gyro yaw);
///  2. every 1 / lidar.rate_hz: a LIDAR scan from the true pose, clearances (wheel sonars, top
///     ray) -> LocalPlanner::onCloud; the target is mapped from the odometry to the world frame;
///  3. KinematicVehicle::step, energy, distance;
///  4. events in this order: collided, successful, stuck, timeout.
/// Collision volume: aerial mode, a sphere of body.radius_m about the body origin
/// (World::distanceToSurface); ground mode, the vertical cylinder of body.radius_m and
/// +-body.half_height_m about the body origin probed by horizontal ray fans, the lowest one
/// vehicle.climbable_step_m above the ground (the floor under the wheels is not a collision;
/// rolling off a larger drop is), tilted to follow a rollable slope. Rolling, the ground is where
/// the two wheels rest (each wheel disc on the highest ground under it, the level body at their
/// mean), not the point under the body centre. A flying vehicle whose sphere would not clear the
/// rollable ground around it by 5 cm (below 0.4 m for the 0.25 m body: taking off, landing) uses
/// the rolling volume and must not sink its wheels into the floor. The ceiling height also bounds
/// the body from above.
/// Hybrid runs (RunMode::Hybrid) add the mid-level stack between the sensors and the local
/// planner; see docs/scenarios.md "Hybrid runs".

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "burrow/scenario/replay.hpp"
#include "burrow/scenario/scenario.hpp"

namespace burrow::scenario {

/// One recorded point of the trajectory (world frame).
struct TrajectorySample {
  double t{0.0};                ///< simulated time [s]
  Vec3 position{Vec3::Zero()};  ///< true body origin [m]
  double yaw{0.0};              ///< [rad]
  MobilityMode mode{MobilityMode::Ground};
  PlannerStatus planner{PlannerStatus::Waiting};
};

/// Outcome of an exploration run (goal `explore`, docs/scenarios.md "Exploration runs").
struct ExplorationResult {
  std::string strategy;  ///< toString(ExploreStrategy)
  /// "returned", "battery empty", "stuck", "collided", "timeout", or the mission's other ends
  /// ("landed away", "no way home", "base not free", "battery too small",
  /// "no reachable frontier").
  std::string outcome;
  std::string return_reason;  ///< why it went home ("energy", "explored", "stuck", ...; "none")
  bool returned{false};       ///< finished within the base tolerance of the base
  double capacity_j{0.0};     ///< battery at the start [J]
  double energy_left_j{0.0};  ///< [J]
  double known_volume_m3{0.0};  ///< exploration map's known volume at the end [m^3]
  double centreline_m{0.0};     ///< the network's centre line [m] (0: not a tunnel network)
  double reachable_centreline_m{0.0};  ///< the part the run's mode can reach [m]
  double seen_centreline_m{0.0};       ///< of the reachable part, seen [m]
  double seen_share{0.0};              ///< seen / reachable, in [0, 1]
  std::size_t transitions{0};          ///< mission state transitions
  std::size_t abandoned_goals{0};      ///< frontier goals given up (ExploreSetup::goal_timeout_s)
  /// The transitions, "t: from -> to: reason" (the first 50).
  std::vector<std::string> transition_log;
  /// (simulated time [s], known volume [m^3]) every volume_sample_s and at the end.
  std::vector<std::pair<double, double>> volume_over_time;
};

/// How the estimator in the loop did over a run (`estimation: ekf`, issue 18). Errors are the
/// estimate, mapped into the world through the filter's frame (the VIO's at its last accepted
/// pose), against the truth, sampled each time the planner is given a state (the odometry rate).
struct EstimationResult {
  double position_error_rms_m{0.0};
  double position_error_max_m{0.0};
  double velocity_error_rms_mps{0.0};
  double velocity_error_max_mps{0.0};
  double yaw_error_rms_rad{0.0};
  std::uint64_t samples{0};  ///< error samples
  std::uint64_t vio_accepted{0};
  std::uint64_t vio_gated{0};  ///< VIO poses rejected by the chi-square gate
  std::uint64_t encoder_accepted{0};
  std::uint64_t encoder_gated{0};
  std::uint64_t resets{0};          ///< re-initialisations after a localisation loss
  double localisation_lost_s{0.0};  ///< simulated time the filter reported lost [s]
};

/// Outcome of one run. Times are simulated except wall_time_s and real_time_factor.
struct RunResult {
  std::string id;  ///< "<name>/<mode>"
  std::string name;
  RunMode mode{RunMode::Ground};
  std::string planner;  ///< planner kind
  Status status{Status::Incomplete};
  Status expected{Status::Successful};
  double event_time_s{0.0};  ///< simulated time of the terminal event [s]
  double sim_time_s{0.0};    ///< simulated time run [s]
  double wall_time_s{0.0};   ///< [s] (not deterministic)
  double distance_m{0.0};    ///< path length of the body origin [m]
  double energy_j{0.0};      ///< electrical energy [J]
  double aerial_time_s{0.0};
  /// Smallest gap between the collision volume and the environment over the run [m] (<= 0 at a
  /// collision); infinity before the first step.
  double min_clearance_m{0.0};
  double real_time_factor{0.0};  ///< sim_time_s / wall_time_s (not deterministic)
  /// CPU time of the thread that ran it [s] (not deterministic); sim_time_s / cpu_time_s is the
  /// real-time factor on one uncontended core.
  double cpu_time_s{0.0};
  std::uint64_t planner_cycles{0};
  std::uint64_t stuck_cycles{0};
  std::uint64_t waiting_cycles{0};
  /// @name Hybrid runs: take-offs and landings started, A* replans.
  ///@{
  std::uint64_t take_offs{0};
  std::uint64_t landings{0};
  std::uint64_t replans{0};
  ///@}
  /// @name Point-goal fields (environments with an oracle route, e.g. pole_field)
  /// BARN metric (Perille et al. 2020): success x t_opt / clip(t, 2 t_opt, 8 t_opt), with
  /// t_opt = the oracle's shortest route / the ground primitives' nominal speed and t the event
  /// time; 0 unless Successful.
  ///@{
  std::optional<double> optimal_path_m;  ///< the environment's shortest_path_m [m]
  double optimal_time_s{0.0};            ///< t_opt [s]; 0 without a route
  double barn_metric{0.0};
  ///@}
  std::string reason;                  ///< what ended the run, in words
  /// The run was stopped before a terminal event, or never started, because the caller's cancel
  /// flag was set (runSuite, EnvironmentRun::run); status is then Incomplete.
  bool cancelled{false};
  std::optional<Vec3> event_position;  ///< where it collided / got stuck / timed out [m]
  std::vector<TrajectorySample> trajectory;
  std::shared_ptr<const sim::Environment> environment;  ///< for the report
  /// @name Batch fields (burrow sim --seeds / --sweep / --shard, docs/scaling.md); set by the
  /// caller, not by the runner
  ///@{
  std::optional<std::uint64_t> suite_seed;  ///< the suite seed this run was prepared with
  /// Index of the work unit (one sweep setting x one suite seed x one environment) the run
  /// belongs to: shards split the units, merges order the runs by it.
  std::size_t unit{0};
  /// The sweep setting of the run: (key path, value as given), in the order of the sweeps.
  std::vector<std::pair<std::string, std::string>> setting;
  ///@}
  /// Exploration runs only.
  std::optional<ExplorationResult> exploration;
  /// `estimation: ekf` runs only.
  std::optional<EstimationResult> estimation;
  /// The planning cycles for the report's replay (SimOptions::record_replay; empty otherwise).
  std::shared_ptr<const RunReplay> replay;

  /// status == expected.
  [[nodiscard]] bool met() const { return status == expected; }
};

/// What one planning cycle of a run saw and decided, handed to a RunObserver. References are
/// valid only during the call.
struct CycleView {
  double t{0.0};                      ///< simulated time [s]
  const State& truth;                 ///< true vehicle state, world frame
  const std::optional<State>& odometry;  ///< last odometry measurement, odometry frame (empty: none yet)
  bool localisation_lost{false};      ///< odometry in a dropout at t (`ekf`: the filter's flag)
  const PointCloud& cloud;            ///< the LIDAR scan, sensor frame, stamped t
  const Transform3& T_body_sensor;    ///< sensor extrinsics
  const Clearance& clearance;         ///< bottom / top clearance handed to the planner [m]
  const PlanResult& plan;             ///< the planner's decision (target in the odometry frame)
  const PositionTarget& target_world;  ///< the target as the vehicle model reads it (world frame)
  MobilityMode mode{MobilityMode::Ground};  ///< mode the vehicle is in
  /// @name What the local planner was given this cycle (every run mode)
  ///@{
  const Goal& planner_goal;  ///< goal of the cycle (odometry or gravity-aligned body frame [m])
  MobilityMode planner_mode{MobilityMode::Ground};  ///< mobility mode the planner planned in
  /// False when the local planner did not run on this cloud: a hybrid run whose mission commands
  /// the controller directly (Idle, Hover, Take off, Land, a climb in place); `plan` is then the
  /// previous cycle's result and `command` the mission's setpoint.
  bool planner_ran{true};
  ///@}
  /// What went to the controller, odometry frame (x-y frame as its xy_frame says): plan.target,
  /// or the hybrid mission's direct setpoint; mobility_mode is the commanded mode.
  const PositionTarget& command;
  /// @name Hybrid runs only (empty / unset otherwise)
  ///@{
  std::optional<MobilityServiceMode> service_mode;  ///< mobility service after the cycle
  std::string_view mission_stuck_reason{};          ///< set while the mission cannot go on
  ///@}
  /// The local planner's processed cloud of the cycle (planning frame), or nullptr.
  const ProcessedCloud* processed{nullptr};
};

/// Hooks into a run (recording, live visualisation). Called on the thread that runs it; must not
/// change the run. The default implementations do nothing.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// After each planning cycle (at the LIDAR rate).
  virtual void onCycle(const CycleView& /*view*/) {}
  /// After each state the local planner received (odometry frame): every odometry measurement
  /// and, while the odometry drops out in gravity-aligned body planning, the IMU-bridged states
  /// (held position, integrated gyro yaw; the runner passes them to the planner alone).
  virtual void onOdometry(double /*t*/, const State& /*measured*/) {}
  /// After each simulation step, with the true state (world frame).
  virtual void onStep(double /*t*/, const State& /*truth*/, MobilityMode /*mode*/) {}
  /// Once, when the run reached a terminal status.
  virtual void onFinished(const RunResult& /*result*/) {}
};

/// A single environment run, stepped explicitly (tests) or by run(). Not thread safe; distinct
/// instances are independent and may run on different threads.
class EnvironmentRun {
 public:
  /// Builds the world (Embree BVH), sensors, vehicle, odometry and planner, and places the vehicle
  /// at the start. status() is InProgress afterwards.
  /// @throws ConfigError for invalid parameters of any component.
  EnvironmentRun(const PreparedRun& run, const SimOptions& options);
  ~EnvironmentRun();
  /// Attaches an observer (not owned; must outlive the run, or be detached with nullptr).
  void setObserver(RunObserver* observer);
  EnvironmentRun(const EnvironmentRun&) = delete;
  EnvironmentRun& operator=(const EnvironmentRun&) = delete;

  /// Advances one step of options.dt_s unless a terminal status was reached. @return the status.
  Status step();
  /// Steps until a terminal status. @return the result (wall time and real-time factor filled in).
  /// @param cancel optional flag, read after every step: once it is true the run stops with status
  ///        Incomplete and result().cancelled set (cooperative cancellation, e.g. on SIGINT).
  const RunResult& run(const std::atomic<bool>* cancel = nullptr);

  [[nodiscard]] Status status() const;
  [[nodiscard]] double time() const;         ///< simulated time [s]
  [[nodiscard]] const State& truth() const;  ///< true vehicle state, world frame
  [[nodiscard]] const RunResult& result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs one prepared run to completion (NotTesting when its environment is disabled).
/// @param observer optional hooks (not owned)
/// @param cancel optional cancel flag, see EnvironmentRun::run
RunResult runOne(const PreparedRun& run, const SimOptions& options, RunObserver* observer = nullptr,
                 const std::atomic<bool>* cancel = nullptr);

/// Options of runSuite.
struct RunSuiteOptions {
  unsigned jobs{0};  ///< worker threads; 0: std::thread::hardware_concurrency()
  /// Called (serialised, from the worker threads) after each run finishes, with the finished
  /// count and the total.
  std::function<void(const RunResult&, std::size_t done, std::size_t total)> on_finished;
  /// Optional: makes an observer per run (called on the worker thread before the run starts;
  /// the observer is destroyed after the run). Empty or returning nullptr: no observer.
  std::function<std::unique_ptr<RunObserver>(const PreparedRun&)> make_observer;
  /// Optional cooperative cancel flag (not owned; may be set from another thread or a signal
  /// handler). Once true, no further run starts and the running ones stop after their current
  /// step; those runs are Incomplete with RunResult::cancelled set.
  const std::atomic<bool>* cancel{nullptr};
};

/// One swept key path and its values, as given to `burrow sim --sweep key=v1,v2,...`.
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// What work a batch invocation covers (docs/scaling.md): the suite once per sweep setting
/// (the cartesian product of `sweep`) and per suite seed in [first_seed, last_seed], optionally
/// only the share `shard_index` / `shard_count` of its work units.
struct BatchInfo {
  std::uint64_t first_seed{1};
  std::uint64_t last_seed{1};
  std::vector<SweepAxis> sweep;
  std::size_t units{0};         ///< work units of the whole batch (all shards)
  unsigned shard_index{0};      ///< 1-based; 0: the whole batch (no --shard, or a merge)
  unsigned shard_count{0};      ///< 0: not a shard
  /// --set overrides applied to every setting, "key=value", in order.
  std::vector<std::string> overrides;
  /// False when SIGINT / SIGTERM stopped the invocation: some of its runs are missing, and
  /// `burrow merge` refuses the output.
  bool complete{true};
};

/// Results of a suite, in the order of the prepared runs.
struct SuiteResult {
  std::vector<RunResult> runs;
  double wall_time_s{0.0};
  unsigned jobs{1};
  /// Set by `burrow sim` (batch metadata in results.json); empty for a plain suite run.
  std::optional<BatchInfo> batch;
  /// True when every run met its expected status.
  [[nodiscard]] bool allMet() const;
};

/// Runs every prepared run on `jobs` threads. Each run is independent, so the results do not
/// depend on the number of threads. An exception inside a run marks it Incomplete with the
/// message as reason.
SuiteResult runSuite(const std::vector<PreparedRun>& runs, const SimOptions& options,
                     const RunSuiteOptions& suite_options = {});

}  // namespace burrow::scenario
