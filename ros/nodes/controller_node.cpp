// controller_node: burrow::control's controllers over ROS (thesis §3.5.1, issue 18): the flight
// controller cascade while flying and the rolling controller while rolling, run at ~rate_hz on
// the latest position target (local_planner_node's, or the mid-level planner's relay) and the
// estimated state (nav_msgs/Odometry), in the mobility mode of the mobility services. Publishes
// the rotor commands (burrow_msgs/RotorCommand) every cycle and ~status
// (burrow_msgs/ControllerStatus) on change and at ~status_rate_hz.
//
// It never tracks what it cannot trust: without a usable state (none yet, rejected, older than
// ~max_state_age_s) the running controller's own safe command goes out (flying: every rotor at
// hover speed, no torque; rolling: rotors idle), and without a fresh command (none yet, rejected,
// none received for ~max_command_age_s) it holds the position and heading where the vehicle was
// when the command went missing. Either way RotorCommand.safe_command is set, ~status says why and
// a throttled warning is logged. Topics and parameters: docs/ros.md.

#include <burrow_msgs/ControllerStatus.h>
#include <burrow_msgs/PositionTarget.h>
#include <burrow_msgs/RotorCommand.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "burrow/control/flight_controller.hpp"
#include "burrow/control/rolling_controller.hpp"
#include "burrow/core/error.hpp"
#include "burrow_ros/conversions.hpp"
#include "burrow_ros/parameters.hpp"

namespace {

using burrow::MobilityMode;

class ControllerNode {
 public:
  ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : frames_(burrow_ros::readFrames(pnh)),
        setup_(burrow_ros::readControllerSetup(pnh)),
        flight_(setup_.vehicle, setup_.flight),
        rolling_(setup_.vehicle, setup_.rolling) {
    rate_hz_ = burrow_ros::readDouble(pnh, "rate_hz", rate_hz_);
    max_state_age_s_ = burrow_ros::readDouble(pnh, "max_state_age_s", max_state_age_s_);
    max_command_age_s_ = burrow_ros::readDouble(pnh, "max_command_age_s", max_command_age_s_);
    status_rate_hz_ = burrow_ros::readDouble(pnh, "status_rate_hz", status_rate_hz_);
    const auto bad = [&](const char* name, const char* rule, double v) {
      throw burrow::ConfigError(pnh.resolveName(name) + " must be " + rule + " (got " +
                                std::to_string(v) + ")");
    };
    if (!(rate_hz_ > 0.0 && rate_hz_ <= 2000.0)) bad("rate_hz", "in (0, 2000]", rate_hz_);
    if (!(max_state_age_s_ > 0.0)) bad("max_state_age_s", "> 0", max_state_age_s_);
    if (!(max_command_age_s_ > 0.0)) bad("max_command_age_s", "> 0", max_command_age_s_);
    if (!(status_rate_hz_ > 0.0)) bad("status_rate_hz", "> 0", status_rate_hz_);
    std::string mode = "ground";
    pnh.param<std::string>("mobility_mode", mode, mode);
    const auto m = burrow::parseMobilityMode(mode);
    if (!m) {
      throw burrow::ConfigError(pnh.resolveName("mobility_mode") +
                                " must be ground or aerial (got '" + mode + "')");
    }
    mode_ = *m;
    max_speed_radps_ = setup_.vehicle.maxRotorSpeedRadps();

    rotor_pub_ = nh.advertise<burrow_msgs::RotorCommand>("rotor_command", 10);
    status_pub_ = pnh.advertise<burrow_msgs::ControllerStatus>("status", 10);
    target_sub_ = nh.subscribe("position_target", 10, &ControllerNode::onTarget, this,
                               ros::TransportHints().tcpNoDelay());
    odom_sub_ = nh.subscribe("odometry", 50, &ControllerNode::onOdometry, this,
                             ros::TransportHints().tcpNoDelay());
    mode_sub_ = nh.subscribe("mobility_mode", 10, &ControllerNode::onMode, this);
    bottom_sub_ = nh.subscribe<sensor_msgs::Range>(
        "clearance/bottom", 10,
        [this](const sensor_msgs::Range::ConstPtr& msg) { onRange(*msg, false); });
    top_sub_ = nh.subscribe<sensor_msgs::Range>(
        "clearance/top", 10,
        [this](const sensor_msgs::Range::ConstPtr& msg) { onRange(*msg, true); });
    timer_ = nh.createTimer(ros::Duration(1.0 / rate_hz_), &ControllerNode::onTimer, this);
    ROS_INFO(
        "controller_node: %.0f Hz, %s, state older than %.3f s or no command for %.3f s "
        "gives a safe command",
        rate_hz_, mode.c_str(), max_state_age_s_, max_command_age_s_);
  }

