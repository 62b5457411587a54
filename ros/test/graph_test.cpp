// Integration tests against a real ROS master (run_with_master.sh starts and stops it): the nodes
// run as child processes and the test talks to them over topics and services.

#include <burrow_msgs/ControllerStatus.h>
#include <burrow_msgs/ExplorationStatus.h>
#include <burrow_msgs/MissionStatus.h>
#include <burrow_msgs/MobilityService.h>
#include <burrow_msgs/PlannerStatus.h>
#include <burrow_msgs/PositionTarget.h>
#include <burrow_msgs/RotorCommand.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/BatteryState.h>
#include <signal.h>
#include <std_msgs/String.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "burrow/cloud/synthetic_scan.hpp"
#include "burrow/core/transform.hpp"
#include "burrow_ros/conversions.hpp"

namespace {

using namespace std::chrono_literals;

/// A node run as a child process; stopped with SIGINT (then SIGKILL) when destroyed.
class Child {
 public:
  explicit Child(std::vector<std::string> argv) {
    pid_ = fork();
    if (pid_ == 0) {
      std::vector<char*> args;
      for (auto& a : argv) {
        args.push_back(a.data());
      }
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  /// True while the process runs.
  bool running() {
    if (pid_ <= 0) {
      return false;
    }
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    return true;
  }

  void stop() {
    if (pid_ <= 0) {
      return;
    }
    kill(pid_, SIGINT);
    for (int i = 0; i < 50; ++i) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(100ms);
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_{-1};
};

std::string node(const char* name) { return std::string(BURROW_ROS_NODE_DIR) + "/" + name; }

/// Spins until `done` or `timeout` of wall time.
bool spinUntil(const std::function<bool()>& done, std::chrono::duration<double> timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (ros::ok() && std::chrono::steady_clock::now() < end) {
    ros::spinOnce();
    if (done()) {
      return true;
    }
    std::this_thread::sleep_for(5ms);
  }
  ros::spinOnce();
  return done();
}

template <class M>
struct Latest {
  std::optional<M> msg;
  int count{0};
  ros::Subscriber sub;
  Latest(ros::NodeHandle& nh, const std::string& topic) {
    sub = nh.subscribe<M>(topic, 20, [this](const typename M::ConstPtr& m) {
      msg = *m;
      ++count;
    });
  }
};

bool connected(const ros::Publisher& pub) {
  return spinUntil([&] { return pub.getNumSubscribers() > 0; }, 20s);
}

/// Publishes 0.3 s of odometry ending at `now` at 100 Hz: standing still at `p`, heading `yaw`.
void publishOdometry(ros::Publisher& pub, const ros::Time& now, const burrow::Vec3& p, double yaw) {
  const burrow_ros::FrameNames frames;
  for (int i = 30; i >= 0; --i) {
    burrow::State s;
    s.stamp = now.toSec() - 0.01 * i;
    s.position = p;
    s.yaw = yaw;
    nav_msgs::Odometry msg;
    burrow_ros::toMessage(s, frames, msg);
    pub.publish(msg);
  }
}

sensor_msgs::PointCloud2 tunnelCloud(double stamp, const burrow::SyntheticScene& scene) {
  // The sensor 0.5 m above the tunnel floor; the cloud is in the sensor frame.
  const burrow::PointCloud cloud = burrow::syntheticScan(
      scene, burrow::makeYawTransform(0.0, burrow::Vec3(0.0, 0.0, 0.5)), {}, 1, stamp);
  sensor_msgs::PointCloud2 msg;
  burrow_ros::toMessage(cloud, "velodyne", msg);
  return msg;
}

/// A scan of `scene` from `T_world_sensor` (odometry = world), in the sensor frame.
sensor_msgs::PointCloud2 scanFrom(double stamp, const burrow::SyntheticScene& scene,
                                  const burrow::Transform3& T_world_sensor) {
  const burrow::PointCloud cloud = burrow::syntheticScan(scene, T_world_sensor, {}, 1, stamp);
  sensor_msgs::PointCloud2 msg;
  burrow_ros::toMessage(cloud, "velodyne", msg);
  return msg;
}

/// Continuous odometry at 100 Hz along a trajectory: each publish() sends the states from the last
/// one sent up to `now`, so a node's odometry never has a gap (a gap resets the maps).
class OdometryStream {
 public:
  OdometryStream(ros::Publisher& pub, std::function<burrow::Vec3(double)> position)
      : pub_(pub), position_(std::move(position)) {}
  void publish(const ros::Time& now) {
    const burrow_ros::FrameNames frames;
    double t = last_ > 0.0 ? last_ + 0.01 : now.toSec() - 0.3;
    for (; t <= now.toSec() + 1e-9; t += 0.01) {
      burrow::State s;
      s.stamp = t;
      s.position = position_(t);
      s.velocity = (position_(t + 0.005) - position_(t - 0.005)) / 0.01;
      nav_msgs::Odometry msg;
      burrow_ros::toMessage(s, frames, msg);
      pub_.publish(msg);
      last_ = t;
    }
  }
  [[nodiscard]] burrow::Vec3 at(double t) const { return position_(t); }

 private:
  ros::Publisher& pub_;
  std::function<burrow::Vec3(double)> position_;
  double last_{0.0};
};

/// Warnings a node logged on /rosout.
struct RosoutWarnings {
  std::vector<std::string> lines;
  ros::Subscriber sub;
  explicit RosoutWarnings(ros::NodeHandle& nh) {
    sub = nh.subscribe<rosgraph_msgs::Log>("/rosout", 100,
                                           [this](const rosgraph_msgs::Log::ConstPtr& m) {
                                             if (m->level >= rosgraph_msgs::Log::WARN) {
                                               lines.push_back(m->name + ": " + m->msg);
                                             }
                                           });
  }
  [[nodiscard]] bool has(const std::string& node, const std::string& words) const {
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) {
      return l.find(node) != std::string::npos && l.find(words) != std::string::npos;
    });
  }
};

class Graph : public ::testing::Test {
 protected:
  ros::NodeHandle nh;
};

TEST_F(Graph, CloudAndOdometryInSetpointMarkersAndStatusOut) {
  Child planner({node("local_planner_node"), "__name:=local_planner", "_max_cloud_age_s:=5.0"});
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 100);
  auto cloud = nh.advertise<sensor_msgs::PointCloud2>("cloud", 2);
  Latest<burrow_msgs::PositionTarget> target(nh, "position_target");
  Latest<burrow_msgs::PlannerStatus> status(nh, "planner_status");
  Latest<visualization_msgs::MarkerArray> markers(nh, "primitives");
  Latest<sensor_msgs::PointCloud2> processed(nh, "processed_cloud");
  Latest<geometry_msgs::TwistStamped> twist(nh, "cmd_vel");
  ASSERT_TRUE(connected(odom));
  ASSERT_TRUE(connected(cloud));
  ASSERT_TRUE(spinUntil(
      [&] { return markers.sub.getNumPublishers() > 0 && processed.sub.getNumPublishers() > 0; },
      20s));
  std::this_thread::sleep_for(300ms);  // let the node's subscriber links settle

