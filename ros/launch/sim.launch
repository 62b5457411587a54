<!-- The full stack in simulation: sim_node (simulated time on /clock, LIDAR, odometry, clearances,
     tf) drives local_planner_node exactly as a vehicle would.
     roslaunch burrow_ros sim.launch [scenario:=FILE environment:=NAME rviz:=true mobility:=true hold:=true]
     The launch ends when the run ends (sim_node prints the result) unless hold:=true (default
     with rviz:=true): then the clock stops, the graph falls silent and /sim/status holds the result.
     Hybrid: roslaunch burrow_ros sim.launch hybrid:=true goal:="[11, 0, 0.3]" runs
     mid_level_planner_node (which embeds the mobility services) instead of mobility_services_node;
     the local planner's setpoint then goes to planner_target and the mid-level node relays it. -->
<launch>
  <arg name="mapper" default="false" doc="also run local_mapper_node (OctoMap of the surroundings)"/>
  <arg name="scenario" default="$(find burrow_ros)/config/sim_corridor.yaml"/>
  <arg name="environment" default="short_corridor"/>
  <arg name="lockstep" default="true" doc="wait for the planner after every cloud"/>
  <arg name="mobility" default="false" doc="also run mobility_services_node (call its services to move); not with hybrid"/>
  <arg name="hybrid" default="false" doc="run mid_level_planner_node (hybrid A*, hybrid client, mobility services)"/>
  <arg name="goal" default="" doc="hybrid: mission goal [x, y, z] in odom, e.g. goal:=&quot;[11, 0, 0.3]&quot; (empty: wait for a geometry_msgs/PoseStamped on mission_goal; until it comes the mid-level planner holds the vehicle)"/>
  <arg name="hybrid_config" default="$(find burrow_ros)/config/mid_level_planner.yaml" doc="the hybrid: section (docs/scenarios.md)"/>
  <arg name="terrain" default="false" doc="also run terrain_node (traversability grid)"/>
  <arg name="rviz" default="false"/>
  <arg name="hold" default="$(arg rviz)" doc="after the run keep the graph up with the result latched on /sim/status (default with rviz); false: the launch ends with the run"/>
  <param name="/use_sim_time" value="true"/>

  <node pkg="burrow_ros" type="sim_node" name="sim" output="screen" required="$(eval not arg('hold'))">
    <param name="shutdown_on_finish" value="$(eval not arg('hold'))"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="environment" value="$(arg environment)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <rosparam if="$(arg hybrid)" param="wait_for_topics">[mid_level_planner/status]</rosparam>
  </node>
  <include file="$(find burrow_ros)/launch/local_planner.launch">
    <arg name="cloud" value="velodyne_points"/>
    <!-- Lockstep holds each cycle's setpoint: the tracking timer's phase against /clock would
         differ from run to run (docs/ros.md, "Lockstep"). -->
    <arg name="tracking" value="$(eval not arg('lockstep'))"/>
    <arg name="synchronous_inputs" value="$(arg lockstep)"/>
    <!-- Hybrid: each cloud is planned with the mid-level planner's decision of its stamp. -->
    <arg name="mission_status_topic" value="$(eval 'mid_level_planner/status' if arg('hybrid') else '')"/>
    <arg name="position_target" value="$(eval 'planner_target' if arg('hybrid') else 'position_target')"/>
  </include>
  <node if="$(eval arg('mobility') and not arg('hybrid'))" pkg="burrow_ros" type="mobility_services_node" name="mobility_services" output="screen"/>
  <node if="$(arg hybrid)" pkg="burrow_ros" type="mid_level_planner_node" name="mid_level_planner" output="screen">
    <rosparam command="load" file="$(arg hybrid_config)" ns="config"/>
    <rosparam if="$(eval arg('goal') != '')" param="goal" subst_value="true">$(arg goal)</rosparam>
    <!-- one cycle per cloud: the lockstep simulator waits for the setpoint of each cloud -->
    <param name="rate_hz" value="0"/>
    <param name="synchronous_inputs" value="$(arg lockstep)"/>
    <remap from="cloud" to="velodyne_points"/>
  </node>
  <node if="$(arg terrain)" pkg="burrow_ros" type="terrain_node" name="terrain" output="screen">
    <remap from="cloud" to="velodyne_points"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find burrow_ros)/rviz/burrow.rviz"/>
  <node if="$(arg mapper)" pkg="burrow_ros" type="local_mapper_node" name="local_mapper" output="screen">
    <remap from="cloud" to="velodyne_points"/>
    <remap from="odometry" to="odometry"/>
  </node>
</launch>
