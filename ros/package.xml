<?xml version="1.0"?>
<package format="2">
  <name>burrow_ros</name>
  <version>0.1.0</version>
  <description>ROS 1 adapter of burrow: local planner, mobility services, mid-level planner, terrain, local mapper and simulator nodes.</description>
  <maintainer email="burrow@example.org">burrow</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>tf2_ros</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
