// terrain_node: burrow::terrain::TerrainMapper (ground traversability, thesis ch. 8) over ROS. Each
// cloud is placed in the odometry frame with the state at its stamp (a StateHistory, as the planner
// and the local mapper) and ~sensor_pose, and its ground points are accumulated; at
// ~publish_rate_hz the fast analysis runs over the window around the vehicle and the classes go
// out as a nav_msgs/OccupancyGrid (terrain/traversability: 0 easy, 50 difficult, 100
// untraversable, -1 unknown) and the cells with ground points as a PointCloud2 (terrain/cells:
// elevation, roughness, slope, class, cost). Topics, frames and parameters: docs/ros.md.

#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "burrow/core/error.hpp"
#include "burrow/core/state_history.hpp"
#include "burrow/core/transform.hpp"
#include "burrow/terrain/terrain_mapper.hpp"
#include "burrow_ros/conversions.hpp"
#include "burrow_ros/parameters.hpp"

namespace {

class TerrainNode {
 public:
  TerrainNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : frames_(burrow_ros::readFrames(pnh)),
        mapper_(burrow_ros::readTerrainMapperParams(pnh)),
        T_body_sensor_(burrow_ros::readSensorPose(pnh)) {
    double rate = 1.0;
    pnh.param("publish_rate_hz", rate, rate);
    pnh.param("max_state_gap_s", max_state_gap_s_, max_state_gap_s_);
    pnh.param("max_cloud_age_s", max_cloud_age_s_, max_cloud_age_s_);
    if (!(rate > 0.0 && std::isfinite(rate)) || !(max_state_gap_s_ > 0.0)) {
      throw burrow::ConfigError("~publish_rate_hz and ~max_state_gap_s must be > 0");
    }
    grid_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("terrain/traversability", 1);
    cells_pub_ = nh.advertise<sensor_msgs::PointCloud2>("terrain/cells", 1);
    cloud_sub_ = nh.subscribe("cloud", 2, &TerrainNode::onCloud, this);
    odom_sub_ = nh.subscribe("odometry", 100, &TerrainNode::onOdometry, this);
    timer_ = nh.createTimer(ros::Duration(1.0 / rate), &TerrainNode::publish, this);
    const auto& p = mapper_.params();
    ROS_INFO("terrain_node: %.2f m cells over +-%.1f m, published at %.1f Hz",
             p.analysis.resolution_m, p.window_half_size_m, rate);
  }

 private:
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    auto s = burrow_ros::fromMessage(*msg, frames_);
    if (!s) {
      ROS_WARN_THROTTLE(1.0, "terrain_node: odometry skipped: %s", s.error().c_str());
      return;
    }
    if (const auto last = history_.latest(); last && s->stamp - last->stamp > max_state_gap_s_) {
      // The ground points are in the odometry frame: after a dropout it may have moved.
      ROS_WARN("terrain_node: odometry gap of %.2f s: terrain map reset", s->stamp - last->stamp);
      mapper_.reset();
      history_.clear();
    }
    if (const auto pushed = history_.push(*s); pushed != burrow::StatePushResult::Accepted) {
      ROS_WARN_THROTTLE(1.0, "terrain_node: odometry skipped: %s",
                        std::string(burrow::toString(pushed)).c_str());
      return;
    }
    // A cloud that came in before the odometry of its stamp (another connection) goes in now.
    if (pending_ && pending_->stamp <= s->stamp + 1e-9) {
      const burrow::PointCloud cloud = std::move(*pending_);
      pending_.reset();
      insert(cloud);
    }
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    auto cloud = burrow_ros::fromMessage(*msg);
    if (!cloud) {
      ROS_WARN_THROTTLE(1.0, "terrain_node: cloud skipped: %s", cloud.error().c_str());
      return;
    }
    if (auto age = burrow_ros::checkStamp(cloud->stamp, ros::Time::now().toSec(), max_cloud_age_s_);
        !age) {
      ROS_WARN_THROTTLE(1.0, "terrain_node: cloud skipped: %s", age.error().c_str());
      return;
    }
    insert(*cloud);
  }

  void insert(const burrow::PointCloud& cloud) {
    const auto state = history_.lookup(cloud.stamp);
    if (!state) {
      if (state.error() == burrow::StateLookupError::TooNew) {
        if (pending_) {
          ROS_WARN_THROTTLE(1.0, "terrain_node: cloud at %.3f s skipped: no state yet",
                            pending_->stamp);
        }
        pending_ = cloud;  // waits for the odometry of its stamp
        return;
      }
      ROS_WARN_THROTTLE(1.0, "terrain_node: no state at the cloud's stamp: %s",
                        std::string(burrow::toString(state.error())).c_str());
      return;
    }
    const burrow::Transform3 T_odom_sensor = state->odomFromBody() * T_body_sensor_;
    points_.clear();
    points_.reserve(cloud.size());
    for (const auto& p : cloud.points) {
      points_.push_back((T_odom_sensor * p.xyz().cast<double>()).cast<float>());
    }
    const burrow::terrain::TerrainInsertStats stats = mapper_.insertScan(points_, state->position);
    ROS_DEBUG("terrain_node: %zu of %zu points kept as ground", stats.kept_points,
              stats.input_points);
    have_scan_ = true;
  }

  void publish(const ros::TimerEvent& /*event*/) {
    if (!have_scan_ ||
        (grid_pub_.getNumSubscribers() == 0 && cells_pub_.getNumSubscribers() == 0)) {
      return;
    }
    auto map = mapper_.analyze();
    if (!map) {
      ROS_WARN_THROTTLE(5.0, "terrain_node: analysis failed: %s", map.error().message.c_str());
      return;
    }
    const double stamp = ros::Time::now().toSec();
    // The grid is drawn at the lowest ground in it (display only).
    double z = std::numeric_limits<double>::infinity();
    for (const float e : map->elevation_m) {
      if (std::isfinite(e)) {
        z = std::min(z, static_cast<double>(e));
      }
    }
    nav_msgs::OccupancyGrid grid;
    burrow_ros::toMessage(*map, stamp, frames_.odom, std::isfinite(z) ? z : 0.0, grid);
    grid_pub_.publish(grid);
    if (cells_pub_.getNumSubscribers() > 0) {
      sensor_msgs::PointCloud2 cells;
      burrow_ros::toMessage(*map, stamp, frames_.odom, cells);
      cells_pub_.publish(cells);
    }
  }

  burrow_ros::FrameNames frames_;
  burrow::terrain::TerrainMapper mapper_;
  burrow::Transform3 T_body_sensor_;
  burrow::StateHistory history_;
  double max_state_gap_s_{0.5};
  double max_cloud_age_s_{0.0};
  bool have_scan_{false};
  std::optional<burrow::PointCloud> pending_;  ///< a cloud newer than the odometry
  std::vector<burrow::Vec3f> points_;
  ros::Publisher grid_pub_, cells_pub_;
  ros::Subscriber cloud_sub_, odom_sub_;
  ros::Timer timer_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "terrain");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    TerrainNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("terrain_node: %s", e.what());
    return 2;
  }
  return 0;
}
