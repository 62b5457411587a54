<!-- A real vehicle: the local planner and the mobility services on the vehicle's own topics.
     The setpoint goes out on position_target (burrow_msgs/PositionTarget) and cmd_vel
     (geometry_msgs/TwistStamped, gravity-aligned body frame) for the controller to take.
     hybrid:=true runs mid_level_planner_node instead of mobility_services_node (it embeds the
     mobility services): send it a goal on mission_goal; the controller takes position_target from
     it (the local planner's setpoint is relayed; use position_target, not cmd_vel).
     controller:=true runs controller_node on position_target and the odometry: rotor commands on
     rotor_command (burrow_msgs/RotorCommand). hybrid:=true explore:=true runs mission_node
     (exploration): its goals go to the mid-level planner's mission_goal. -->
<launch>
  <arg name="mapper" default="false" doc="also run local_mapper_node (OctoMap of the surroundings)"/>
  <arg name="hybrid" default="false" doc="mid_level_planner_node instead of mobility_services_node"/>
  <arg name="terrain" default="false" doc="also run terrain_node (traversability grid)"/>
  <arg name="controller" default="false" doc="also run controller_node (flight / rolling controller -> rotor_command)"/>
  <arg name="explore" default="false" doc="hybrid: run mission_node (frontier exploration, the goals on mission_goal)"/>
  <arg name="battery" default="/battery" doc="explore: sensor_msgs/BatteryState, optional (else the energy model)"/>
  <arg name="controller_config" default="$(find burrow_ros)/config/controller.yaml"/>
  <arg name="mission_config" default="$(find burrow_ros)/config/mission.yaml"/>
  <arg name="cloud" default="/velodyne_points"/>
  <arg name="odometry" default="/odometry"/>
  <arg name="clearance_bottom" default="/clearance/bottom"/>
  <arg name="clearance_top" default="/clearance/top"/>
  <arg name="bottom_cloud" default="/height/bottom_cloud" doc="hybrid: the downward height sensor's cloud (body frame), optional"/>
  <arg name="mission_goal" default="/mission_goal" doc="hybrid: geometry_msgs/PoseStamped in odom"/>
  <arg name="config" default="$(find burrow_ros)/config/local_planner.yaml"/>
  <arg name="hybrid_config" default="$(find burrow_ros)/config/mid_level_planner.yaml"/>
  <arg name="floor_z_m" default="-1.0" doc="hybrid: lowest floor the A* grid must hold, odom z [m]"/>
  <arg name="ceiling_z_m" default="4.0" doc="hybrid: highest ceiling, odom z [m]"/>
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
    <arg name="position_target" value="$(eval 'planner_target' if arg('hybrid') else 'position_target')"/>
  </include>
  <node unless="$(arg hybrid)" pkg="burrow_ros" type="mobility_services_node" name="mobility_services" output="screen">
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <remap from="odometry" to="$(arg odometry)"/>
    <remap from="clearance/bottom" to="$(arg clearance_bottom)"/>
    <remap from="clearance/top" to="$(arg clearance_top)"/>
  </node>
  <node if="$(arg hybrid)" pkg="burrow_ros" type="mid_level_planner_node" name="mid_level_planner" output="screen">
    <rosparam command="load" file="$(arg hybrid_config)" ns="config"/>
    <param name="floor_z_m" value="$(arg floor_z_m)"/>
    <param name="ceiling_z_m" value="$(arg ceiling_z_m)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="body_frame" value="$(arg body_frame)"/>
    <param name="sensor_frame" value="$(arg sensor_frame)"/>
    <remap from="cloud" to="$(arg cloud)"/>
    <remap from="odometry" to="$(arg odometry)"/>
    <remap from="clearance/bottom" to="$(arg clearance_bottom)"/>
    <remap from="clearance/top" to="$(arg clearance_top)"/>
    <remap from="bottom_cloud" to="$(arg bottom_cloud)"/>
    <remap from="mission_goal" to="$(arg mission_goal)"/>
  </node>
  <node if="$(arg controller)" pkg="burrow_ros" type="controller_node" name="controller" output="screen">
    <rosparam command="load" file="$(arg controller_config)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="body_frame" value="$(arg body_frame)"/>
    <remap from="odometry" to="$(arg odometry)"/>
    <remap from="clearance/bottom" to="$(arg clearance_bottom)"/>
    <remap from="clearance/top" to="$(arg clearance_top)"/>
  </node>
  <node if="$(eval arg('explore') and arg('hybrid'))" pkg="burrow_ros" type="mission_node" name="mission" output="screen">
    <rosparam command="load" file="$(arg mission_config)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="body_frame" value="$(arg body_frame)"/>
    <param name="sensor_frame" value="$(arg sensor_frame)"/>
    <remap from="cloud" to="$(arg cloud)"/>
    <remap from="odometry" to="$(arg odometry)"/>
    <remap from="battery" to="$(arg battery)"/>
    <remap from="mission_goal" to="$(arg mission_goal)"/>
  </node>
  <node if="$(arg terrain)" pkg="burrow_ros" type="terrain_node" name="terrain" output="screen">
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <remap from="cloud" to="$(arg cloud)"/>
    <remap from="odometry" to="$(arg odometry)"/>
  </node>
  <node if="$(arg mapper)" pkg="burrow_ros" type="local_mapper_node" name="local_mapper" output="screen">
    <remap from="cloud" to="$(arg cloud)"/>
    <remap from="odometry" to="$(arg odometry)"/>
  </node>
</launch>
