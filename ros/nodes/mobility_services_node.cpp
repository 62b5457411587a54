// mobility_services_node: burrow::MobilityServices over ROS (thesis §3.3.2, appendix "Mobility
// Service Algorithms"). The eight modes are services of type burrow_msgs/MobilityService under the
// node's private namespace (~idle, ~hover, ~take_off, ~land, ~fly_to, ~fly_forward, ~drive_to,
// ~drive_forward); a refused transition is answered accepted = false with the reason. The goal
// for the local planner and its mobility mode are published at ~mobility/publish_rate_hz (30 Hz).

#include <burrow_msgs/MobilityService.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <cmath>
#include <optional>
#include <vector>

#include "burrow/mobility/mobility_services.hpp"
#include "burrow_ros/conversions.hpp"
#include "burrow_ros/parameters.hpp"

namespace {

using burrow::MobilityServiceMode;

class MobilityServicesNode {
 public:
  MobilityServicesNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : frames_(burrow_ros::readFrames(pnh)), services_(burrow_ros::readMobilityParams(pnh)) {
    goal_pub_ = nh.advertise<geometry_msgs::PoseStamped>("goal", 10);
    mobility_pub_ = nh.advertise<std_msgs::String>("mobility_mode", 1, /*latch=*/true);
    mode_pub_ = pnh.advertise<std_msgs::String>("mode", 1, /*latch=*/true);
    odom_sub_ = nh.subscribe("odometry", 50, &MobilityServicesNode::onOdometry, this);
    bottom_sub_ = nh.subscribe<sensor_msgs::Range>(
        "clearance/bottom", 10,
        [this](const sensor_msgs::Range::ConstPtr& m) { onRange(*m, false); });
    top_sub_ = nh.subscribe<sensor_msgs::Range>(
        "clearance/top", 10, [this](const sensor_msgs::Range::ConstPtr& m) { onRange(*m, true); });
    status_sub_ = nh.subscribe("planner_status", 10, &MobilityServicesNode::onStatus, this);
    for (const MobilityServiceMode mode : burrow::kMobilityServiceModes) {
      servers_.push_back(pnh.advertiseService<burrow_msgs::MobilityService::Request,
                                              burrow_msgs::MobilityService::Response>(
          std::string(burrow::toString(mode)),
          [this, mode](burrow_msgs::MobilityService::Request& req,
                       burrow_msgs::MobilityService::Response& res) {
            return onRequest(mode, req, res);
          }));
    }
    const double rate = services_.params().publish_rate_hz;
    timer_ = nh.createTimer(ros::Duration(1.0 / rate), &MobilityServicesNode::onTimer, this);
    publishMode();
    ROS_INFO("mobility_services_node: %s, goals at %.0f Hz",
             std::string(burrow::toString(services_.mode())).c_str(), rate);
  }

