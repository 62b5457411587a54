#include "burrow_ros/bag_recorder.hpp"

#include <limits>

#ifdef BURROW_ROS_HAS_SCENARIO
#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#endif

namespace burrow_ros {

void toRange(const std::optional<double>& clearance_m, double stamp, const std::string& frame_id,
             sensor_msgs::Range& msg) {
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = frame_id;
  msg.radiation_type = sensor_msgs::Range::INFRARED;
  msg.field_of_view = 0.05F;
  msg.min_range = 0.0F;
  msg.max_range = 1000.0F;  // the clearance is whatever the sensor model measured
  msg.range =
      clearance_m ? static_cast<float>(*clearance_m) : std::numeric_limits<float>::infinity();
}

#ifdef BURROW_ROS_HAS_SCENARIO

struct BagRecorder::Impl {
  rosbag::Bag bag;
  FrameNames frames;
  BagTopics topics;
  burrow::Goal goal;
  burrow::MobilityMode mode;
  std::string planner_kind;
  bool started{false};
  visualization_msgs::MarkerArray markers;
  burrow::Goal written_goal;  ///< last goal and mode on the bag
  burrow::MobilityMode written_mode{burrow::MobilityMode::Ground};
  std::optional<burrow::MobilityServiceMode> written_service;

  template <class M>
  void write(const std::string& topic, double t_sim, const M& msg) {
    bag.write(topic, toRosTime(t_sim + kBagTimeOffsetS), msg);
  }

  void start(double t, const burrow::Transform3& T_body_sensor) {
    started = true;
    tf2_msgs::TFMessage tf;
    tf.transforms.resize(1);
    toMessage(T_body_sensor, t + kBagTimeOffsetS, frames.body, frames.sensor, tf.transforms[0]);
    write("/tf_static", t, tf);
    writeGoal(t, goal);
    writeMode(t, mode);
  }

  void writeGoal(double t, const burrow::Goal& g) {
    geometry_msgs::PoseStamped msg;
    toMessage(g, t + kBagTimeOffsetS, frames, msg);
    write(topics.goal, t, msg);
    written_goal = g;
  }

  void writeMode(double t, burrow::MobilityMode m) {
    std_msgs::String msg;
    msg.data = std::string(burrow::toString(m));
    write(topics.mobility_mode, t, msg);
    written_mode = m;
  }

  /// Goal and mode the planner had this cycle, when they differ from the last written (exact
  /// comparison: the replay must see bit-identical inputs).
  void writePlannerInputs(const burrow::scenario::CycleView& v) {
    const burrow::Goal& g = v.planner_goal;
    if (g.frame != written_goal.frame || g.position != written_goal.position) {
      writeGoal(v.t, g);
    }
    if (v.planner_mode != written_mode) {
      writeMode(v.t, v.planner_mode);
    }
  }

  void writeMission(const burrow::scenario::CycleView& v) {
    if (!v.service_mode) {
      return;
    }
    burrow_msgs::MissionStatus status;
    const std::optional<std::string> stuck =
        v.mission_stuck_reason.empty() ? std::nullopt
                                       : std::optional<std::string>(v.mission_stuck_reason);
    toMessage(v.t + kBagTimeOffsetS, v.planner_ran, *v.service_mode, v.command.mobility_mode,
              v.planner_goal, stuck, frames, status);
    write(topics.mission_status, v.t, status);
    if (v.service_mode != written_service) {
      std_msgs::String m;
      m.data = std::string(burrow::toString(*v.service_mode));
      write(topics.service_mode, v.t, m);
      written_service = v.service_mode;
    }
  }
};

BagRecorder::BagRecorder(const std::string& path, const burrow::Goal& goal,
                         burrow::MobilityMode mode, std::string planner_kind, FrameNames frames,
                         BagTopics topics)
    : impl_(std::make_unique<Impl>()) {
  impl_->bag.open(path, rosbag::bagmode::Write);
  impl_->bag.setCompression(rosbag::compression::LZ4);
  impl_->frames = std::move(frames);
  impl_->topics = std::move(topics);
  impl_->goal = goal;
  impl_->mode = mode;
  impl_->planner_kind = std::move(planner_kind);
}

BagRecorder::~BagRecorder() {
  try {
    impl_->bag.close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): never throw from a destructor
  }
}

