<!-- The full stack in simulation: sim_node (simulated time on /clock, LIDAR, odometry, clearances,
     tf) drives local_planner_node exactly as a vehicle would.
     roslaunch burrow_ros sim.launch [scenario:=FILE environment:=NAME rviz:=true mobility:=true] -->
<launch>
  <arg name="mapper" default="false" doc="also run local_mapper_node (OctoMap of the surroundings)"/>
  <arg name="scenario" default="$(find burrow_ros)/config/sim_corridor.yaml"/>
  <arg name="environment" default="short_corridor"/>
  <arg name="lockstep" default="true" doc="wait for the planner after every cloud"/>
  <arg name="mobility" default="false" doc="also run mobility_services_node (call its services to move)"/>
  <arg name="rviz" default="false"/>
  <param name="/use_sim_time" value="true"/>

  <node pkg="burrow_ros" type="sim_node" name="sim" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="environment" value="$(arg environment)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
  </node>
  <include file="$(find burrow_ros)/launch/local_planner.launch">
    <arg name="cloud" value="velodyne_points"/>
  </include>
  <node if="$(arg mobility)" pkg="burrow_ros" type="mobility_services_node" name="mobility_services" output="screen"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find burrow_ros)/rviz/burrow.rviz"/>
  <node if="$(arg mapper)" pkg="burrow_ros" type="local_mapper_node" name="local_mapper" output="screen">
    <remap from="cloud" to="velodyne_points"/>
    <remap from="odometry" to="odometry"/>
  </node>
</launch>