 private:
  bool onRequest(MobilityServiceMode mode, const burrow_msgs::MobilityService::Request& req,
                 burrow_msgs::MobilityService::Response& res) {
    burrow::ServiceRequest r;
    const burrow::Vec3 target(req.target.x, req.target.y, req.target.z);
    switch (mode) {
      case MobilityServiceMode::Idle:
        r = burrow::ServiceRequest::idle();
        break;
      case MobilityServiceMode::Hover:
        r = burrow::ServiceRequest::hover();
        break;
      case MobilityServiceMode::TakeOff:
        r = burrow::ServiceRequest::takeOff(
            req.takeoff_height != 0.0 ? std::optional<double>(req.takeoff_height) : std::nullopt);
        break;
      case MobilityServiceMode::Land:
        r = burrow::ServiceRequest::land();
        break;
      case MobilityServiceMode::FlyTo: {
        burrow::ZFrame z = burrow::ZFrame::Ground;
        if (!req.z_frame.empty()) {
          const auto parsed = burrow::parseZFrame(req.z_frame);
          if (!parsed ||
              (*parsed != burrow::ZFrame::Ground && *parsed != burrow::ZFrame::Odometry)) {
            res.accepted = false;
            res.status = "invalid";
            res.from_mode = std::string(burrow::toString(services_.mode()));
            res.to_mode = std::string(burrow::toString(mode));
            res.reason = "z_frame must be 'ground' or 'odometry' (got '" + req.z_frame + "')";
            return true;
          }
          z = *parsed;
        }
        r = burrow::ServiceRequest::flyTo(target, z);
        break;
      }
      case MobilityServiceMode::FlyForward:
        r = burrow::ServiceRequest::flyForward();
        break;
      case MobilityServiceMode::DriveTo:
        r = burrow::ServiceRequest::driveTo(target.x(), target.y());
        break;
      case MobilityServiceMode::DriveForward:
        r = burrow::ServiceRequest::driveForward();
        break;
    }
    const burrow::TransitionResult result = services_.request(r);
    res.accepted = result.accepted;
    res.status = std::string(burrow::toString(result.status));
    res.from_mode = std::string(burrow::toString(result.from));
    res.to_mode = std::string(burrow::toString(result.to));
    res.reason = result.reason;
    if (result.accepted) {
      ROS_INFO("mobility_services_node: %s -> %s (%s)", res.from_mode.c_str(), res.to_mode.c_str(),
               res.status.c_str());
      publishMode();
    } else {
      ROS_WARN("mobility_services_node: %s -> %s %s: %s", res.from_mode.c_str(),
               res.to_mode.c_str(), res.status.c_str(), res.reason.c_str());
    }
    return true;  // the answer carries the refusal; the call itself succeeded
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    auto s = burrow_ros::fromMessage(*msg, frames_);
    if (!s) {
      ROS_WARN_THROTTLE(1.0, "mobility_services_node: odometry skipped: %s", s.error().c_str());
      return;
    }
    latest_ = *s;
  }

  void onRange(const sensor_msgs::Range& msg, bool top) {
    auto r = burrow_ros::fromMessage(msg);
    (top ? clearance_.top_m : clearance_.bottom_m) = r ? std::optional<double>(*r) : std::nullopt;
  }

  void onStatus(const burrow_msgs::PlannerStatus::ConstPtr& msg) {
    using M = burrow_msgs::PlannerStatus;
    planner_status_ = msg->status == M::RUNNING ? burrow::PlannerStatus::Running
                      : msg->status == M::STUCK ? burrow::PlannerStatus::Stuck
                                                : burrow::PlannerStatus::Waiting;
  }

  void onTimer(const ros::TimerEvent& /*event*/) {
    if (!latest_) {
      return;  // no odometry yet: nothing to latch a hold point or a goal on
    }
    const double now = ros::Time::now().toSec();
    const MobilityServiceMode before = services_.mode();
    const burrow::ServiceOutput out = services_.update(*latest_, clearance_, planner_status_, now);
    if (out.event != burrow::ServiceEvent::None) {
      ROS_INFO("mobility_services_node: %s", std::string(burrow::toString(out.event)).c_str());
    }
    if (services_.mode() != before) {
      publishMode();
    }
    if (!out.state_valid) {
      return;  // no odometry yet: the goal would be a default
    }
    geometry_msgs::PoseStamped goal;
    burrow_ros::toMessage(out.goal, now, frames_, goal);
    goal_pub_.publish(goal);
    if (out.mobility_mode != last_mobility_) {
      last_mobility_ = out.mobility_mode;
      publishMode();
    }
  }

  void publishMode() {
    std_msgs::String m;
    m.data = std::string(burrow::toString(services_.mode()));
    mode_pub_.publish(m);
    m.data = std::string(burrow::toString(burrow::mobilityModeOf(services_.mode())));
    mobility_pub_.publish(m);
  }

  burrow_ros::FrameNames frames_;
  burrow::MobilityServices services_;
  std::optional<burrow::State> latest_;
  burrow::Clearance clearance_{};
  burrow::PlannerStatus planner_status_{burrow::PlannerStatus::Waiting};
  burrow::MobilityMode last_mobility_{burrow::MobilityMode::Ground};
  ros::Publisher goal_pub_, mobility_pub_, mode_pub_;
  ros::Subscriber odom_sub_, bottom_sub_, top_sub_, status_sub_;
  std::vector<ros::ServiceServer> servers_;
  ros::Timer timer_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "mobility_services");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    MobilityServicesNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("mobility_services_node: %s", e.what());
    return 2;
  }
  return 0;
}