 private:
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    auto s = burrow_ros::rigidBodyFromMessage(*msg, frames_);
    if (!s) {
      // A NaN or malformed state is not held over: the next cycle is a safe one.
      state_.reset();
      state_problem_ = "bad_state";
      state_reason_ = "odometry rejected: " + s.error();
      return;
    }
    state_ = *s;
    state_problem_.clear();
  }

  void onTarget(const burrow_msgs::PositionTarget::ConstPtr& msg) {
    auto t = burrow_ros::fromMessage(*msg);
    if (!t) {
      target_.reset();
      command_problem_ = "bad_command";
      command_reason_ = "position target rejected: " + t.error();
      return;
    }
    target_ = *t;
    command_received_ = ros::Time::now().toSec();
    command_problem_.clear();
  }

  void onMode(const std_msgs::String::ConstPtr& msg) {
    const auto m = burrow::parseMobilityMode(msg->data);
    if (!m) {
      ROS_WARN_THROTTLE(1.0, "controller_node: unknown mobility mode '%s' ignored",
                        msg->data.c_str());
      return;
    }
    if (*m != mode_) {
      ROS_INFO("controller_node: %s -> %s controller", std::string(burrow::toString(mode_)).c_str(),
               msg->data.c_str());
      mode_ = *m;
      // The controller that takes over starts from rest (no integrator carried over).
      flight_.reset();
      rolling_.reset();
    }
  }

  void onRange(const sensor_msgs::Range& msg, bool top) {
    auto r = burrow_ros::fromMessage(msg);
    (top ? clearance_.top_m : clearance_.bottom_m) = r ? std::optional<double>(*r) : std::nullopt;
  }

  void onTimer(const ros::TimerEvent& /*event*/) {
    const double now = ros::Time::now().toSec();
    if (last_cycle_ && now <= *last_cycle_) {
      return;  // simulated time stands still: no new step
    }
    // A long gap (a paused clock, a stalled process) does not wind up the integrators.
    const double dt = last_cycle_ ? std::min(now - *last_cycle_, 0.1) : 1.0 / rate_hz_;
    last_cycle_ = now;

    std::string problem;
    std::string reason;
    const double state_age = state_ ? now - state_->stamp_s : -1.0;
    if (!state_) {
      problem = state_problem_.empty() ? "no_state" : state_problem_;
      reason = state_problem_.empty() ? "no odometry yet" : state_reason_;
    } else if (state_age > max_state_age_s_) {
      problem = "stale_state";
      reason = "odometry " + std::to_string(state_age) + " s old (limit " +
               std::to_string(max_state_age_s_) + " s)";
    }
    const double command_age = command_received_ ? now - *command_received_ : -1.0;
    burrow_msgs::ControllerStatus status;
    burrow::vehicle::RotorVector rotors;
    bool safe = true;
    if (!problem.empty()) {
      // The controllers' own answer to a state they cannot use.
      burrow::vehicle::RigidBodyState unusable;
      unusable.position_m.setConstant(std::numeric_limits<double>::quiet_NaN());
      rotors = run(burrow::PositionTarget{}, unusable, dt, status);
      hold_.reset();
    } else {
      std::optional<burrow::PositionTarget> target;
      if (!target_) {
        problem = command_problem_.empty() ? "no_command" : command_problem_;
        reason = command_problem_.empty() ? "no position target yet" : command_reason_;
      } else if (command_age > max_command_age_s_) {
        problem = "stale_command";
        reason = "no position target for " + std::to_string(command_age) + " s (limit " +
                 std::to_string(max_command_age_s_) + " s)";
      } else {
        target = burrow_ros::withControllerZ(*target_, state_->position_m.z(), clearance_);
        hold_.reset();
      }
      if (!target) {
        target = holdTarget(*state_);
      }
      rotors = run(*target, *state_, dt, status);
      safe = !problem.empty();
      if (!safe && status.status != "ok") {
        // The controller refused the target (frame, NaN): its safe output is what went out.
        safe = true;
        problem = status.status;
        reason = status.reason;
      }
    }
    ++cycles_;
    safe_cycles_ += safe ? 1 : 0;
    if (!problem.empty()) {
      status.status = problem;
      status.reason = reason;
      ROS_WARN_THROTTLE(1.0, "controller_node: safe command (%s): %s", problem.c_str(),
                        reason.c_str());
    }
    burrow_msgs::RotorCommand cmd;
    burrow_ros::toMessage(rotors, max_speed_radps_, mode_, safe, now, frames_.body, cmd);
    rotor_pub_.publish(cmd);

    status.header.stamp = burrow_ros::toRosTime(now);
    status.header.frame_id = frames_.odom;
    status.mobility_mode = std::string(burrow::toString(mode_));
    status.safe_command = safe;
    status.state_age_s = state_age;
    status.command_age_s = command_age;
    status.cycles = cycles_;
    status.safe_cycles = safe_cycles_;
    const bool changed = status.status != last_status_ || status.mobility_mode != last_mode_;
    if (changed || !last_status_time_ || now - *last_status_time_ >= 1.0 / status_rate_hz_) {
      if (changed && status.status == "ok" && !last_status_.empty()) {
        ROS_INFO("controller_node: tracking the position target again (%s)",
                 status.mobility_mode.c_str());
      }
      status_pub_.publish(status);
      last_status_ = status.status;
      last_mode_ = status.mobility_mode;
      last_status_time_ = now;
    }
  }