  burrow::SyntheticScene scene;
  scene.tunnel_width_m = 3.0;
  scene.boxes.push_back(
      {burrow::Vec3(1.4, -0.4, 0.0), burrow::Vec3(1.8, 0.4, 2.0)});  // an obstacle ahead
  const burrow::Vec3 p(0.0, 0.0, 0.5);
  ASSERT_TRUE(spinUntil(
      [&] {
        const ros::Time now = ros::Time::now();
        publishOdometry(odom, now, p, 0.0);
        cloud.publish(tunnelCloud(now.toSec() - 0.05, scene));
        return spinUntil([&] { return target.msg && markers.msg && processed.msg && twist.msg; },
                         2s);
      },
      30s));
  ASSERT_TRUE(spinUntil([&] { return status.msg.has_value(); }, 5s)) << "planner_status";
  EXPECT_EQ(status.msg->status, burrow_msgs::PlannerStatus::RUNNING) << status.msg->reason;
  EXPECT_EQ(status.msg->cloud_status, "usable");
  EXPECT_GT(status.msg->primitives, 0U);
  EXPECT_GT(status.msg->collision, 0U);  // the obstacle
  EXPECT_GT(status.msg->free + status.msg->near_collision, 0U);

  EXPECT_EQ(target.msg->header.frame_id, "odom");
  EXPECT_EQ(target.msg->xy_frame, burrow_msgs::PositionTarget::FRAME_ODOMETRY);
  EXPECT_EQ(target.msg->mobility_mode, burrow_msgs::PositionTarget::MOBILITY_GROUND);
  EXPECT_TRUE(std::isfinite(target.msg->position.x));

  ASSERT_EQ(markers.msg->markers.size(), 3U);
  const auto& all = markers.msg->markers[0];
  EXPECT_EQ(all.header.frame_id, "odom");
  EXPECT_EQ(all.ns, "primitives");
  ASSERT_FALSE(all.colors.empty());
  bool red = false, blue = false;
  for (const auto& c : all.colors) {
    red = red || (c.r > 0.9F && c.g < 0.1F && c.b < 0.1F);
    blue = blue || (c.b > 0.9F && c.r < 0.2F);
  }
  EXPECT_TRUE(red) << "primitives into the obstacle are red";
  EXPECT_TRUE(blue) << "free primitives are blue";
  EXPECT_EQ(markers.msg->markers[1].ns, "selected");
  EXPECT_EQ(markers.msg->markers[1].action, visualization_msgs::Marker::ADD);

  EXPECT_EQ(processed.msg->header.frame_id, "odom");
  EXPECT_GT(processed.msg->width, 0U);
  EXPECT_EQ(twist.msg->header.frame_id, "base_stabilized");
  EXPECT_TRUE(planner.running());
}

TEST_F(Graph, BodyFrameGoalFollowsTheTunnel) {
  Child planner({node("local_planner_node"), "__name:=local_planner", "_max_cloud_age_s:=5.0"});
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 100);
  auto cloud = nh.advertise<sensor_msgs::PointCloud2>("cloud", 2);
  auto goal = nh.advertise<geometry_msgs::PoseStamped>("goal", 2, /*latch=*/true);
  Latest<burrow_msgs::PositionTarget> target(nh, "position_target");
  ASSERT_TRUE(connected(odom));
  ASSERT_TRUE(connected(cloud));
  ASSERT_TRUE(connected(goal));
  std::this_thread::sleep_for(300ms);
  // A goal far behind in the odometry frame first, then the body-frame goal that replaces it.
  geometry_msgs::PoseStamped g;
  g.header.frame_id = "base_link";
  g.pose.position.x = 1.0;
  g.pose.orientation.w = 1.0;
  goal.publish(g);
  std::this_thread::sleep_for(200ms);

  // The vehicle heads +y in the odometry frame; the tunnel runs along its heading (the cloud is
  // in the sensor frame). Wall following must move it along +y, whatever the odometry frame.
  burrow::SyntheticScene scene;
  scene.tunnel_width_m = 2.0;
  const burrow::Vec3 p(5.0, 3.0, 0.5);
  const double yaw = M_PI / 2;
  ASSERT_TRUE(spinUntil(
      [&] {
        const ros::Time now = ros::Time::now();
        publishOdometry(odom, now, p, yaw);
        cloud.publish(tunnelCloud(now.toSec() - 0.05, scene));
        return spinUntil([&] { return target.msg.has_value(); }, 2s);
      },
      30s));
  EXPECT_EQ(target.msg->header.frame_id, "odom");
  if (target.msg->xy_control == burrow_msgs::PositionTarget::CONTROL_VELOCITY) {
    // Tracking (the library's default): the command follows the selected primitive from where
    // the vehicle is, starting at its (zero) velocity. Let half a second of it pass with no new
    // cloud: the primitive's velocity then shows the direction.
    const auto until = std::chrono::steady_clock::now() + 500ms;
    while (std::chrono::steady_clock::now() < until) {
      publishOdometry(odom, ros::Time::now(), p, yaw);
      ros::spinOnce();
      std::this_thread::sleep_for(10ms);
    }
    EXPECT_GT(target.msg->velocity.y, 0.2) << "moves along the tunnel (+y)";
    EXPECT_LT(std::abs(target.msg->velocity.x), 0.5 * std::abs(target.msg->velocity.y))
        << "stays between the walls";
  } else {
    EXPECT_GT(target.msg->position.y, p.y() + 0.5) << "moves along the tunnel (+y)";
    EXPECT_NEAR(target.msg->position.x, p.x(), 0.5) << "stays between the walls";
  }
  EXPECT_NEAR(target.msg->yaw, yaw, 0.5);
}

