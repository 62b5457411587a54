// Integration tests against a real ROS master (run_with_master.sh starts and stops it): the nodes
// run as child processes and the test talks to them over topics and services.

#include <burrow_msgs/MobilityService.h>
#include <burrow_msgs/PlannerStatus.h>
#include <burrow_msgs/PositionTarget.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>
#include <std_msgs/String.h>
#include <sys/wait.h>
#include <unistd.h>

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
  ASSERT_TRUE(status.msg);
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
  EXPECT_GT(target.msg->position.y, p.y() + 0.5) << "moves along the tunnel (+y)";
  EXPECT_NEAR(target.msg->position.x, p.x(), 0.5) << "stays between the walls";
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

TEST_F(Graph, SimNodeDrivesThePlannerThroughACorridor) {
  // Simulated time for everything started from here on.
  ros::param::set("/use_sim_time", true);
  Child planner({node("local_planner_node"), "__name:=local_planner", "cloud:=velodyne_points"});
  Latest<std_msgs::String> status(nh, "sim/status");
  Latest<burrow_msgs::PositionTarget> target(nh, "position_target");
  // Listen to the planner before the simulator starts: a run takes only a few seconds.
  ASSERT_TRUE(spinUntil([&] { return target.sub.getNumPublishers() > 0; }, 30s));
  std::this_thread::sleep_for(300ms);
  Child sim({node("sim_node"), "__name:=sim",
             std::string("_scenario:=") + BURROW_ROS_CONFIG_DIR + "/sim_corridor.yaml",
             "_environment:=short_corridor"});
  ASSERT_TRUE(spinUntil([&] { return status.msg && status.msg->data != "in progress"; }, 240s))
      << "no terminal status; last: " << (status.msg ? status.msg->data : std::string("none"));
  EXPECT_EQ(status.msg->data, "successful");
  EXPECT_GT(target.count, 10);
  ros::param::del("/use_sim_time");
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "burrow_graph_test", ros::init_options::AnonymousName);
  ros::NodeHandle nh;  // starts the node before the tests
  return RUN_ALL_TESTS();
}
