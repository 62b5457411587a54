// mission_node: burrow::exploration's Explorer over ROS (issue 19; thesis §3.4.1 "Autonomy State
// Machine"): the exploration map, the frontier replan, the visited trail and the mission state
// machine on the LIDAR clouds, the odometry and the battery. At ~rate_hz it decides the behaviour
// (transition to a frontier, push a frontier, return to base, land) and hands its goal to what
// consumes mission goals today: mid_level_planner_node's `mission_goal` (the hybrid A* plans the
// way there, the embedded mobility services move). It publishes the behaviour, a status per cycle
// and the frontiers of each replan as markers for RViz. Topics and parameters: docs/ros.md.
//
// The battery is burrow::exploration::Battery drained by the energy model (vehicle.energy) at the
// odometry's speed; a sensor_msgs/BatteryState on `battery`, when it comes, lowers it to the
// measured charge (the model never raises it).

#include <burrow_msgs/ExplorationStatus.h>
#include <burrow_msgs/MissionStatus.h>
#include <burrow_msgs/PlannerStatus.h>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <std_msgs/String.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "burrow/core/error.hpp"
#include "burrow/core/state_history.hpp"
#include "burrow/exploration/explorer.hpp"
#include "burrow/exploration/goal_watchdog.hpp"
#include "burrow_ros/conversions.hpp"
#include "burrow_ros/parameters.hpp"

namespace {

using burrow::exploration::MissionCommand;
using burrow::exploration::MissionState;
using burrow_ros::fromMessage;

class MissionNode {
 public:
  MissionNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : frames_(burrow_ros::readFrames(pnh)),
        T_body_sensor_(burrow_ros::readSensorPose(pnh)),
        setup_(burrow_ros::readExplorationSetup(pnh)),
        battery_(setup_.battery, setup_.explorer.energy) {
    using burrow_ros::readDouble;
    rate_hz_ = readDouble(pnh, "rate_hz", rate_hz_);
    insert_period_s_ = readDouble(pnh, "insert_period_s", insert_period_s_);
    stuck_s_ = readDouble(pnh, "stuck_s", stuck_s_);
    goal_timeout_s_ = readDouble(pnh, "goal_timeout_s", goal_timeout_s_);
    goal_change_m_ = readDouble(pnh, "goal_change_m", goal_change_m_);
    push_lookahead_m_ = readDouble(pnh, "push_lookahead_m", push_lookahead_m_);
    max_cloud_age_s_ = readDouble(pnh, "max_cloud_age_s", max_cloud_age_s_);
    landed_speed_mps_ = readDouble(pnh, "landed_speed_mps", landed_speed_mps_);
    const auto bad = [&](const char* name, const char* rule, double v) {
      throw burrow::ConfigError(pnh.resolveName(name) + " must be " + rule + " (got " +
                                std::to_string(v) + ")");
    };
    if (!(rate_hz_ > 0.0 && rate_hz_ <= 100.0)) bad("rate_hz", "in (0, 100]", rate_hz_);
    if (!(insert_period_s_ >= 0.0)) bad("insert_period_s", ">= 0", insert_period_s_);
    if (!(stuck_s_ > 0.0)) bad("stuck_s", "> 0", stuck_s_);
    if (!(goal_timeout_s_ > 0.0)) bad("goal_timeout_s", "> 0", goal_timeout_s_);
    if (!(goal_change_m_ >= 0.0)) bad("goal_change_m", ">= 0", goal_change_m_);
    if (!(push_lookahead_m_ > 0.0)) bad("push_lookahead_m", "> 0", push_lookahead_m_);
    if (!(landed_speed_mps_ > 0.0)) bad("landed_speed_mps", "> 0", landed_speed_mps_);
    watchdog_.emplace(burrow::exploration::GoalWatchdogParams{.near_timeout_s = goal_timeout_s_});
    if (pnh.hasParam("base")) {
      base_ = burrow_ros::readVec3(pnh, "base", burrow::Vec3::Zero());
    }

    goal_pub_ = nh.advertise<geometry_msgs::PoseStamped>("mission_goal", 1, /*latch=*/true);
    behaviour_pub_ = pnh.advertise<std_msgs::String>("behaviour", 1, /*latch=*/true);
    status_pub_ = pnh.advertise<burrow_msgs::ExplorationStatus>("status", 10);
    frontier_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("frontiers", 1, /*latch=*/true);

    cloud_sub_ = nh.subscribe("cloud", 2, &MissionNode::onCloud, this);
    odom_sub_ = nh.subscribe("odometry", 100, &MissionNode::onOdometry, this);
    battery_sub_ = nh.subscribe("battery", 10, &MissionNode::onBattery, this);
    mode_sub_ = nh.subscribe("mobility_mode", 10, &MissionNode::onMode, this);
    planner_sub_ = nh.subscribe("planner_status", 10, &MissionNode::onPlannerStatus, this);
    std::string mission_topic = "mid_level_planner/status";
    pnh.param<std::string>("mission_status_topic", mission_topic, mission_topic);
    if (!mission_topic.empty()) {
      mission_sub_ = nh.subscribe(mission_topic, 10, &MissionNode::onMissionStatus, this);
    }
    command_sub_ = pnh.subscribe("command", 10, &MissionNode::onCommand, this);
    timer_ = nh.createTimer(ros::Duration(1.0 / rate_hz_), &MissionNode::onTimer, this);
    publishBehaviour(MissionState::Start);
    ROS_INFO("mission_node: battery %.0f kJ, decisions at %.1f Hz, base %s",
             battery_.remainingJ() / 1000.0, rate_hz_,
             base_ ? "from ~base" : "at the first odometry");
  }