TEST_F(Graph, MalformedMessagesAreSkippedNotFatal) {
  Child planner({node("local_planner_node"), "__name:=local_planner", "_max_cloud_age_s:=1.0"});
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 100);
  auto cloud = nh.advertise<sensor_msgs::PointCloud2>("cloud", 10);
  Latest<burrow_msgs::PlannerStatus> status(nh, "planner_status");
  ASSERT_TRUE(connected(odom));
  ASSERT_TRUE(connected(cloud));
  ASSERT_TRUE(spinUntil([&] { return status.sub.getNumPublishers() > 0; }, 20s));
  std::this_thread::sleep_for(300ms);

  auto expectRejected = [&](const sensor_msgs::PointCloud2& msg, const std::string& words) {
    const int before = status.count;
    cloud.publish(msg);
    ASSERT_TRUE(spinUntil([&] { return status.count > before; }, 10s)) << words;
    EXPECT_EQ(status.msg->status, burrow_msgs::PlannerStatus::WAITING);
    EXPECT_EQ(status.msg->cloud_status, "rejected");
    EXPECT_NE(status.msg->reason.find(words), std::string::npos) << status.msg->reason;
  };
  burrow::SyntheticScene scene;
  const ros::Time now = ros::Time::now();
  // NaN pose and wrong frame: skipped (logged), the node lives on.
  nav_msgs::Odometry bad;
  burrow_ros::toMessage(burrow::State{.stamp = now.toSec()}, {}, bad);
  bad.pose.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  odom.publish(bad);
  bad.pose.pose.position.x = 0.0;
  bad.header.frame_id = "map";
  odom.publish(bad);

  sensor_msgs::PointCloud2 no_fields;
  no_fields.header.stamp = now;
  no_fields.width = 100;
  no_fields.height = 1;
  no_fields.point_step = 16;
  no_fields.data.resize(1600);
  expectRejected(no_fields, "lacks x, y, z");

  auto empty = tunnelCloud(now.toSec(), scene);
  empty.width = 0;
  empty.data.clear();
  expectRejected(empty, "empty");

  auto truncated = tunnelCloud(now.toSec(), scene);
  truncated.data.resize(truncated.data.size() / 2);
  expectRejected(truncated, "bytes");

  expectRejected(tunnelCloud(now.toSec() - 30.0, scene), "stale");

  // A good cloud with no odometry yet at its stamp: Waiting with the lookup reason, not rejected.
  // Then with odometry: Running. The node survived all of it.
  ASSERT_TRUE(spinUntil(
      [&] {
        const ros::Time t = ros::Time::now();
        publishOdometry(odom, t, burrow::Vec3(0, 0, 0.5), 0.0);
        const int before = status.count;
        cloud.publish(tunnelCloud(t.toSec() - 0.05, scene));
        return spinUntil([&] { return status.count > before; }, 2s) &&
               status.msg->status == burrow_msgs::PlannerStatus::RUNNING;
      },
      30s));
  EXPECT_TRUE(planner.running());
}

TEST_F(Graph, MobilityServicesAllowAndRefuseTransitions) {
  Child services({node("mobility_services_node"), "__name:=mobility_services"});
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 10);
  Latest<geometry_msgs::PoseStamped> goal(nh, "goal");
  Latest<std_msgs::String> mobility(nh, "mobility_mode");
  Latest<std_msgs::String> mode(nh, "mobility_services/mode");
  ASSERT_TRUE(ros::service::waitForService("mobility_services/take_off", ros::Duration(20.0)));
  ASSERT_TRUE(connected(odom));

  auto call = [&](const std::string& name, burrow_msgs::MobilityService& srv) {
    return ros::service::call("mobility_services/" + name, srv);
  };
  burrow_msgs::MobilityService srv;
  // Idle -> Drive forward: allowed.
  ASSERT_TRUE(call("drive_forward", srv));
  EXPECT_TRUE(srv.response.accepted) << srv.response.reason;
  EXPECT_EQ(srv.response.status, "started");
  EXPECT_EQ(srv.response.from_mode, "idle");
  EXPECT_EQ(srv.response.to_mode, "drive_forward");
  // Drive forward -> Hover: refused, with the reason; the mode stays.
  srv = {};
  ASSERT_TRUE(call("hover", srv));
  EXPECT_FALSE(srv.response.accepted);
  EXPECT_EQ(srv.response.status, "refused");
  EXPECT_FALSE(srv.response.reason.empty());
  EXPECT_EQ(srv.response.from_mode, "drive_forward");
  // Drive forward -> Take off: allowed; Take off -> Drive to: refused.
  srv = {};
  srv.request.takeoff_height = 1.2;
  ASSERT_TRUE(call("take_off", srv));
  EXPECT_TRUE(srv.response.accepted) << srv.response.reason;
  srv = {};
  srv.request.target.x = 3.0;
  ASSERT_TRUE(call("drive_to", srv));
  EXPECT_FALSE(srv.response.accepted);
  EXPECT_EQ(srv.response.from_mode, "take_off");
  // A malformed request: invalid, the mode stays.
  srv = {};
  srv.request.z_frame = "sideways";
  ASSERT_TRUE(call("fly_to", srv));
  EXPECT_FALSE(srv.response.accepted);
  EXPECT_EQ(srv.response.status, "invalid");
  ASSERT_TRUE(spinUntil([&] { return mode.msg && mode.msg->data == "take_off"; }, 10s));
  ASSERT_TRUE(spinUntil([&] { return mobility.msg && mobility.msg->data == "aerial"; }, 10s));

  // Goals are published at 30 Hz once odometry arrives (a generous lower bound: no speed claims).
  const burrow_ros::FrameNames frames;
  const auto start = std::chrono::steady_clock::now();
  int first = -1;
  ASSERT_TRUE(spinUntil(
      [&] {
        burrow::State s;
        s.stamp = ros::Time::now().toSec();
        s.position = {0, 0, 0.2};
        nav_msgs::Odometry m;
        burrow_ros::toMessage(s, frames, m);
        odom.publish(m);
        if (goal.count > 0 && first < 0) {
          first = goal.count;
        }
        return first >= 0 && goal.count >= first + 10;
      },
      30s));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 30s);
  EXPECT_TRUE(goal.msg->header.frame_id == "odom" || goal.msg->header.frame_id == "base_stabilized")
      << goal.msg->header.frame_id;
  EXPECT_TRUE(services.running());
}

TEST_F(Graph, LocalMapperPublishesTheOccupiedVoxels) {
  Child mapper({node("local_mapper_node"), "__name:=local_mapper", "_publish_rate_hz:=5.0"});
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 100);
  auto cloud = nh.advertise<sensor_msgs::PointCloud2>("cloud", 2);
  Latest<sensor_msgs::PointCloud2> occupied(nh, "local_map/occupied");
  ASSERT_TRUE(connected(odom));
  ASSERT_TRUE(connected(cloud));
  std::this_thread::sleep_for(300ms);
  burrow::SyntheticScene scene;
  scene.tunnel_width_m = 2.0;
  ASSERT_TRUE(spinUntil(
      [&] {
        const ros::Time now = ros::Time::now();
        publishOdometry(odom, now, burrow::Vec3(0, 0, 0.5), 0.0);
        cloud.publish(tunnelCloud(now.toSec() - 0.05, scene));
        return spinUntil([&] { return occupied.msg && occupied.msg->width > 0; }, 1s);
      },
      30s));
  EXPECT_EQ(occupied.msg->header.frame_id, "odom");
  // Voxel centres on the walls at y = +-1 m.
  const auto* data = occupied.msg->data.data();
  int on_walls = 0;
  for (std::uint32_t i = 0; i < occupied.msg->width; ++i) {
    float y = 0.0F;
    std::memcpy(&y, data + i * occupied.msg->point_step + 4, 4);
    on_walls += std::abs(std::abs(y) - 1.0F) < 0.25F;
  }
  EXPECT_GT(on_walls, 10);
  EXPECT_TRUE(mapper.running());
}