void BagRecorder::onCycle(const burrow::scenario::CycleView& v) {
  auto& s = *impl_;
  if (!s.started) {
    s.start(v.t, v.T_body_sensor);
  }
  const double stamp = v.t + kBagTimeOffsetS;
  // The clearances and the cloud at the cycle's time, as the planner received them.
  sensor_msgs::Range range;
  toRange(v.clearance.bottom_m, stamp, s.frames.body, range);
  s.write(s.topics.clearance_bottom, v.t, range);
  toRange(v.clearance.top_m, stamp, s.frames.body, range);
  s.write(s.topics.clearance_top, v.t, range);
  sensor_msgs::PointCloud2 cloud;
  burrow::PointCloud shifted = v.cloud;  // stamp into bag time
  shifted.stamp = stamp;
  toMessage(shifted, s.frames.sensor, cloud);
  s.write(s.topics.cloud, v.t, cloud);
  s.writePlannerInputs(v);
  s.writeMission(v);

  if (!v.planner_ran) {
    // The mission commanded the controller directly; the planner saw neither the cloud nor the
    // goal, so there is no decision to record.
    burrow_msgs::PositionTarget target;
    burrow::PositionTarget t = v.command;
    t.stamp = stamp;
    toMessage(t, s.frames, target);
    s.write(s.topics.position_target, v.t, target);
    return;
  }
  const std::string planning_frame =
      v.plan.target.xy_frame == burrow::Frame::Odometry ? s.frames.odom : s.frames.stabilized;
  burrow_msgs::PlannerStatus status;
  toMessage(v.plan, stamp, s.planner_kind, planning_frame, status);
  status.cloud_points_in = static_cast<std::uint32_t>(v.cloud.size());
  s.write(s.topics.planner_status, v.t, status);
  if (v.plan.status != burrow::PlannerStatus::Waiting) {
    burrow_msgs::PositionTarget target;
    burrow::PositionTarget t = v.plan.target;
    t.stamp = stamp;
    toMessage(t, s.frames, target);
    s.write(s.topics.position_target, v.t, target);
  }
  toMarkers(v.plan, stamp, planning_frame, s.markers);
  s.write(s.topics.primitives, v.t, s.markers);
}

void BagRecorder::onOdometry(double t, const burrow::State& measured) {
  auto& s = *impl_;
  burrow::State m = measured;
  m.stamp = t + kBagTimeOffsetS;
  nav_msgs::Odometry odom;
  toMessage(m, s.frames, odom);
  s.write(s.topics.odometry, t, odom);
  tf2_msgs::TFMessage tf;
  tf.transforms.resize(1);
  toMessage(m.odomFromBody(), m.stamp, s.frames.odom, s.frames.body, tf.transforms[0]);
  s.write("/tf", t, tf);
}

void BagRecorder::onStep(double t, const burrow::State& truth, burrow::MobilityMode /*mode*/) {
  auto& s = *impl_;
  burrow::State m = truth;
  m.stamp = t + kBagTimeOffsetS;
  FrameNames world = s.frames;
  world.odom = "world";
  world.body = "base_link_truth";
  nav_msgs::Odometry odom;
  toMessage(m, world, odom);
  s.write(s.topics.ground_truth, t, odom);
}

void BagRecorder::onFinished(const burrow::scenario::RunResult& result) {
  std_msgs::String m;
  m.data = std::string(burrow::scenario::toString(result.status)) + ": " + result.reason;
  impl_->write("/run_result", result.sim_time_s, m);
}

#endif

}  // namespace burrow_ros