 private:
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    auto s = fromMessage(*msg, frames_);
    if (!s) {
      ROS_WARN_THROTTLE(1.0, "mission_node: odometry skipped: %s", s.error().c_str());
      return;
    }
    if (const auto pushed = history_.push(*s); pushed != burrow::StatePushResult::Accepted) {
      ROS_WARN_THROTTLE(1.0, "mission_node: odometry skipped: %s",
                        std::string(burrow::toString(pushed)).c_str());
      return;
    }
    if (latest_) {
      // The energy model at the measured speed (a BatteryState only ever lowers it further).
      const double dt = s->stamp - latest_->stamp;
      battery_.drain(mode_, s->velocity.head<2>().norm(), s->velocity.z(), dt);
    }
    latest_ = *s;
    if (!explorer_) {
      const burrow::Vec3 base = base_.value_or(s->position);
      explorer_ = std::make_unique<burrow::exploration::Explorer>(base, setup_.explorer);
      explorer_->mission().setLogger([](const burrow::exploration::MissionTransition& t) {
        ROS_INFO("mission_node: %s -> %s: %s",
                 std::string(burrow::exploration::toString(t.from)).c_str(),
                 std::string(burrow::exploration::toString(t.to)).c_str(), t.reason.c_str());
      });
      ROS_INFO("mission_node: base (%.2f, %.2f, %.2f)", base.x(), base.y(), base.z());
    }
    if (pending_ && pending_->stamp <= s->stamp + 1e-9) {
      const burrow::PointCloud cloud = std::move(*pending_);
      pending_.reset();
      insert(cloud);
    }
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    auto cloud = fromMessage(*msg);
    if (!cloud) {
      ROS_WARN_THROTTLE(1.0, "mission_node: cloud skipped: %s", cloud.error().c_str());
      return;
    }
    if (auto age = burrow_ros::checkStamp(cloud->stamp, ros::Time::now().toSec(), max_cloud_age_s_);
        !age) {
      ROS_WARN_THROTTLE(1.0, "mission_node: cloud skipped: %s", age.error().c_str());
      return;
    }
    if (last_insert_ && cloud->stamp - *last_insert_ < insert_period_s_ - 1e-9) {
      return;  // the exploration map takes a scan every ~insert_period_s
    }
    if (!latest_ || cloud->stamp > latest_->stamp + 1e-9) {
      pending_ = std::move(*cloud);  // waits for the odometry of its stamp
      return;
    }
    insert(*cloud);
  }