TEST_F(Graph, MidLevelPlannerPlansAPathAndHandsTheGoalToThePlanner) {
  // A 3 m wide tunnel along +x; the vehicle rolls at x = 0 (body origin 0.2 m above the floor, the
  // LIDAR at the body origin); the mission goal 6 m ahead on the floor.
  Child mid({node("mid_level_planner_node"), "__name:=mid_level_planner", "_rate_hz:=5.0",
             "_max_cloud_age_s:=5.0", "_floor_z_m:=0.0", "_ceiling_z_m:=3.0"});
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 200);
  auto cloud = nh.advertise<sensor_msgs::PointCloud2>("cloud", 2);
  auto mission_goal = nh.advertise<geometry_msgs::PoseStamped>("mission_goal", 2, /*latch=*/true);
  auto relayed = nh.advertise<burrow_msgs::PositionTarget>("planner_target", 2);
  Latest<nav_msgs::Path> path(nh, "mid_level_planner/path");
  Latest<geometry_msgs::PoseStamped> goal(nh, "goal");
  Latest<std_msgs::String> mobility(nh, "mobility_mode");
  Latest<std_msgs::String> mode(nh, "mid_level_planner/mode");
  Latest<burrow_msgs::MissionStatus> status(nh, "mid_level_planner/status");
  Latest<burrow_msgs::PositionTarget> target(nh, "position_target");
  ASSERT_TRUE(connected(odom));
  ASSERT_TRUE(connected(cloud));
  ASSERT_TRUE(connected(mission_goal));
  ASSERT_TRUE(connected(relayed));
  ASSERT_TRUE(spinUntil([&] { return mode.msg.has_value(); }, 20s)) << "latched ~mode";
  EXPECT_EQ(mode.msg->data, "idle");
  std::this_thread::sleep_for(300ms);

  geometry_msgs::PoseStamped g;
  g.header.frame_id = "odom";
  g.header.stamp = ros::Time::now();
  g.pose.position.x = 6.0;
  g.pose.position.z = 0.3;
  g.pose.orientation.w = 1.0;
  mission_goal.publish(g);

  burrow::SyntheticScene scene;
  scene.tunnel_width_m = 3.0;
  const burrow::Vec3 p(0.0, 0.0, 0.2);
  OdometryStream stream(odom, [&](double) { return p; });
  ASSERT_TRUE(spinUntil(
      [&] {
        const ros::Time now = ros::Time::now();
        stream.publish(now);
        cloud.publish(scanFrom(now.toSec() - 0.02, scene, burrow::makeYawTransform(0.0, p)));
        return spinUntil([&] { return path.msg && !path.msg->poses.empty() && goal.msg; }, 100ms);
      },
      60s))
      << "no path and goal; mode " << (mode.msg ? mode.msg->data : std::string("none"))
      << ", stuck: " << (status.msg ? status.msg->stuck_reason : std::string("no status"));

  // The A* path: odometry frame, from the vehicle along the tunnel to the goal.
  EXPECT_EQ(path.msg->header.frame_id, "odom");
  ASSERT_GE(path.msg->poses.size(), 2U);
  const auto& first = path.msg->poses.front().pose.position;
  const auto& last = path.msg->poses.back().pose.position;
  EXPECT_NEAR(first.x, p.x(), 0.3);
  EXPECT_NEAR(first.y, p.y(), 0.3);
  EXPECT_NEAR(last.x, 6.0, 0.5);
  EXPECT_NEAR(last.y, 0.0, 0.5);
  for (const auto& pose : path.msg->poses) {
    EXPECT_LT(std::abs(pose.pose.position.y), 1.5) << "inside the tunnel";
  }
  // Rolling along the floor: Drive to a waypoint ahead on the path, handed to the local planner.
  ASSERT_TRUE(spinUntil([&] { return mode.msg->data == "drive_to"; }, 5s)) << mode.msg->data;
  ASSERT_TRUE(spinUntil([&] { return mobility.msg.has_value(); }, 5s)) << "mobility_mode";
  EXPECT_EQ(mobility.msg->data, "ground");
  EXPECT_EQ(goal.msg->header.frame_id, "odom");
  EXPECT_GT(goal.msg->pose.position.x, 0.5);
  EXPECT_LT(goal.msg->pose.position.x, 6.5);
  EXPECT_LT(std::abs(goal.msg->pose.position.y), 1.0);
  // The status goes out last in a cycle, on its own connection: wait for the cycle's one.
  ASSERT_TRUE(spinUntil([&] { return status.msg && status.msg->service_mode == "drive_to"; }, 5s))
      << (status.msg ? status.msg->service_mode : std::string("no status"));
  EXPECT_TRUE(status.msg->use_planner);
  EXPECT_FALSE(status.msg->stuck) << status.msg->stuck_reason;
  // No direct setpoint while the local planner is in charge (Idle before the first path may
  // have sent hold setpoints).
  const int direct_before = target.count;
  const int status_before = status.count;
  spinUntil(
      [&] {
        const ros::Time now = ros::Time::now();
        stream.publish(now);
        cloud.publish(scanFrom(now.toSec() - 0.02, scene, burrow::makeYawTransform(0.0, p)));
        return spinUntil([] { return false; }, 100ms);
      },
      1s);
  EXPECT_GE(status.count, status_before + 3) << "cycles at ~rate_hz";
  EXPECT_TRUE(status.msg->use_planner);
  EXPECT_EQ(target.count, direct_before);

  // The local planner's setpoint is relayed to the controller while it is in charge.
  burrow_msgs::PositionTarget relay;
  relay.header.stamp = ros::Time::now();
  relay.header.frame_id = "odom";
  relay.position.x = 1.25;
  ASSERT_TRUE(spinUntil(
      [&] {
        relayed.publish(relay);
        return spinUntil([&] { return target.msg.has_value(); }, 200ms);
      },
      10s));
  EXPECT_DOUBLE_EQ(target.msg->position.x, 1.25);
  EXPECT_TRUE(mid.running());
}

