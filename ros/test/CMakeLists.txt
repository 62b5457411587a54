# ROS adapter tests, labelled "ros". The unit tests need no ROS master; the integration tests
# start their own master (rosmaster --core) on a port of their own, so ctest -j runs them in
# parallel, and stop it when they end (run_with_master.sh).

add_executable(ros_conversions_test conversions_test.cpp)
target_link_libraries(ros_conversions_test PRIVATE burrow_ros GTest::gtest GTest::gtest_main burrow_warnings)
set_target_properties(ros_conversions_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
gtest_discover_tests(ros_conversions_test TEST_PREFIX "ros." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "ros" TIMEOUT 60)

# Integration tests: one ctest test per case, each with its own master port.
add_executable(ros_graph_test graph_test.cpp)
target_link_libraries(ros_graph_test PRIVATE burrow_ros burrow::cloud GTest::gtest burrow_warnings)
set_target_properties(ros_graph_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_compile_definitions(ros_graph_test PRIVATE BURROW_ROS_NODE_DIR="${BURROW_ROS_PKG_DIR}/lib"
                           BURROW_ROS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../config")
set(BURROW_ROS_TEST_NODES local_planner_node)
if(TARGET mobility_services_node)
  list(APPEND BURROW_ROS_TEST_NODES mobility_services_node)
endif()
if(TARGET sim_node)
  list(APPEND BURROW_ROS_TEST_NODES sim_node)
endif()
if(TARGET local_mapper_node)
  list(APPEND BURROW_ROS_TEST_NODES local_mapper_node)
endif()
foreach(n IN ITEMS mid_level_planner_node terrain_node controller_node mission_node)
  if(TARGET ${n})
    list(APPEND BURROW_ROS_TEST_NODES ${n})
  endif()
endforeach()
add_dependencies(ros_graph_test ${BURROW_ROS_TEST_NODES})

set(port 11411)
set(cases CloudAndOdometryInSetpointMarkersAndStatusOut BodyFrameGoalFollowsTheTunnel
          MalformedMessagesAreSkippedNotFatal)
if(TARGET mobility_services_node)
  list(APPEND cases MobilityServicesAllowAndRefuseTransitions)
endif()
if(TARGET sim_node)
  list(APPEND cases SimNodeDrivesThePlannerThroughACorridor)
endif()
if(TARGET local_mapper_node)
  list(APPEND cases LocalMapperPublishesTheOccupiedVoxels)
endif()
if(TARGET mid_level_planner_node)
  list(APPEND cases MidLevelPlannerPlansAPathAndHandsTheGoalToThePlanner)
endif()
if(TARGET terrain_node)
  list(APPEND cases TerrainNodePublishesTheTraversabilityGrid)
endif()
if(TARGET mid_level_planner_node AND TARGET terrain_node)
  list(APPEND cases HybridNodesLogAndSkipMalformedInput)
endif()
if(TARGET controller_node)
  list(APPEND cases ControllerNodeHoldsASafeCommandUntilStateAndTargetAreFresh
                    ControllerNodeRejectsBadParameters)
endif()
if(TARGET mission_node)
  list(APPEND cases MissionNodeExploresTheTunnelAndShowsTheFrontiers)
endif()
if(TARGET mid_level_planner_node AND TARGET sim_node)
  list(APPEND cases SimNodeDrivesTheHybridStackThroughACorridor)
endif()
foreach(case IN LISTS cases)
  add_test(NAME ros.graph.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_with_master.sh ${port}
                   $<TARGET_FILE:ros_graph_test> --gtest_filter=Graph.${case})
  set_tests_properties(ros.graph.${case} PROPERTIES LABELS "ros;ros_integration" TIMEOUT 300)
  math(EXPR port "${port} + 1")
endforeach()

# sim.launch in lockstep three times, alone and hybrid: every cloud planned, the same run each time.
if(TARGET sim_node AND TARGET mid_level_planner_node)
  add_test(NAME ros.launch.lockstep_runs_repeat
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_with_master.sh ${port}
                   ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_repeat_test.sh ${BURROW_ROS_PKG_DIR}/..)
  set_tests_properties(ros.launch.lockstep_runs_repeat PROPERTIES LABELS "ros;ros_integration"
                       TIMEOUT 600)
  math(EXPR port "${port} + 1")
endif()

# rostopic echo / hz read every topic of the full graph (Python message classes for burrow_msgs).
if(TARGET sim_node AND TARGET mid_level_planner_node AND TARGET terrain_node
   AND TARGET local_mapper_node AND BURROW_MSG_PY)
  add_test(NAME ros.tools.rostopic_reads_every_topic
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_with_master.sh ${port}
                   ${CMAKE_CURRENT_SOURCE_DIR}/topics_echo_test.sh ${BURROW_ROS_PKG_DIR}/..)
  set_tests_properties(ros.tools.rostopic_reads_every_topic PROPERTIES
                       LABELS "ros;ros_integration" TIMEOUT 300)
  math(EXPR port "${port} + 1")
endif()

# RViz with the shipped config under Xvfb shows the graph's data in its 3-D view (a screenshot).
if(TARGET sim_node AND TARGET mid_level_planner_node AND TARGET terrain_node)
  add_test(NAME ros.rviz.shipped_config_shows_the_data
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_with_master.sh ${port}
                   ${CMAKE_CURRENT_SOURCE_DIR}/rviz_view_test.sh ${BURROW_ROS_PKG_DIR}/..
                   ${CMAKE_CURRENT_BINARY_DIR}/rviz/burrow_rviz.png)
  set_tests_properties(ros.rviz.shipped_config_shows_the_data PROPERTIES
                       LABELS "ros;ros_integration;rviz" TIMEOUT 300 SKIP_RETURN_CODE 77)
  math(EXPR port "${port} + 1")
endif()

# burrow sim --record, then burrow replay: the same decisions (no master needed).
# The apps are added after ros/ (they link burrow::ros): test for what they will contain.
if(BURROW_BUILD_APPS AND TARGET burrow::config AND TARGET burrow::scenario)
  add_test(NAME ros.bag.record_then_replay_reproduces_decisions
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_replay_test.sh $<TARGET_FILE:burrow>
                   ${CMAKE_CURRENT_SOURCE_DIR}/../config ${CMAKE_CURRENT_BINARY_DIR}/record_replay)
  set_tests_properties(ros.bag.record_then_replay_reproduces_decisions PROPERTIES
                       LABELS "ros;ros_integration" TIMEOUT 300)
endif()

# Every launch file parses and names nodes that exist (roslaunch --nodes needs no master).
find_program(BURROW_ROSLAUNCH roslaunch)
if(BURROW_ROSLAUNCH)
  add_test(NAME ros.launch.files_parse
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_launch_files.sh ${CMAKE_CURRENT_BINARY_DIR}/../share
                   ${CMAKE_CURRENT_SOURCE_DIR}/../launch)
  set_tests_properties(ros.launch.files_parse PROPERTIES LABELS "ros" TIMEOUT 300)
endif()