  void insert(const burrow::PointCloud& cloud) {
    const auto state = history_.lookup(cloud.stamp);
    if (!state || !explorer_) {
      const std::string why =
          state ? std::string("no odometry yet") : std::string(burrow::toString(state.error()));
      ROS_WARN_THROTTLE(1.0, "mission_node: cloud skipped, no state at its stamp: %s", why.c_str());
      return;
    }
    const burrow::Transform3 T_odom_sensor = state->odomFromBody() * T_body_sensor_;
    const Eigen::Matrix3f R = T_odom_sensor.linear().cast<float>();
    const Eigen::Vector3f o = T_odom_sensor.translation().cast<float>();
    points_.clear();
    points_.reserve(cloud.points.size());
    for (const auto& p : cloud.points) {
      points_.push_back(R * p.xyz() + o);
    }
    const auto stats = explorer_->insertScan(points_, T_odom_sensor.translation());
    if (stats.refused) {
      ROS_WARN_THROTTLE(1.0, "mission_node: scan refused by the exploration map");
      return;
    }
    last_insert_ = cloud.stamp;
  }

  void onBattery(const sensor_msgs::BatteryState::ConstPtr& msg) {
    auto e = burrow_ros::energyFromMessage(*msg, battery_.capacityJ());
    if (!e) {
      ROS_WARN_THROTTLE(5.0, "mission_node: battery state skipped: %s", e.error().c_str());
      return;
    }
    if (*e < battery_.remainingJ()) {
      battery_.drainJoules(battery_.remainingJ() - *e);
    }
  }

  void onMode(const std_msgs::String::ConstPtr& msg) {
    if (const auto m = burrow::parseMobilityMode(msg->data)) {
      mode_ = *m;
    } else {
      ROS_WARN_THROTTLE(1.0, "mission_node: unknown mobility mode '%s'", msg->data.c_str());
    }
  }

  void onPlannerStatus(const burrow_msgs::PlannerStatus::ConstPtr& msg) {
    track(planner_stuck_since_, msg->status == burrow_msgs::PlannerStatus::STUCK);
  }
  void onMissionStatus(const burrow_msgs::MissionStatus::ConstPtr& msg) {
    track(mission_stuck_since_, msg->stuck);
  }
  static void track(std::optional<double>& since, bool stuck) {
    if (!stuck) {
      since.reset();
    } else if (!since) {
      since = ros::Time::now().toSec();
    }
  }

  void onCommand(const std_msgs::String::ConstPtr& msg) {
    if (msg->data == "continue") {
      command_ = MissionCommand::Continue;
    } else if (msg->data == "return_home") {
      command_ = MissionCommand::ReturnHome;
    } else if (msg->data == "end_now") {
      command_ = MissionCommand::EndNow;
    } else {
      ROS_WARN("mission_node: unknown command '%s' (continue, return_home, end_now)",
               msg->data.c_str());
      return;
    }
    ROS_INFO("mission_node: operator command %s", msg->data.c_str());
  }

  void onTimer(const ros::TimerEvent& /*event*/) {
    if (!explorer_ || !latest_) {
      ROS_INFO_THROTTLE(10.0, "mission_node: waiting for odometry");
      return;
    }
    if (!last_insert_) {
      ROS_INFO_THROTTLE(10.0, "mission_node: waiting for the first scan");
      return;  // the Explorer's first step needs the scan taken at the base
    }
    const double now = ros::Time::now().toSec();
    const burrow::State& s = *latest_;
    const auto late = [&](const std::optional<double>& since) {
      return since && now - *since >= stuck_s_;
    };
    burrow::exploration::ExplorerInput in;
    in.time_s = now;
    in.position_odom = s.position;
    in.mode = mode_;
    in.energy_left_j = battery_.remainingJ();
    in.command = command_;
    in.stuck = late(planner_stuck_since_) || late(mission_stuck_since_);
    in.landed = last_.state == MissionState::Land && s.velocity.norm() < landed_speed_mps_;
    last_ = explorer_->step(in);
    // A goal the sensor cannot make known from where the vehicle can be is given up.
    if (const auto g = watchdog_->update(*explorer_, last_.state, s.position, now)) {
      ROS_INFO("mission_node: frontier goal (%.1f, %.1f, %.1f) abandoned (not observable)", g->x(),
               g->y(), g->z());
    }

    if (const auto goal = missionGoal(s)) {
      if (!sent_goal_ || (*sent_goal_ - *goal).norm() > goal_change_m_ ||
          last_.state != sent_state_) {
        geometry_msgs::PoseStamped msg;
        burrow_ros::toMessage(burrow::Goal::inOdometry(*goal), now, frames_, msg);
        goal_pub_.publish(msg);
        sent_goal_ = goal;
        sent_state_ = last_.state;
      }
    }
    if (last_.state != behaviour_) {
      publishBehaviour(last_.state);
    }
    if (explorer_->replanCount() != markers_replan_) {
      // Right after the replan: its cells are indices of the current grid.
      markers_replan_ = explorer_->replanCount();
      visualization_msgs::MarkerArray markers;
      burrow_ros::toMarkers(explorer_->lastReplan(), explorer_->map().grid(), last_.goal_odom,
                            explorer_->mission().base(), now, frames_.odom, markers);
      frontier_pub_.publish(markers);
    }
    burrow_msgs::ExplorationStatus status;
    burrow_ros::toMessage(last_, *explorer_, battery_.remainingJ(), now, frames_.odom, status);
    status_pub_.publish(status);
  }