TEST_F(Graph, TerrainNodePublishesTheTraversabilityGrid) {
  Child terrain({node("terrain_node"), "__name:=terrain", "_publish_rate_hz:=4.0"});
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 200);
  auto cloud = nh.advertise<sensor_msgs::PointCloud2>("cloud", 2);
  Latest<nav_msgs::OccupancyGrid> grid(nh, "terrain/traversability");
  Latest<sensor_msgs::PointCloud2> cells(nh, "terrain/cells");
  ASSERT_TRUE(connected(odom));
  ASSERT_TRUE(connected(cloud));
  std::this_thread::sleep_for(300ms);

  // Flat ground (a 30 m wide tunnel: its walls are outside the +-5 m window). The vehicle stands
  // at the origin and bobs 0.4-0.6 m above the floor, so the rings sweep across the cells (one
  // ring through a cell is no plane); it never sees the floor within ~1.4 m nor beyond ~7 m.
  burrow::SyntheticScene scene;
  scene.tunnel_width_m = 30.0;
  scene.tunnel_height_m = 6.0;
  OdometryStream stream(odom, [](double t) {
    return burrow::Vec3(0.0, 0.0, 0.5 + 0.1 * std::sin(2.0 * M_PI * t / 1.5));
  });
  auto easyCells = [&] {
    return grid.msg ? std::count(grid.msg->data.begin(), grid.msg->data.end(), 0) : 0;
  };
  ASSERT_TRUE(spinUntil(
      [&] {
        const ros::Time now = ros::Time::now();
        stream.publish(now);
        const double t = now.toSec() - 0.02;
        cloud.publish(scanFrom(t, scene, burrow::makeYawTransform(0.0, stream.at(t))));
        return spinUntil([&] { return easyCells() > 200 && cells.msg; }, 100ms);
      },
      60s))
      << "easy cells: " << easyCells();

  const auto& info = grid.msg->info;
  EXPECT_EQ(grid.msg->header.frame_id, "odom");
  EXPECT_NEAR(info.resolution, 0.2, 1e-6);
  ASSERT_EQ(grid.msg->data.size(), static_cast<std::size_t>(info.width) * info.height);
  EXPECT_NEAR(info.origin.position.z, 0.0, 0.05) << "drawn at the floor";
  int unknown = 0, untraversable = 0, other = 0;
  for (std::uint32_t row = 0; row < info.height; ++row) {
    for (std::uint32_t col = 0; col < info.width; ++col) {
      const std::int8_t v = grid.msg->data[row * info.width + col];
      const double x = info.origin.position.x + (col + 0.5) * info.resolution;
      const double y = info.origin.position.y + (row + 0.5) * info.resolution;
      const double r = std::hypot(x, y);
      if (v == 0) {
        EXPECT_GT(r, 1.2) << "easy cell at (" << x << ", " << y << ") in the blind zone";
        EXPECT_LT(r, 7.2) << "easy cell at (" << x << ", " << y << ") beyond the rings";
      }
      unknown += v == -1;
      untraversable += v == 100;
      other += v != -1 && v != 0 && v != 50 && v != 100;
      if (r < 0.8 || r > 7.4) {
        EXPECT_EQ(v, -1) << "never observed: (" << x << ", " << y << ")";
      }
    }
  }
  EXPECT_GT(unknown, 100);
  EXPECT_EQ(untraversable, 0) << "flat floor";
  EXPECT_EQ(other, 0);

  // The cells cloud: a point per cell with ground points, fields as documented; easy cells lie on
  // the floor.
  ASSERT_EQ(cells.msg->fields.size(), 8U);
  const char* names[] = {"x", "y", "z", "elevation", "roughness", "slope", "class", "cost"};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(cells.msg->fields[i].name, names[i]);
    EXPECT_EQ(cells.msg->fields[i].offset, 4 * i);
  }
  ASSERT_GT(cells.msg->width, 0U);
  int easy_points = 0;
  for (std::uint32_t i = 0; i < cells.msg->width; ++i) {
    float v[8];
    std::memcpy(v, cells.msg->data.data() + i * cells.msg->point_step, sizeof v);
    if (v[6] == 1.0F) {
      ++easy_points;
      EXPECT_NEAR(v[2], 0.0, 0.02);
      EXPECT_NEAR(v[5], 0.0, 0.05) << "slope";
      EXPECT_EQ(v[7], 0.0F) << "cost";
    }
  }
  EXPECT_GT(easy_points, 100);
  EXPECT_TRUE(terrain.running());
}

TEST_F(Graph, HybridNodesLogAndSkipMalformedInput) {
  Child mid({node("mid_level_planner_node"), "__name:=mid_level_planner", "_rate_hz:=5.0",
             "_max_cloud_age_s:=5.0"});
  Child terrain({node("terrain_node"), "__name:=terrain", "_publish_rate_hz:=4.0"});
  RosoutWarnings warnings(nh);
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 200);
  auto cloud = nh.advertise<sensor_msgs::PointCloud2>("cloud", 10);
  auto mission_goal = nh.advertise<geometry_msgs::PoseStamped>("mission_goal", 2);
  Latest<burrow_msgs::MissionStatus> status(nh, "mid_level_planner/status");
  Latest<nav_msgs::OccupancyGrid> grid(nh, "terrain/traversability");
  ASSERT_TRUE(spinUntil([&] { return odom.getNumSubscribers() >= 2; }, 20s));
  ASSERT_TRUE(spinUntil([&] { return cloud.getNumSubscribers() >= 2; }, 20s));
  ASSERT_TRUE(connected(mission_goal));
  ASSERT_TRUE(spinUntil([&] { return warnings.sub.getNumPublishers() >= 3; }, 20s));
  std::this_thread::sleep_for(300ms);

  const ros::Time now = ros::Time::now();
  nav_msgs::Odometry bad;
  burrow_ros::toMessage(burrow::State{.stamp = now.toSec()}, {}, bad);
  bad.pose.pose.position.y = std::numeric_limits<double>::quiet_NaN();
  burrow::SyntheticScene scene;
  auto empty = tunnelCloud(now.toSec(), scene);
  empty.width = 0;
  empty.data.clear();
  geometry_msgs::PoseStamped nan_goal;
  nan_goal.header.frame_id = "odom";
  nan_goal.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(spinUntil(
      [&] {
        odom.publish(bad);
        cloud.publish(empty);
        mission_goal.publish(nan_goal);
        return spinUntil(
            [&] {
              return warnings.has("mid_level_planner",
                                  "odometry skipped: odometry pose is not finite") &&
                     warnings.has("mid_level_planner", "cloud skipped: empty cloud") &&
                     warnings.has("mid_level_planner",
                                  "mission goal skipped: goal position is not finite") &&
                     warnings.has("terrain", "odometry skipped: odometry pose is not finite") &&
                     warnings.has("terrain", "cloud skipped: empty cloud");
            },
            1s);
      },
      30s))
      << "warnings seen: " << warnings.lines.size();
  EXPECT_TRUE(mid.running());
  EXPECT_TRUE(terrain.running());
  // Nothing was accepted: no goal, so no mission cycle; no scan, so no grid.
  ros::Duration(0.5).sleep();
  ros::spinOnce();
  EXPECT_FALSE(status.msg.has_value());
  EXPECT_FALSE(grid.msg.has_value());

  // Good input afterwards is processed as usual.
  geometry_msgs::PoseStamped g;
  g.header.frame_id = "odom";
  g.pose.position.x = 4.0;
  g.pose.orientation.w = 1.0;
  mission_goal.publish(g);
  OdometryStream stream(odom, [](double) { return burrow::Vec3(0.0, 0.0, 0.5); });
  ASSERT_TRUE(spinUntil(
      [&] {
        const ros::Time t = ros::Time::now();
        stream.publish(t);
        cloud.publish(tunnelCloud(t.toSec() - 0.02, scene));
        return spinUntil([&] { return status.msg && grid.msg; }, 100ms);
      },
      30s));
  EXPECT_TRUE(mid.running());
  EXPECT_TRUE(terrain.running());
}