  /// One step of the controller of the current mode; fills the controller's part of `status`.
  burrow::vehicle::RotorVector run(const burrow::PositionTarget& target,
                                   const burrow::vehicle::RigidBodyState& state, double dt,
                                   burrow_msgs::ControllerStatus& status) {
    if (mode_ == MobilityMode::Aerial) {
      const burrow::control::FlightCommand c = flight_.update(target, state, dt);
      burrow_ros::toMessage(c, status);
      return c.rotor_speed_radps;
    }
    const burrow::control::RollingCommand c = rolling_.update(target, state, dt);
    burrow_ros::toMessage(c, status);
    return c.rotor_speed_radps;
  }

  /// Position hold (x, y, z and heading in the odometry frame) where the vehicle was when the
  /// command went missing: hover in place flying, stop rolling.
  burrow::PositionTarget holdTarget(const burrow::vehicle::RigidBodyState& state) {
    if (!hold_) {
      burrow::PositionTarget t;
      t.mobility_mode = mode_;
      t.xy_control = burrow::ControlMode::Position;
      t.z_control = burrow::ControlMode::Position;
      t.xy_frame = burrow::Frame::Odometry;
      t.z_frame = burrow::ZFrame::Odometry;
      t.position = state.position_m;
      t.yaw = state.toState().yaw;
      hold_ = t;
    }
    return *hold_;
  }

  burrow_ros::FrameNames frames_;
  burrow_ros::ControllerSetup setup_;
  burrow::control::FlightController flight_;
  burrow::control::RollingController rolling_;
  MobilityMode mode_{MobilityMode::Ground};
  double rate_hz_{200.0};
  double max_state_age_s_{0.1};
  double max_command_age_s_{0.5};
  double status_rate_hz_{10.0};
  double max_speed_radps_{0.0};
  std::optional<burrow::vehicle::RigidBodyState> state_;
  std::string state_problem_, state_reason_;  ///< why the last odometry was rejected
  std::optional<burrow::PositionTarget> target_;
  std::optional<double> command_received_;        ///< ROS time the last target arrived [s]
  std::string command_problem_, command_reason_;  ///< why the last target was rejected
  std::optional<burrow::PositionTarget> hold_;    ///< the hold target while no command comes
  burrow::Clearance clearance_{};
  std::optional<double> last_cycle_;
  std::optional<double> last_status_time_;
  std::string last_status_, last_mode_;
  std::uint64_t cycles_{0}, safe_cycles_{0};
  ros::Publisher rotor_pub_, status_pub_;
  ros::Subscriber target_sub_, odom_sub_, mode_sub_, bottom_sub_, top_sub_;
  ros::Timer timer_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "controller");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    ControllerNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("controller_node: %s", e.what());
    return 2;
  }
  return 0;
}
