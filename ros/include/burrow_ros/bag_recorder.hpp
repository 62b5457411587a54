#pragma once
/// @file
/// Writes a simulator run as a ROS bag (`burrow sim ... --record run.bag`): a
/// burrow::scenario::RunObserver that turns each planning cycle, odometry measurement and step
/// into the messages the ROS nodes exchange, so RViz, rosbag and `burrow replay` open it.
///
/// Bag time is the simulated time plus kBagTimeOffsetS (ROS forbids a zero stamp). Topics:
///   /velodyne_points  sensor_msgs/PointCloud2      per cycle, frame sensor (VLP-16 layout)
///   /odometry         nav_msgs/Odometry            per measurement the planner received
///   /clearance/bottom, /clearance/top  sensor_msgs/Range   per cycle, frame body
///   /goal             geometry_msgs/PoseStamped    the local planner's goal: at the start and
///                                                  at every cycle it changed (hybrid runs)
///   /mobility_mode    std_msgs/String              the local planner's mode, likewise
///   /position_target  burrow_msgs/PositionTarget   per cycle that was not Waiting: the
///                                                  planner's target, or the hybrid mission's
///                                                  direct setpoint
///   /planner_status   burrow_msgs/PlannerStatus    per cycle the local planner ran (the
///                                                  recorded decisions)
///   /primitives       visualization_msgs/MarkerArray per cycle the planner ran, planning frame
///   /mid_level_planner/status burrow_msgs/MissionStatus  hybrid runs: per cycle (use_planner
///                                                  false: the planner did not run on the cloud)
///   /mid_level_planner/mode   std_msgs/String      hybrid runs: the mobility service, on change
///   /ground_truth     nav_msgs/Odometry            every step, frame "world"
///   /tf               odom->base_link (odometry), world->base_link_truth (truth)
///   /tf_static        base_link->velodyne

#include <memory>
#include <string>

#include "burrow_ros/conversions.hpp"

#ifdef BURROW_ROS_HAS_SCENARIO
#include "burrow/scenario/runner.hpp"
#endif

namespace burrow_ros {

/// Offset of bag time from simulated time [s].
inline constexpr double kBagTimeOffsetS = 100.0;

/// Default topic names of recorded bags (and of the sim node).
struct BagTopics {
  std::string cloud{"/velodyne_points"};
  std::string odometry{"/odometry"};
  std::string clearance_bottom{"/clearance/bottom"};
  std::string clearance_top{"/clearance/top"};
  std::string goal{"/goal"};
  std::string mobility_mode{"/mobility_mode"};
  std::string position_target{"/position_target"};
  std::string planner_status{"/planner_status"};
  std::string primitives{"/primitives"};
  std::string ground_truth{"/ground_truth"};
  std::string mission_status{"/mid_level_planner/status"};
  std::string service_mode{"/mid_level_planner/mode"};
};

/// Clearance [m] as a Range message in `frame_id` (unknown -> +inf, "no return").
void toRange(const std::optional<double>& clearance_m, double stamp, const std::string& frame_id,
             sensor_msgs::Range& msg);

#ifdef BURROW_ROS_HAS_SCENARIO
/// Records one run. Not thread safe; one instance per run (RunSuiteOptions::make_observer).
class BagRecorder final : public burrow::scenario::RunObserver {
 public:
  /// Opens `path` for writing (LZ4 chunks).
  /// @param goal the goal the run's planner starts with; @param mode its initial mobility mode
  ///        (later changes, from the hybrid mission, are recorded as the cycles report them)
  /// @throws std::runtime_error if the bag cannot be opened
  BagRecorder(const std::string& path, const burrow::Goal& goal, burrow::MobilityMode mode,
              std::string planner_kind, FrameNames frames = {}, BagTopics topics = {});
  ~BagRecorder() override;
  BagRecorder(const BagRecorder&) = delete;
  BagRecorder& operator=(const BagRecorder&) = delete;

  void onCycle(const burrow::scenario::CycleView& view) override;
  void onOdometry(double t, const burrow::State& measured) override;
  void onStep(double t, const burrow::State& truth, burrow::MobilityMode mode) override;
  void onFinished(const burrow::scenario::RunResult& result) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
#endif

}  // namespace burrow_ros