#ifdef BURROW_ROS_HAS_CONTROL
TEST_F(Graph, ControllerNodeHoldsASafeCommandUntilStateAndTargetAreFresh) {
  Child controller({node("controller_node"), "__name:=controller", "_rate_hz:=100.0",
                    "_max_state_age_s:=0.2", "_max_command_age_s:=0.3", "_status_rate_hz:=20.0",
                    "_mobility_mode:=aerial"});
  RosoutWarnings warnings(nh);
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 200);
  auto target_pub = nh.advertise<burrow_msgs::PositionTarget>("position_target", 10);
  auto mode_pub = nh.advertise<std_msgs::String>("mobility_mode", 1, /*latch=*/true);
  Latest<burrow_msgs::RotorCommand> rotors(nh, "rotor_command");
  Latest<burrow_msgs::ControllerStatus> status(nh, "controller/status");
  ASSERT_TRUE(connected(odom));
  ASSERT_TRUE(connected(target_pub));
  ASSERT_TRUE(connected(mode_pub));
  std::this_thread::sleep_for(300ms);
  const burrow::vehicle::MultirotorParams vehicle;  // the node's defaults
  const double hover = vehicle.hoverRotorSpeedRadps();

  // Nothing yet: every rotor at hover speed (the flight controller's answer to no state), said so.
  ASSERT_TRUE(spinUntil([&] { return rotors.msg && status.msg; }, 20s));
  EXPECT_TRUE(rotors.msg->safe_command);
  EXPECT_EQ(status.msg->status, "no_state");
  EXPECT_TRUE(status.msg->safe_command);
  EXPECT_EQ(status.msg->mobility_mode, "aerial");
  EXPECT_EQ(rotors.msg->mobility_mode, burrow_msgs::RotorCommand::MOBILITY_AERIAL);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(rotors.msg->rotor_speed_radps[i], hover, 1e-6 * hover);
    EXPECT_GT(rotors.msg->throttle[i], 0.0);
    EXPECT_LT(rotors.msg->throttle[i], 1.0);
  }
  ASSERT_TRUE(spinUntil([&] { return warnings.has("controller", "safe command (no_state)"); }, 5s));

  // Fresh odometry, hovering at 1 m, but no target: hold where it is.
  const burrow::Vec3 p(0.0, 0.0, 1.0);
  OdometryStream stream(odom, [&](double) { return p; });
  const auto feed = [&](const std::function<bool()>& done, std::chrono::duration<double> timeout,
                        const std::function<void()>& also) {
    return spinUntil(
        [&] {
          stream.publish(ros::Time::now());
          also();
          return spinUntil(done, 20ms);
        },
        timeout);
  };
  const auto nothing = [] {};
  ASSERT_TRUE(feed([&] { return status.msg->status == "no_command"; }, 10s, nothing))
      << status.msg->status;
  EXPECT_TRUE(status.msg->safe_command);
  EXPECT_GE(status.msg->state_age_s, 0.0);
  EXPECT_LT(status.msg->state_age_s, 0.2);
  EXPECT_LT(status.msg->command_age_s, 0.0) << "none yet";

  // A target 1 m above: the controller tracks it, all four rotors above hover speed.
  burrow_msgs::PositionTarget climb;
  climb.header.frame_id = "odom";
  climb.mobility_mode = burrow_msgs::PositionTarget::MOBILITY_AERIAL;
  climb.xy_frame = burrow_msgs::PositionTarget::FRAME_ODOMETRY;
  climb.z_frame = burrow_msgs::PositionTarget::Z_ODOMETRY;
  climb.position.z = 2.0;
  const auto send_climb = [&] {
    climb.header.stamp = ros::Time::now();
    target_pub.publish(climb);
  };
  ASSERT_TRUE(feed([&] { return status.msg->status == "ok" && !rotors.msg->safe_command; }, 10s,
                   send_climb))
      << status.msg->status << ": " << status.msg->reason;
  EXPECT_FALSE(status.msg->safe_command);
  EXPECT_GT(status.msg->velocity_setpoint.z, 0.0) << "climbs";
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(rotors.msg->rotor_speed_radps[i], hover) << "rotor " << i;
  }
  const auto ok_cycles = status.msg->cycles;

  // The target stops coming: after ~max_command_age_s it holds the position again.
  ASSERT_TRUE(feed([&] { return status.msg->status == "stale_command"; }, 5s, nothing))
      << status.msg->status;
  EXPECT_TRUE(rotors.msg->safe_command);
  EXPECT_GT(status.msg->cycles, ok_cycles);
  EXPECT_GT(status.msg->safe_cycles, 0U);

  // NaN odometry: no tracking on it, the safe command at once.
  nav_msgs::Odometry nan_odom;
  burrow_ros::toMessage(burrow::State{.stamp = ros::Time::now().toSec(), .position = p}, {},
                        nan_odom);
  nan_odom.pose.pose.position.z = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(spinUntil(
      [&] {
        send_climb();
        nan_odom.header.stamp = ros::Time::now();
        odom.publish(nan_odom);
        return spinUntil([&] { return status.msg->status == "bad_state"; }, 50ms);
      },
      5s))
      << status.msg->status;
  EXPECT_TRUE(rotors.msg->safe_command);
  EXPECT_NE(status.msg->reason.find("not finite"), std::string::npos) << status.msg->reason;
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(rotors.msg->rotor_speed_radps[i]));
  }
  // Good odometry again: tracking resumes. Then the odometry stops (the target still comes):
  // after ~max_state_age_s the state is stale.
  ASSERT_TRUE(feed([&] { return status.msg->status == "ok"; }, 10s, send_climb))
      << status.msg->status;
  ASSERT_TRUE(spinUntil(
      [&] {
        send_climb();
        return spinUntil([&] { return status.msg->status == "stale_state"; }, 20ms);
      },
      5s))
      << status.msg->status;
  EXPECT_TRUE(rotors.msg->safe_command);
  EXPECT_GT(status.msg->state_age_s, 0.2);

  // Rolling (the mobility services' mode): the rolling controller drives to a target ahead.
  std_msgs::String ground;
  ground.data = "ground";
  mode_pub.publish(ground);
  const burrow::Vec3 floor(0.0, 0.0, 0.2);
  OdometryStream rolling_stream(odom, [&](double) { return floor; });
  burrow_msgs::PositionTarget ahead = climb;
  ahead.mobility_mode = burrow_msgs::PositionTarget::MOBILITY_GROUND;
  ahead.position.x = 3.0;
  ahead.position.z = 0.2;
  ASSERT_TRUE(spinUntil(
      [&] {
        rolling_stream.publish(ros::Time::now());
        ahead.header.stamp = ros::Time::now();
        target_pub.publish(ahead);
        return spinUntil(
            [&] {
              return status.msg->mobility_mode == "ground" && status.msg->status == "ok" &&
                     rotors.msg->mobility_mode == burrow_msgs::RotorCommand::MOBILITY_GROUND;
            },
            20ms);
      },
      10s))
      << status.msg->mobility_mode << " " << status.msg->status;
  EXPECT_GT(status.msg->velocity_setpoint.x, 0.0) << "rolls forward";
  EXPECT_FALSE(rotors.msg->safe_command);
  EXPECT_TRUE(controller.running());
}

