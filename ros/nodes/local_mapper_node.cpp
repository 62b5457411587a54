// local_mapper_node: burrow::LocalMap (OctoMap around the vehicle, thesis §3.3.3) over ROS. Each
// cloud is placed in the odometry frame with the state at its stamp and integrated; the map is
// reset when the odometry drops out or jumps (LocalMap::onState). At ~publish_rate_hz the occupied
// voxels within ~publish_radius_m go out as a PointCloud2 (voxel centres, odometry frame) on
// local_map/occupied, for RViz and for a mid-level planner.

#include <ros/ros.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include "burrow/core/state_history.hpp"
#include "burrow/core/transform.hpp"
#include "burrow/mapping/local_map.hpp"
#include "burrow_ros/conversions.hpp"
#include "burrow_ros/parameters.hpp"

namespace {

class LocalMapperNode {
 public:
  LocalMapperNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : frames_(burrow_ros::readFrames(pnh)), map_(readParams(pnh)) {
    std::vector<double> pose;  // x y z roll pitch yaw of the sensor on the body [m, rad]
    if (pnh.getParam("sensor_pose", pose)) {
      if (pose.size() != 6) {
        throw burrow::ConfigError("~sensor_pose must be [x, y, z, roll, pitch, yaw]");
      }
      T_body_sensor_ = burrow::makeTransform({pose[3], pose[4], pose[5]},
                                             burrow::Vec3(pose[0], pose[1], pose[2]));
    }
    double rate = 2.0;
    pnh.param("publish_rate_hz", rate, rate);
    pnh.param("publish_radius_m", publish_radius_m_, publish_radius_m_);
    occupied_pub_ = nh.advertise<sensor_msgs::PointCloud2>("local_map/occupied", 1);
    cloud_sub_ = nh.subscribe("cloud", 2, &LocalMapperNode::onCloud, this);
    odom_sub_ = nh.subscribe("odometry", 100, &LocalMapperNode::onOdometry, this);
    timer_ =
        nh.createTimer(ros::Duration(1.0 / std::max(rate, 0.1)), &LocalMapperNode::publish, this);
  }

 private:
  static burrow::LocalMapParams readParams(const ros::NodeHandle& pnh) {
    burrow::LocalMapParams p;
    const ros::NodeHandle m(pnh, "map");
    m.param("resolution_m", p.resolution_m, p.resolution_m);
    m.param("max_range_m", p.max_range_m, p.max_range_m);
    m.param("min_range_m", p.min_range_m, p.min_range_m);
    m.param("radius_m", p.radius_m, p.radius_m);
    m.param("max_state_gap_s", p.max_state_gap_s, p.max_state_gap_s);
    m.param("max_jump_m", p.max_jump_m, p.max_jump_m);
    p.validate();
    return p;
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    auto s = burrow_ros::fromMessage(*msg, frames_);
    if (!s) {
      ROS_WARN_THROTTLE(1.0, "local_mapper_node: odometry skipped: %s", s.error().c_str());
      return;
    }
    if (map_.onState(*s)) {
      ROS_WARN("local_mapper_node: odometry dropout or jump: map reset");
      history_.clear();
    }
    history_.push(*s);
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    auto cloud = burrow_ros::fromMessage(*msg);
    if (!cloud) {
      ROS_WARN_THROTTLE(1.0, "local_mapper_node: cloud skipped: %s", cloud.error().c_str());
      return;
    }
    const auto state = history_.lookup(cloud->stamp);
    if (!state) {
      ROS_WARN_THROTTLE(1.0, "local_mapper_node: no state at the cloud's stamp: %s",
                        std::string(burrow::toString(state.error())).c_str());
      return;
    }
    const burrow::Transform3 T_odom_sensor = state->odomFromBody() * T_body_sensor_;
    points_.clear();
    for (const auto& p : cloud->points) {
      points_.push_back((T_odom_sensor * p.xyz().cast<double>()).cast<float>());
    }
    map_.insertScan(points_, T_odom_sensor.translation());
  }

  void publish(const ros::TimerEvent& /*event*/) {
    const auto center = map_.center();
    if (!center || occupied_pub_.getNumSubscribers() == 0) {
      return;
    }
    const double res = map_.params().resolution_m;
    const int n = static_cast<int>(std::ceil(2.0 * publish_radius_m_ / res));
    map_.exportGrid(*center, burrow::Index3(n, n, std::max(1, n / 2)), grid_);
    burrow::ProcessedCloud out;
    out.stamp = ros::Time::now().toSec();
    out.frame = burrow::Frame::Odometry;
    for (std::size_t i = 0; i < grid_.size(); ++i) {
      const burrow::Index3 c = grid_.unlinear(i);
      if (grid_.at(c) == burrow::Occupancy::Occupied) {
        out.points.push_back(grid_.center(c).cast<float>());
      }
    }
    sensor_msgs::PointCloud2 msg;
    burrow_ros::toMessage(out, frames_.odom, msg);
    occupied_pub_.publish(msg);
  }

  burrow_ros::FrameNames frames_;
  burrow::LocalMap map_;
  burrow::StateHistory history_;
  burrow::Transform3 T_body_sensor_{burrow::Transform3::Identity()};
  double publish_radius_m_{8.0};
  std::vector<burrow::Vec3f> points_;
  burrow::VoxelGrid3 grid_;
  ros::Publisher occupied_pub_;
  ros::Subscriber cloud_sub_, odom_sub_;
  ros::Timer timer_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "local_mapper");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    LocalMapperNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("local_mapper_node: %s", e.what());
    return 2;
  }
  return 0;
}