  /// The goal for the mid-level planner: the frontier's goal, a point ahead towards the frontier
  /// (push), the base (return); landing or finished, where the vehicle was when it began (stop).
  std::optional<burrow::Vec3> missionGoal(const burrow::State& s) {
    switch (last_.state) {
      case MissionState::TransitionToFrontier:
        return last_.goal_odom;
      case MissionState::PushFrontier: {
        burrow::Vec3 ahead = s.position + push_lookahead_m_ * last_.push_direction;
        if (mode_ == burrow::MobilityMode::Ground) {
          ahead.z() = s.position.z();
        }
        return ahead;
      }
      case MissionState::ReturnToBase:
        return explorer_->mission().base();
      case MissionState::Land:
      case MissionState::Finished:
        if (sent_state_ != MissionState::Land && sent_state_ != MissionState::Finished) {
          stop_at_ = s.position;
        }
        return stop_at_;
      case MissionState::Start:
        break;
    }
    return std::nullopt;
  }

  void publishBehaviour(MissionState state) {
    behaviour_ = state;
    std_msgs::String m;
    m.data = std::string(burrow::exploration::toString(state));
    behaviour_pub_.publish(m);
  }

  burrow_ros::FrameNames frames_;
  burrow::Transform3 T_body_sensor_;
  burrow_ros::ExplorationSetup setup_;
  burrow::exploration::Battery battery_;
  std::unique_ptr<burrow::exploration::Explorer> explorer_;
  std::optional<burrow::Vec3> base_;  ///< ~base; else the first odometry position
  burrow::StateHistory history_;
  std::optional<burrow::State> latest_;
  std::optional<burrow::PointCloud> pending_;  ///< a cloud newer than the odometry
  std::vector<burrow::Vec3f> points_;
  std::optional<double> last_insert_;  ///< stamp of the last scan in the map [s]
  burrow::MobilityMode mode_{burrow::MobilityMode::Ground};
  MissionCommand command_{MissionCommand::Continue};
  std::optional<double> planner_stuck_since_, mission_stuck_since_;
  burrow::exploration::MissionOutput last_;
  MissionState behaviour_{MissionState::Start};
  std::optional<burrow::Vec3> sent_goal_;
  MissionState sent_state_{MissionState::Start};
  std::optional<burrow::Vec3> stop_at_;
  std::optional<burrow::exploration::GoalWatchdog> watchdog_;  ///< after ~goal_timeout_s is read
  std::size_t markers_replan_{0};
  double rate_hz_{2.0};
  double insert_period_s_{0.2};
  double stuck_s_{5.0};
  double goal_timeout_s_{10.0};
  double goal_change_m_{1.0};
  double push_lookahead_m_{3.0};
  double max_cloud_age_s_{0.5};
  double landed_speed_mps_{0.05};
  ros::Publisher goal_pub_, behaviour_pub_, status_pub_, frontier_pub_;
  ros::Subscriber cloud_sub_, odom_sub_, battery_sub_, mode_sub_, planner_sub_, mission_sub_,
      command_sub_;
  ros::Timer timer_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "mission");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    MissionNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("mission_node: %s", e.what());
    return 2;
  }
  return 0;
}