TEST_F(Graph, ControllerNodeRejectsBadParameters) {
  // A clear error naming the parameter, and the node exits instead of flying with it.
  Child bad({node("controller_node"), "__name:=controller_bad", "_flight/max_tilt_rad:=2.0"});
  const bool exited = spinUntil([&] { return !bad.running(); }, 20s);
  EXPECT_TRUE(exited);
  Child bad_rate({node("controller_node"), "__name:=controller_rate", "_rate_hz:=-5"});
  EXPECT_TRUE(spinUntil([&] { return !bad_rate.running(); }, 20s));
}

#endif

#ifdef BURROW_ROS_HAS_EXPLORATION
TEST_F(Graph, MissionNodeExploresTheTunnelAndShowsTheFrontiers) {
  Child mission({node("mission_node"), "__name:=mission", "_rate_hz:=5.0", "_max_cloud_age_s:=5.0",
                 "_explorer/replan_period_s:=0.0", "_explorer/map/max_range_m:=10.0"});
  auto odom = nh.advertise<nav_msgs::Odometry>("odometry", 200);
  auto cloud = nh.advertise<sensor_msgs::PointCloud2>("cloud", 2);
  auto battery = nh.advertise<sensor_msgs::BatteryState>("battery", 2);
  auto command = nh.advertise<std_msgs::String>("mission/command", 2);
  Latest<geometry_msgs::PoseStamped> goal(nh, "mission_goal");
  Latest<burrow_msgs::ExplorationStatus> status(nh, "mission/status");
  Latest<visualization_msgs::MarkerArray> frontiers(nh, "mission/frontiers");
  std::vector<std::string> behaviours;
  auto behaviour_sub = nh.subscribe<std_msgs::String>(
      "mission/behaviour", 20,
      [&](const std_msgs::String::ConstPtr& m) { behaviours.push_back(m->data); });
  ASSERT_TRUE(connected(odom));
  ASSERT_TRUE(connected(cloud));
  ASSERT_TRUE(connected(battery));
  ASSERT_TRUE(connected(command));
  ASSERT_TRUE(spinUntil([&] { return !behaviours.empty(); }, 20s)) << "latched ~behaviour";
  EXPECT_EQ(behaviours.front(), "start");
  std::this_thread::sleep_for(300ms);

  // The vehicle stands at the base in a 3 m wide tunnel along x, the LIDAR 0.5 m above the floor.
  // A dome of beams (+-80 deg) sees the floor and the roof around the vehicle, so the only
  // frontiers are down the tunnel, where the map's range ends (a VLP-16's +-15 deg would leave
  // unknown cells just above the vehicle: a frontier 1 m away).
  burrow::SyntheticScene scene;
  scene.tunnel_width_m = 3.0;
  burrow::LidarModel dome;
  dome.rings = 64;
  dome.min_elevation_rad = -80.0 * M_PI / 180.0;
  dome.max_elevation_rad = 80.0 * M_PI / 180.0;
  dome.azimuth_steps = 720;
  const burrow::Vec3 p(0.0, 0.0, 0.5);
  OdometryStream stream(odom, [&](double) { return p; });
  const auto feed = [&](const std::function<bool()>& done, std::chrono::duration<double> timeout) {
    return spinUntil(
        [&] {
          const ros::Time now = ros::Time::now();
          stream.publish(now);
          sensor_msgs::PointCloud2 msg;
          burrow_ros::toMessage(burrow::syntheticScan(scene, burrow::makeYawTransform(0.0, p), dome,
                                                      1, now.toSec() - 0.02),
                                "velodyne", msg);
          cloud.publish(msg);
          return spinUntil(done, 100ms);
        },
        timeout);
  };
  ASSERT_TRUE(feed(
      [&] {
        return goal.msg && status.msg && status.msg->behaviour == "transition_to_frontier" &&
               frontiers.msg;
      },
      60s))
      << "behaviour " << (status.msg ? status.msg->behaviour : std::string("no status"))
      << ", replan " << (status.msg ? status.msg->replan_status : std::string());
  // The goal: a frontier down the tunnel, in the odometry frame, for the mid-level planner.
  EXPECT_EQ(goal.msg->header.frame_id, "odom");
  EXPECT_GT(std::abs(goal.msg->pose.position.x), 3.0);
  EXPECT_LT(std::abs(goal.msg->pose.position.y), 1.5) << "inside the tunnel";
  EXPECT_TRUE(status.msg->has_goal);
  EXPECT_EQ(status.msg->replan_status, "ok");
  EXPECT_GT(status.msg->clusters, 0U);
  EXPECT_GT(status.msg->frontier_cells, 0U);
  EXPECT_GT(status.msg->known_volume_m3, 10.0);
  EXPECT_EQ(status.msg->goal_mode, "ground");
  EXPECT_EQ(behaviours.back(), "transition_to_frontier");
  // The frontiers for RViz: cells at the ends of the observed tunnel, the goal green.
  ASSERT_EQ(frontiers.msg->markers.size(), 4U);
  const auto& cells = frontiers.msg->markers[0];
  EXPECT_EQ(cells.ns, "frontier_cells");
  EXPECT_EQ(cells.header.frame_id, "odom");
  EXPECT_EQ(cells.action, visualization_msgs::Marker::ADD);
  ASSERT_FALSE(cells.points.empty());
  ASSERT_EQ(cells.colors.size(), cells.points.size());
  EXPECT_TRUE(std::any_of(cells.colors.begin(), cells.colors.end(),
                          [](const std_msgs::ColorRGBA& c) { return c.g > 0.9F && c.r < 0.1F; }))
      << "the goal's cluster is green";
  for (const auto& q : cells.points) {
    EXPECT_LT(std::abs(q.y), 1.5 + 0.4) << "frontier cells lie in the tunnel";
  }
  EXPECT_EQ(frontiers.msg->markers[2].ns, "mission_goal");
  EXPECT_NEAR(frontiers.msg->markers[2].pose.position.x, goal.msg->pose.position.x, 1e-6);

  // A measured battery lowers the model's charge.
  sensor_msgs::BatteryState b;
  b.present = true;
  b.percentage = 0.5F;
  b.charge = b.voltage = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(feed(
      [&] {
        battery.publish(b);
        return status.msg->energy_left_j <= 0.5 * 360000.0 + 1e-6;
      },
      10s))
      << status.msg->energy_left_j;

  // The operator calls it back: return to base (the vehicle is there), land, finish.
  std_msgs::String back;
  back.data = "return_home";
  command.publish(back);
  ASSERT_TRUE(feed([&] { return status.msg->behaviour == "finished"; }, 30s))
      << status.msg->behaviour << " " << status.msg->last_transition;
  EXPECT_EQ(status.msg->outcome, "returned");
  EXPECT_EQ(status.msg->return_reason, "commanded");
  EXPECT_NE(std::find(behaviours.begin(), behaviours.end(), "return_to_base"), behaviours.end());
  EXPECT_EQ(behaviours.back(), "finished");
  EXPECT_NEAR(goal.msg->pose.position.x, p.x(), 0.5) << "the last goal: stay at the base";
  EXPECT_TRUE(mission.running());
}
#endif

