<!-- A real vehicle: the local planner and the mobility services on the vehicle's own topics.
     The setpoint goes out on position_target (burrow_msgs/PositionTarget) and cmd_vel
     (geometry_msgs/TwistStamped, gravity-aligned body frame) for the controller to take. -->
<launch>
  <arg name="mapper" default="false" doc="also run local_mapper_node (OctoMap of the surroundings)"/>
  <arg name="cloud" default="/velodyne_points"/>
  <arg name="odometry" default="/odometry"/>
  <arg name="clearance_bottom" default="/clearance/bottom"/>
  <arg name="clearance_top" default="/clearance/top"/>
  <arg name="config" default="$(find burrow_ros)/config/local_planner.yaml"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="body_frame" default="base_link"/>
  <arg name="sensor_frame" default="velodyne"/>

  <include file="$(find burrow_ros)/launch/local_planner.launch">
    <arg name="cloud" value="$(arg cloud)"/>
    <arg name="odometry" value="$(arg odometry)"/>
    <arg name="clearance_bottom" value="$(arg clearance_bottom)"/>
    <arg name="clearance_top" value="$(arg clearance_top)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="odom_frame" value="$(arg odom_frame)"/>
    <arg name="body_frame" value="$(arg body_frame)"/>
    <arg name="sensor_frame" value="$(arg sensor_frame)"/>
  </include>
  <node pkg="burrow_ros" type="mobility_services_node" name="mobility_services" output="screen">
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <remap from="odometry" to="$(arg odometry)"/>
    <remap from="clearance/bottom" to="$(arg clearance_bottom)"/>
    <remap from="clearance/top" to="$(arg clearance_top)"/>
  </node>
  <node if="$(arg mapper)" pkg="burrow_ros" type="local_mapper_node" name="local_mapper" output="screen">
    <remap from="cloud" to="$(arg cloud)"/>
    <remap from="odometry" to="$(arg odometry)"/>
  </node>
</launch>