TEST_F(Graph, SimNodeDrivesThePlannerThroughACorridor) {
  // Simulated time for everything started from here on.
  ros::param::set("/use_sim_time", true);
  Child planner({node("local_planner_node"), "__name:=local_planner", "cloud:=velodyne_points"});
  Latest<std_msgs::String> status(nh, "sim/status");
  Latest<burrow_msgs::PositionTarget> target(nh, "position_target");
  // Listen to the planner before the simulator starts: a run takes only a few seconds.
  ASSERT_TRUE(spinUntil([&] { return target.sub.getNumPublishers() > 0; }, 30s));
  std::this_thread::sleep_for(300ms);
  // A generous lockstep budget: on a loaded machine (CI beside other builds) a planner answer
  // can take longer than the node's default 5 s of wall time, and the run would go on without it.
  Child sim({node("sim_node"), "__name:=sim",
             std::string("_scenario:=") + BURROW_ROS_CONFIG_DIR + "/sim_corridor.yaml",
             "_environment:=short_corridor", "_lockstep_timeout_s:=30"});
  ASSERT_TRUE(spinUntil([&] { return status.msg && status.msg->data != "in progress"; }, 240s))
      << "no terminal status; last: " << (status.msg ? status.msg->data : std::string("none"));
  EXPECT_EQ(status.msg->data, "successful");
  // Latest<> keeps one message: the count is the callbacks the spin loop caught (10 in 1 of ~30
  // runs), not the setpoints sent, so only check they flow.
  EXPECT_GE(target.count, 5);
  ros::param::del("/use_sim_time");
}

TEST_F(Graph, SimNodeDrivesTheHybridStackThroughACorridor) {
  // sim.launch hybrid:=true: the mid-level planner (one cycle per cloud) gives the local planner
  // its goal and mode and relays its setpoint; the lockstep simulator waits for both.
  ros::param::set("/use_sim_time", true);
  Child planner({node("local_planner_node"), "__name:=local_planner", "cloud:=velodyne_points",
                 "position_target:=planner_target"});
  ros::param::set("/mid_level_planner/goal", std::vector<double>{11.0, 0.0, 0.3});
  Child mid({node("mid_level_planner_node"), "__name:=mid_level_planner", "cloud:=velodyne_points",
             "_rate_hz:=0"});
  Latest<std_msgs::String> status(nh, "sim/status");
  Latest<std_msgs::String> mode(nh, "mid_level_planner/mode");
  Latest<burrow_msgs::PositionTarget> target(nh, "position_target");
  std::vector<std::string> modes;
  ros::Subscriber modes_sub = nh.subscribe<std_msgs::String>(
      "mid_level_planner/mode", 10,
      [&](const std_msgs::String::ConstPtr& m) { modes.push_back(m->data); });
  ASSERT_TRUE(spinUntil(
      [&] { return target.sub.getNumPublishers() > 0 && mode.sub.getNumPublishers() > 0; }, 30s));
  std::this_thread::sleep_for(300ms);
  // A generous lockstep budget: on a loaded machine (CI beside other builds) a planner answer
  // can take longer than the node's default 5 s of wall time, and the run would go on without it.
  Child sim({node("sim_node"), "__name:=sim",
             std::string("_scenario:=") + BURROW_ROS_CONFIG_DIR + "/sim_corridor.yaml",
             "_environment:=short_corridor", "_lockstep_timeout_s:=30"});
  ASSERT_TRUE(spinUntil([&] { return status.msg && status.msg->data != "in progress"; }, 240s))
      << "no terminal status; last: " << (status.msg ? status.msg->data : std::string("none"));
  EXPECT_EQ(status.msg->data, "successful");
  // Counted as caught by the spin loop (Latest<> keeps one message), so only check they flow.
  EXPECT_GE(target.count, 5) << "relayed setpoints";
  EXPECT_NE(std::find(modes.begin(), modes.end(), "drive_to"), modes.end())
      << "rolled along the open corridor";
  EXPECT_TRUE(mid.running());
  ros::param::del("/use_sim_time");
  ros::param::del("/mid_level_planner/goal");
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "burrow_graph_test", ros::init_options::AnonymousName);
  ros::NodeHandle nh;  // starts the node before the tests
  return RUN_ALL_TESTS();
}
